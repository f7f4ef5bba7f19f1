#include "smplsynth/dataset/verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <set>

#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/index_file.hpp"
#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/mesh_tree.hpp"
#include "smplsynth/dataset/plan.hpp"
#include "smplsynth/dataset/samples.hpp"
#include "smplsynth/dataset/schema.hpp"
#include "smplsynth/dataset/shard_reader.hpp"
#include "smplsynth/dataset/shard_writer.hpp"
#include "smplsynth/io/file.hpp"

namespace smplsynth::dataset {
namespace {

namespace fs = std::filesystem;

// The stored arrays of one group of a block, by dataset name (empty when not stored).
std::span<const std::byte> stored_bytes(const SampleBlock::Meshes& meshes, std::string_view name) {
  if (name == "vertices") return std::as_bytes(std::span(meshes.vertices));
  if (name == "joints") return std::as_bytes(std::span(meshes.joints));
  if (name == "index") return std::as_bytes(std::span(meshes.index));
  if (name == "betas") return std::as_bytes(std::span(meshes.betas));
  if (name == "pose") return std::as_bytes(std::span(meshes.pose));
  return std::as_bytes(std::span(meshes.permutation));
}

// The datasets each group must have, with their row shapes and dtype.
struct Expected {
  std::string name;
  io::DType dtype;
  std::vector<std::int64_t> row_shape;
};
std::vector<Expected> expected_datasets(const Plan& plan, Role role, const body::Model& model,
                                        std::int64_t B) {
  const std::int64_t V = model.vertex_count(), J = model.joint_count();
  std::vector<Expected> expected{{"vertices", io::DType::kFloat32, {V, 3}},
                                 {"joints", io::DType::kFloat32, {J, 3}},
                                 {"index", io::DType::kInt32, {2}}};
  if (!has_parameters(role)) return expected;
  expected.push_back({"betas", io::DType::kFloat32, {B}});
  expected.push_back({"pose", io::DType::kFloat32, {3 * J}});
  if (plan.shuffle_vertices) expected.push_back({"permutation", io::DType::kInt32, {V}});
  return expected;
}

class Checker {
 public:
  Checker(const fs::path& dir, const Plan& plan, const body::Model& model, VerifyReport& report)
      : dir_(dir), plan_(plan), model_(model), report_(report) {}

  void problem(const std::string& where, const std::string& what) {
    report_.problems.push_back(join_context(where, what));
  }

  // Schema, counts and finite values of one shard; false when it cannot be read at all.
  void check_shard(const ShardSpan& span, const ShardRecord* record, std::int64_t B) {
    const fs::path path = dir_ / span.file;
    std::error_code error;
    if (!fs::is_regular_file(path, error)) return problem(span.file, "missing");
    ++report_.files;
    if (record == nullptr) return problem(span.file, "not listed in the manifest");
    if (const std::string digest = sha256_file(path); digest != record->sha256)
      problem(span.file, "checksum mismatch: manifest " + record->sha256 + ", file " + digest);
    try {
      const ShardReader shard(path);
      for (const std::string& misplaced :
           misplacement(shard, {span.split->name, span.index, span.first_sample, span.count}))
        problem(span.file, misplaced);
      if (!is_shard_plan(shard.plan_json(), plan_))
        problem(span.file, "plan: differs from the manifest");
      check_faces(span.file, shard.faces());
      for (const Role role : kRoles)
        for (const Expected& expected : expected_datasets(plan_, role, model_, B))
          check_dataset(shard, span, role, expected);
      report_.samples += span.count;
    } catch (const Error& e) {
      problem(span.file, e.what());
    }
  }

  // Sample n of `split` made again and compared with what `shard` stores, bit for bit.
  void regenerate(SampleMaker& maker, const ShardSpan& span, std::int64_t n) {
    const ShardReader shard(dir_ / span.file);
    SampleBlock block;
    maker.make(*span.split, n, 1, block);
    const std::int64_t row = n - span.first_sample;
    for (const Role role : kRoles) {
      for (const Expected& expected :
           expected_datasets(plan_, role, model_, maker.beta_count())) {
        const io::NdArray stored = shard.read(role, expected.name, row, 1);
        const std::span<const std::byte> made = stored_bytes(block[role], expected.name);
        if (stored.data.size() == made.size() &&
            std::memcmp(stored.data.data(), made.data(), made.size()) == 0)
          continue;
        std::size_t at = 0;
        while (at < made.size() && at < stored.data.size() && stored.data[at] == made[at])
          ++at;
        problem(span.file, std::string(role_name(role)) + "/" + expected.name + ": sample " +
                               std::to_string(n) + " (row " + std::to_string(row) +
                               ") differs from its regeneration at element " +
                               std::to_string(at / 4));
      }
    }
    ++report_.regenerated;
  }

