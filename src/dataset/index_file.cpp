#include "smplsynth/dataset/index_file.hpp"

#include <algorithm>
#include <optional>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/version.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/hdf5.hpp"

namespace smplsynth::dataset {
namespace {

namespace h5 = io::hdf5;

std::vector<const ShardRecord*> shards_of(const Manifest& manifest, const std::string& split) {
  std::vector<const ShardRecord*> shards;
  for (const ShardRecord& shard : manifest.shards)
    if (shard.split == split) shards.push_back(&shard);
  return shards;
}

// The splits the manifest's shards belong to, in the manifest's order.
std::vector<std::string> splits_of(const Manifest& manifest) {
  std::vector<std::string> splits;
  for (const ShardRecord& shard : manifest.shards)
    if (splits.empty() || splits.back() != shard.split) splits.push_back(shard.split);
  return splits;
}

std::int64_t rows_of(const std::vector<const ShardRecord*>& shards) {
  std::int64_t rows = 0;
  for (const ShardRecord* shard : shards)
    rows += shard->num_samples;
  return rows;
}

// The rows of `dataset` ("/identity/vertices") in each of a split's shards, in order: what its
// virtual dataset in dataset.h5 maps. Files are relative to dataset.h5's folder, so that the
// dataset can be moved as a whole.
std::vector<h5::VirtualSource> joined_sources(const std::vector<const ShardRecord*>& shards,
                                              const std::string& dataset) {
  std::vector<h5::VirtualSource> sources;
  std::int64_t first_row = 0;
  for (const ShardRecord* shard : shards) {
    sources.push_back({shard->file, dataset, first_row, shard->num_samples});
    first_row += shard->num_samples;
  }
  return sources;
}

// One split's group: for each role and each dataset of the first shard, a virtual dataset whose
// rows are the shards' rows in order.
void write_split(const std::filesystem::path& dir, h5::Group& root, const std::string& split,
                 const std::vector<const ShardRecord*>& shards) {
  const std::int64_t rows = rows_of(shards);
  const h5::File first = h5::File::open(dir / shards.front()->file);
  h5::Group split_group = root.create_group(split);
  split_group.set_attribute("num_samples", rows);
  for (const Role role : kRoles) {
    const std::string group_name(role_name(role));
    const h5::Group source_group = first.root().open_group(group_name);
    h5::Group group = split_group.create_group(group_name);
    for (const std::string& name : source_group.children()) {
      const h5::Dataset source = source_group.open_dataset(name);
      std::vector<std::int64_t> shape = source.shape();
      shape[0] = rows;
      h5::Dataset joined = group.create_virtual_dataset(
          name, source.dtype(), shape, joined_sources(shards, "/" + group_name + "/" + name));
      if (const std::optional<double> sigma = source.real_attribute("noise_sigma"))
        joined.set_attribute("noise_sigma", *sigma);
    }
  }
}

// What dataset.h5 holds: the root's attributes, the faces (every shard has the same: the first
// split's first shard's), and a group per split.
void write_index(const std::filesystem::path& dir, const Manifest& manifest, h5::Group root) {
  root.set_attribute("format", kIndexFormat);
  root.set_attribute("format_version", kShardFormatVersion);
  root.set_attribute("generator", generator_name());
  root.set_attribute("command", manifest.command);
  root.set_attribute("plan", manifest.plan_json);
  bool faces_copied = false;
  for (const std::string& split : splits_of(manifest)) {
    const std::vector<const ShardRecord*> shards = shards_of(manifest, split);
    if (!faces_copied) {
      const io::NdArray faces =
          h5::File::open(dir / shards.front()->file).root().open_dataset("faces").read();
      root.create_dataset("faces", faces.dtype, faces.shape)
          .write_rows(0, std::span<const std::byte>(faces.data));
      faces_copied = true;
    }
    write_split(dir, root, split, shards);
  }
}

// --- checking dataset.h5 against the manifest -------------------------------------------------

std::string shown(const h5::VirtualSource& source) {
  return source.file + ":" + source.dataset + " rows " + std::to_string(source.first_row) + ".." +
         std::to_string(source.first_row + source.rows);
}

std::string shown(const std::vector<h5::VirtualSource>& sources) {
  std::string text;
  for (const h5::VirtualSource& source : sources)
    text += (text.empty() ? "" : ", ") + shown(source);
  return text;
}

std::string joined_names(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names)
    text += (text.empty() ? "" : ", ") + name;
  return text.empty() ? "none" : text;
}

// One virtual dataset of dataset.h5 as read: where it is, its dtype and shape.
struct Joined {
  std::string role;
  std::string name;
  io::DType dtype;
  std::vector<std::int64_t> shape;
};

class IndexChecker {
 public:
  IndexChecker(const std::filesystem::path& dir, const Manifest& manifest,
               std::vector<std::string>& problems)
      : dir_(dir),
        manifest_(manifest),
        problems_(problems),
        index_(
            h5::File::open(dir / kIndexName, h5::File::Mode::kRead, h5::Sources::kFilesBesideIt)) {}

