#include "smplsynth/dataset/index_file.hpp"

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

// One split's group: for each role and each dataset of the first shard, a virtual dataset whose
// rows are the shards' rows in order.
void write_split(const std::filesystem::path& dir, h5::Group& root, const std::string& split,
                 const std::vector<const ShardRecord*>& shards) {
  std::int64_t rows = 0;
  for (const ShardRecord* shard : shards)
    rows += shard->num_samples;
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
      std::vector<h5::VirtualSource> sources;
      std::int64_t first_row = 0;
      for (const ShardRecord* shard : shards) {
        // Relative to dataset.h5's folder, so the dataset can be moved as a whole.
        sources.push_back(
            {shard->file, "/" + group_name + "/" + name, first_row, shard->num_samples});
        first_row += shard->num_samples;
      }
      h5::Dataset joined = group.create_virtual_dataset(name, source.dtype(), shape, sources);
      if (const std::optional<double> sigma = source.real_attribute("noise_sigma"))
        joined.set_attribute("noise_sigma", *sigma);
    }
  }
}

}  // namespace

void write_index_file(const std::filesystem::path& dir, const Manifest& manifest) {
  const std::filesystem::path path = dir / kIndexName;
  std::filesystem::path partial = path;
  partial += ".partial";
  try {
    h5::File file = h5::File::create(partial);
    {
      h5::Group root = file.root();
      root.set_attribute("format", kIndexFormat);
      root.set_attribute("format_version", kShardFormatVersion);
      root.set_attribute("generator", generator_name());
      root.set_attribute("command", manifest.command);
      root.set_attribute("plan", manifest.plan_json);
      bool faces_copied = false;
      std::vector<std::string> splits;
      for (const ShardRecord& shard : manifest.shards)
        if (splits.empty() || splits.back() != shard.split) splits.push_back(shard.split);
      for (const std::string& split : splits) {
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
    file.close();
    io::publish_file(partial, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
}

}  // namespace smplsynth::dataset