 private:
  void check_faces(const std::string& file, const std::vector<std::int32_t>& faces) {
    const FaceMatrix& f = model_.arrays().faces;
    if (faces.size() != static_cast<std::size_t>(f.size()) ||
        !std::equal(faces.begin(), faces.end(), f.data()))
      problem(file, "faces: differ from the model's");
  }

  void check_dataset(const ShardReader& shard, const ShardSpan& span, Role role,
                     const Expected& expected) {
    const std::string where = span.file + ": " + std::string(role_name(role)) + "/" + expected.name;
    if (!shard.has(role, expected.name)) return problem(where, "missing");
    const io::NdArray array = shard.read(role, expected.name, 0, span.count);
    std::vector<std::int64_t> shape{span.count};
    shape.insert(shape.end(), expected.row_shape.begin(), expected.row_shape.end());
    if (array.dtype != expected.dtype || array.shape != shape)
      return problem(where, "expected " + std::string(io::to_string(expected.dtype)) + " " +
                                io::shape_string(shape) + ", got " +
                                std::string(io::to_string(array.dtype)) + " " +
                                array.shape_string());
    if (expected.dtype == io::DType::kFloat32) {
      const std::vector<float> values = io::to_c_order<float>(array, where);
      for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i]))
          return problem(where, "non-finite value at element " + std::to_string(i));
    } else if (expected.name == "index") {
      const std::vector<std::int32_t> index = io::to_c_order<std::int32_t>(array, where);
      for (std::size_t i = 0; i < index.size(); i += 2)
        if (index[i] < 0 || index[i] >= plan_.identities || index[i + 1] < 0 ||
            index[i + 1] >= plan_.poses)
          return problem(where, "row " + std::to_string(i / 2) + " is outside the plan");
    }
  }

  const fs::path& dir_;
  const Plan& plan_;
  const body::Model& model_;
  VerifyReport& report_;
};

// min(options.regenerate, total) distinct items of [0, total), drawn from
// RandomStream(pick_seed, "verify", 0); all of them, in order, when that is every item.
std::vector<std::int64_t> pick_distinct(const VerifyOptions& options, std::int64_t total) {
  std::vector<std::int64_t> picked;
  if (options.regenerate >= total) {
    for (std::int64_t k = 0; k < total; ++k)
      picked.push_back(k);
    return picked;
  }
  RandomStream stream(options.pick_seed, "verify", 0);
  std::set<std::int64_t> seen;
  while (static_cast<std::int64_t>(picked.size()) < options.regenerate) {
    const auto k = static_cast<std::int64_t>(stream.below(static_cast<std::uint64_t>(total)));
    if (seen.insert(k).second) picked.push_back(k);
  }
  return picked;
}

bool selected(const VerifyOptions& options, const std::string& split) {
  return options.splits.empty() ||
         std::find(options.splits.begin(), options.splits.end(), split) != options.splits.end();
}

// dataset.h5 must be there, span each split, and map exactly the manifest's shards.
void verify_index(const fs::path& dir, const Plan& plan, const Manifest& manifest,
                  const VerifyOptions& options, Checker& checker) {
  const std::string index_name(kIndexName);
  std::error_code error;
  if (!fs::is_regular_file(dir / kIndexName, error))
    return checker.problem(index_name,
                           "missing: the h5 layout reads every split through it (generating "
                           "the same plan with `resume` writes it again)");
  std::vector<std::string> splits;
  try {
    for (const SplitPlan& split : plan.splits) {
      if (!selected(options, split.name)) continue;
      splits.push_back(split.name);
      const ShardReader index(dir / kIndexName, split.name);
      if (index.num_samples() != split.triplets)
        checker.problem(index_name, split.name + ": " + std::to_string(index.num_samples()) +
                                        " samples, the plan has " + std::to_string(split.triplets));
    }
    for (const std::string& problem : index_problems(dir, manifest, splits))
      checker.problem(index_name, problem);
  } catch (const Error& e) {
    checker.problem(index_name, e.what());
  }
}