  // The root holds the faces and one group per split of the manifest, nothing else.
  void check_root() {
    std::vector<std::string> expected = splits_of(manifest_);
    expected.emplace_back("faces");
    std::sort(expected.begin(), expected.end());
    expect_members("/", index_.root().children(), expected);
  }

  // The split's virtual datasets map the manifest's shards of it, and those shards hold what
  // they map with the same dtype and row shape.
  void check_split(const std::string& split) {
    const std::vector<const ShardRecord*> shards = shards_of(manifest_, split);
    if (shards.empty()) return problem("/" + split, "the manifest lists no shards of it");
    const h5::Group split_group = index_.root().open_group(split);
    std::vector<std::string> roles;
    for (const Role role : kRoles)
      roles.emplace_back(role_name(role));
    std::sort(roles.begin(), roles.end());
    expect_members("/" + split, split_group.children(), roles);
    const h5::File first = h5::File::open(dir_ / shards.front()->file);
    std::vector<Joined> joined;
    for (const Role role : kRoles) {
      const std::string role_group(role_name(role));
      const std::vector<std::string> names = first.root().open_group(role_group).children();
      const h5::Group group = split_group.open_group(role_group);
      expect_members("/" + split + "/" + role_group, group.children(), names);
      for (const std::string& name : names)
        if (group.has(name))
          joined.push_back(
              check_mapping(split, shards, group.open_dataset(name), role_group, name));
    }
    for (const ShardRecord* shard : shards)
      check_sources(split, *shard, joined);
  }

 private:
  void problem(const std::string& object, const std::string& what) {
    problems_.push_back(object + ": " + what);
  }

  void expect_members(const std::string& object, const std::vector<std::string>& members,
                      const std::vector<std::string>& expected) {
    if (members != expected)
      problem(object, "holds " + joined_names(members) + "; expected " + joined_names(expected));
  }

  Joined check_mapping(const std::string& split, const std::vector<const ShardRecord*>& shards,
                       const h5::Dataset& dataset, const std::string& role,
                       const std::string& name) {
    const std::string object = "/" + split + "/" + role + "/" + name;
    const Joined joined{role, name, dataset.dtype(), dataset.shape()};
    const std::vector<h5::VirtualSource> expected = joined_sources(shards, "/" + role + "/" + name);
    const std::vector<h5::VirtualSource> mapped = dataset.virtual_sources();
    if (mapped.size() != expected.size()) {
      problem(object, "maps " + std::to_string(mapped.size()) + " sources (" + shown(mapped) +
                          "), expected the " + std::to_string(expected.size()) +
                          " shards of split '" + split + "' in the manifest (" + shown(expected) +
                          ")");
    } else {
      for (std::size_t k = 0; k < mapped.size(); ++k)
        if (mapped[k] != expected[k])
          problem(object, "source " + std::to_string(k) + " is " + shown(mapped[k]) +
                              ", expected " + shown(expected[k]) + " (the manifest's shard)");
    }
    if (joined.shape.empty() || joined.shape[0] != rows_of(shards))
      problem(object, io::shape_string(joined.shape) + ": expected " +
                          std::to_string(rows_of(shards)) + " rows, the manifest's shards of '" +
                          split + "'");
    return joined;
  }

  // What `shard` holds of each virtual dataset has its dtype and row shape (HDF5 would convert
  // another dtype silently, and fill missing rows with zeros).
  void check_sources(const std::string& split, const ShardRecord& shard,
                     const std::vector<Joined>& joined) {
    const h5::File file = h5::File::open(dir_ / shard.file);
    for (const Joined& dataset : joined) {
      const h5::Dataset source = file.root().open_group(dataset.role).open_dataset(dataset.name);
      std::vector<std::int64_t> expected = dataset.shape;
      expected.at(0) = shard.num_samples;
      if (source.dtype() != dataset.dtype || source.shape() != expected)
        problem(shard.file + ":/" + dataset.role + "/" + dataset.name,
                std::string(io::to_string(source.dtype())) + " " +
                    io::shape_string(source.shape()) + ", expected " +
                    std::string(io::to_string(dataset.dtype)) + " " + io::shape_string(expected) +
                    " (as /" + split + "/" + dataset.role + "/" + dataset.name + " maps it)");
    }
  }

  const std::filesystem::path& dir_;
  const Manifest& manifest_;
  std::vector<std::string>& problems_;
  h5::File index_;
};

}  // namespace

std::vector<std::string> index_problems(const std::filesystem::path& dir, const Manifest& manifest,
                                        const std::vector<std::string>& splits) {
  std::vector<std::string> problems;
  IndexChecker checker(dir, manifest, problems);
  checker.check_root();
  for (const std::string& split : splits)
    checker.check_split(split);
  return problems;
}

void write_index_file(const std::filesystem::path& dir, const Manifest& manifest) {
  io::write_then_publish(dir / kIndexName, [&](const std::filesystem::path& partial) {
    h5::File file = h5::File::create(partial);
    write_index(dir, manifest, file.root());  // the root group is closed before the file
    file.close();
  });
}

}  // namespace smplsynth::dataset
