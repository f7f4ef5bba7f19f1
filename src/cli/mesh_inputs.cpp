#include "mesh_inputs.hpp"

#include <cstdio>
#include <filesystem>
#include <ostream>

#include "body_params.hpp"
#include "commands.hpp"
#include "smplsynth/body/checked_mesh.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/dataset/triplet.hpp"
#include "smplsynth/io/mesh_file.hpp"
#include "smplsynth/ranges/sampler.hpp"
#include "smplsynth/ranges/shipped.hpp"
#include "smplsynth/ranges/table_file.hpp"

namespace smplsynth::cli {
namespace {

std::string numbered(const std::string& prefix, std::int64_t index) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%06lld", static_cast<long long>(index));
  return prefix + "-" + digits;
}

std::vector<NamedMesh> from_meshes(const MeshInputOptions& options, const body::Model& model) {
  if (options.split.empty() || options.index < 0)
    fail("--from", "also needs --split S and --index K (the sample's row in the split)");
  const dataset::DatasetSplit split = dataset::open_dataset_split(options.from, options.split);
  return triplet_meshes(split, options.index, model);
}

std::vector<NamedMesh> named_bodies(const std::string& stem, const body::Model& model,
                                    const BodyParams& params) {
  const std::vector<RowMatrixXf> bodies = pose_bodies(model, params);
  std::vector<NamedMesh> meshes;
  for (std::size_t k = 0; k < bodies.size(); ++k)
    meshes.push_back({numbered(stem, std::int64_t(k)), bodies[k], model.arrays().faces, true});
  return meshes;
}

// Draw k of N is (betas, pose) of stream 0 at counter k, exactly as `ranges sample` draws it.
std::vector<NamedMesh> sampled_meshes(const MeshInputOptions& options, const body::Model& model) {
  if (options.count < 1)
    fail("--count", "expected at least 1, got " + std::to_string(options.count));
  const ranges::Sampler sampler(ranges::load_table(options.ranges));
  const std::int64_t N = options.count, K = sampler.table().betas.count;
  if (K > model.shape_count())
    fail(options.ranges, "draws " + std::to_string(K) + " betas, the model has only " +
                             std::to_string(model.shape_count()));
  ranges::SampledBodies drawn = ranges::sample_bodies(sampler, options.seed, 0, N);
  BodyParams params{std::move(drawn.betas), std::move(drawn.pose), RowMatrixXf::Zero(N, 3)};
  return named_bodies("sample", model, params);
}

std::vector<NamedMesh> file_meshes(const MeshInputOptions& options, const body::Model& model,
                                   std::ostream& warnings) {
  std::vector<NamedMesh> meshes;
  for (const std::string& file : options.meshes) {
    io::TriangleMesh mesh = read_mesh_with_warnings(file, warnings);
    const bool model_topology =
        mesh.vertices.rows() == model.vertex_count() && mesh.faces == model.arrays().faces;
    meshes.push_back({std::filesystem::path(file).stem().string(), std::move(mesh.vertices),
                      std::move(mesh.faces), model_topology});
  }
  return meshes;
}

}  // namespace

std::vector<NamedMesh> triplet_meshes(const dataset::DatasetSplit& split, std::int64_t index,
                                      const body::Model& model) {
  const dataset::Triplet triplet = dataset::read_triplet(split, index);
  const bool model_topology =
      triplet.identity.rows() == model.vertex_count() && triplet.faces == model.arrays().faces;
  const std::string stem = numbered(split.name, index);
  std::vector<NamedMesh> meshes;
  for (const auto& [role, vertices] :
       {std::pair{"identity", &triplet.identity}, std::pair{"pose", &triplet.pose},
        std::pair{"target", &triplet.target}})
    meshes.push_back({stem + "-" + role, *vertices, triplet.faces, model_topology});
  return meshes;
}

void add_mesh_input_options(CLI::App& command, MeshInputOptions& options, bool mesh_files) {
  command.add_option("--model", options.model,
                     "SMPL model file (.pkl or .npz) for --params and body parts; default: the "
                     "built-in default body");
  command.add_option("--params", options.params,
                     "npz with betas (B,K), pose (B,72) axis-angle radians, optional transl (B,3)");
  command.add_option("--from", options.from, "a dataset folder made by `smplsynth generate`");
  command.add_option("--split", options.split, "with --from: the split (train, test-seen, ...)");
  command.add_option("--index", options.index, "with --from: the sample's row in the split")
      ->check(row_index());
  command.add_option("--ranges", options.ranges,
                     "draw bodies from this pose-range table (a file or shipped name)");
  command.add_option("--count", options.count, "with --ranges: N, how many bodies")
      ->capture_default_str();
  command.add_option("--seed", options.seed, "with --ranges: the seed of the draws")
      ->capture_default_str();
  if (mesh_files) command.add_option("meshes", options.meshes, "mesh files (.obj, .ply or .off)");
}

body::Model load_input_model(const MeshInputOptions& options) {
  return options.model.empty() ? body::load_default_model() : body::load_model(options.model);
}

std::vector<NamedMesh> load_input_meshes(const MeshInputOptions& options, const body::Model& model,
                                         std::ostream& warnings) {
  const int sources = int(!options.params.empty()) + int(!options.from.empty()) +
                      int(!options.ranges.empty()) + int(!options.meshes.empty());
  if (sources != 1)
    fail("input",
         "expected exactly one of --params P.npz, --from DIR (with --split and --index), "
         "--ranges R (with --count and --seed) or mesh files, got " +
             std::to_string(sources));
  if (!options.from.empty()) return from_meshes(options, model);
  if (!options.ranges.empty()) return sampled_meshes(options, model);
  if (!options.params.empty())
    return named_bodies(std::filesystem::path(options.params).stem().string(), model,
                        read_body_params(options.params, model));
  return file_meshes(options, model, warnings);
}

io::TriangleMesh read_mesh_with_warnings(const std::filesystem::path& path, std::ostream& warnings) {
  body::CheckedMesh checked = body::read_checked_mesh(path);
  for (const std::string& line : checked.defects.warnings())
    warnings << "smplsynth: warning: " << path.string() << ": " << line << "\n";
  return std::move(checked.mesh);
}

}  // namespace smplsynth::cli