void verify_shards(const fs::path& dir, const Plan& plan, const Manifest& manifest,
                   const body::Model& model, const VerifyOptions& options, VerifyReport& report) {
  Checker checker(dir, plan, model, report);
  SampleMaker maker(plan, model);
  std::vector<ShardSpan> spans = plan_shards(plan);
  if (!options.splits.empty()) {
    for (const std::string& name : options.splits)
      plan.split(name);  // Error when unknown
    std::erase_if(spans,
                  [&](const ShardSpan& span) { return !selected(options, span.split->name); });
  }
  for (const ShardSpan& span : spans) {
    const ShardRecord* record = nullptr;
    for (const ShardRecord& r : manifest.shards)
      if (r.file == span.file) record = &r;
    checker.check_shard(span, record, maker.beta_count());
  }
  verify_index(dir, plan, manifest, options, checker);
  if (!report.ok()) return;  // regenerating broken files says nothing more
  std::int64_t total = 0;
  for (const ShardSpan& span : spans)
    total += span.count;
  for (std::int64_t sample : pick_distinct(options, total)) {
    for (const ShardSpan& span : spans) {
      if (sample < span.count) {
        checker.regenerate(maker, span, span.first_sample + sample);
        break;
      }
      sample -= span.count;
    }
  }
}

void verify_mesh_tree(const fs::path& dir, const Plan& plan, const body::Model& model,
                      const VerifyOptions& options, VerifyReport& report) {
  for (std::int64_t i = 0; i < plan.identities; ++i) {
    for (std::int64_t p = 0; p < plan.poses; ++p) {
      std::error_code ignored;
      if (!fs::is_regular_file(dir / tree_mesh_name(plan, i, p), ignored))
        report.problems.push_back(tree_mesh_name(plan, i, p) + ": missing");
      else
        ++report.files;
    }
  }
  for (const SplitPlan& split : plan.splits) {
    std::error_code ignored;
    if (!fs::is_regular_file(dir / tree_list_name(plan, split.name), ignored))
      report.problems.push_back(tree_list_name(plan, split.name) + ": missing");
  }
  if (!report.ok()) return;
  const SampleMaker parameters(plan, model);
  const TreeFaces faces = tree_faces(plan, model);
  for (const std::int64_t mesh : pick_distinct(options, plan.identities * plan.poses)) {
    const std::int64_t i = mesh / plan.poses, p = mesh % plan.poses;
    const std::string text = tree_mesh_bytes(plan, parameters, model, i, p, faces);
    const std::vector<std::byte> stored = io::read_file_bytes(dir / tree_mesh_name(plan, i, p));
    if (stored.size() != text.size() || std::memcmp(stored.data(), text.data(), text.size()) != 0)
      report.problems.push_back(tree_mesh_name(plan, i, p) + ": differs from its regeneration");
    ++report.regenerated;
  }
}

}  // namespace

VerifyReport verify_dataset(const fs::path& dir, const fs::path& model_path,
                            const VerifyOptions& options) {
  const Manifest manifest = read_manifest(dir / kManifestName);
  const Plan plan = plan_from_json(manifest.plan_json, (dir / kManifestName).string());
  VerifyReport report;
  if (!manifest.complete)
    report.problems.push_back(std::string(kManifestName) +
                              ": the dataset is incomplete (interrupted?); run the generate "
                              "command again with `resume`");
  if (const std::string digest = sha256_file(model_path); digest != plan.model_sha256) {
    report.problems.push_back(model_path.string() + ": not the model of this dataset (SHA-256 " +
                              digest + ", the dataset was made with " + plan.model_sha256 + ")");
    return report;
  }
  const body::Model model = body::load_model(model_path);
  if (plan.layout == Layout::kH5)
    verify_shards(dir, plan, manifest, model, options, report);
  else
    verify_mesh_tree(dir, plan, model, options, report);
  return report;
}

}  // namespace smplsynth::dataset
