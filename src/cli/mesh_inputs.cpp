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
BodyParams sampled_params(const MeshInputOptions& options, const body::Model& model) {
  if (options.count < 1)
    fail("--count", "expected at least 1, got " + std::to_string(options.count));
  const ranges::Sampler sampler(ranges::resolve_table(ranges::load_table(options.ranges),
                                                      model.arrays().joint_names, model.source())
                                    .table);
  const std::int64_t N = options.count, K = sampler.table().betas.count;
  if (K > model.shape_count())
    fail(options.ranges, "draws " + std::to_string(K) + " betas, the model has only " +
                             std::to_string(model.shape_count()));
  ranges::SampledBodies drawn = ranges::sample_bodies(sampler, options.seed, 0, N);
  return {std::move(drawn.betas), std::move(drawn.pose), RowMatrixXf::Zero(N, 3)};
}

std::vector<NamedMesh> sampled_meshes(const MeshInputOptions& options, const body::Model& model) {
  return named_bodies("sample", model, sampled_params(options, model));
}

void check_one_source(const MeshInputOptions& options) {
  const int sources = int(!options.params.empty()) + int(!options.from.empty()) +
                      int(!options.ranges.empty()) + int(!options.meshes.empty());
  if (sources != 1)
    fail("input",
         "expected exactly one of --params P.npz, --from DIR (with --split and --index), "
         "--ranges R (with --count and --seed) or mesh files, got " +
             std::to_string(sources));
}

// One body per row of `params`, named as named_bodies() names them.
std::vector<NamedBodyParams> each_row(const std::string& stem, const BodyParams& params) {
  std::vector<NamedBodyParams> bodies;
  for (Eigen::Index k = 0; k < params.pose.rows(); ++k)
    bodies.push_back(
        {numbered(stem, k), {params.betas.row(k), params.pose.row(k), params.transl.row(k)}});
  return bodies;
}

NamedBodyParams animated_params(const MeshInputOptions& options, const body::Model& model) {
  BodyParams params = read_body_params(options.params, model);
  for (Eigen::Index k = 1; k < params.betas.rows(); ++k)
    if (params.betas.row(k) != params.betas.row(0))
      fail(options.params + ": betas",
           "row " + std::to_string(k) +
               " differs from row 0; an animation has one shape (export bodies of several "
               "shapes as meshes: --format ply)");
  return {std::filesystem::path(options.params).stem().string(), std::move(params)};
}

// The identity's, the pose's and the target's parameters (the target: the identity's betas in
// the pose mesh's pose; no translation), checked against the stored identity mesh so that
// another model cannot pass for the dataset's.
std::vector<NamedBodyParams> triplet_params(const MeshInputOptions& options,
                                            const body::Model& model) {
  const std::vector<NamedMesh> meshes = from_meshes(options, model);
  const dataset::DatasetSplit split = dataset::open_dataset_split(options.from, options.split);
  const dataset::ParameterBlock identity =
      dataset::read_parameters(split, dataset::Role::kIdentity, options.index, 1);
  const dataset::ParameterBlock pose =
      dataset::read_parameters(split, dataset::Role::kPose, options.index, 1);
  const RowMatrixXf none = RowMatrixXf::Zero(1, 3);
  const std::vector<BodyParams> params{{identity.betas, identity.pose, none},
                                       {pose.betas, pose.pose, none},
                                       {identity.betas, pose.pose, none}};
  const RowMatrixXf remade = pose_bodies(model, params[0])[0];
  if (remade.rows() != meshes[0].vertices.rows() ||
      (remade - meshes[0].vertices).cwiseAbs().maxCoeff() > 1e-5f)
    fail("--model", "does not make the meshes of " + options.from + " (" + model.source() +
                        " re-posed differs from the stored identity); pass the dataset's model");
  std::vector<NamedBodyParams> bodies;
  for (std::size_t k = 0; k < params.size(); ++k)
    bodies.push_back({meshes[k].name, params[k]});
  return bodies;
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
                     "model for --params and body parts: an SMPL-family file (.pkl or .npz), "
                     "default-body (the default) or default-animal");
  command.add_option("--params", options.params,
                     "npz with betas (B,K), pose (B,3J) axis-angle radians (or smplx's names), "
                     "optional transl (B,3)");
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
  return body::load_model_argument(options.model);
}

std::vector<NamedMesh> load_input_meshes(const MeshInputOptions& options, const body::Model& model,
                                         std::ostream& warnings) {
  check_one_source(options);
  if (!options.from.empty()) return from_meshes(options, model);
  if (!options.ranges.empty()) return sampled_meshes(options, model);
  if (!options.params.empty())
    return named_bodies(std::filesystem::path(options.params).stem().string(), model,
                        read_body_params(options.params, model));
  return file_meshes(options, model, warnings);
}

std::vector<NamedBodyParams> load_input_params(const MeshInputOptions& options,
                                               const body::Model& model) {
  if (!options.meshes.empty())
    fail("input", "mesh files carry no body parameters to skin; use --params, --from or --ranges");
  check_one_source(options);
  if (!options.from.empty()) return triplet_params(options, model);
  if (!options.params.empty()) return {animated_params(options, model)};
  return each_row("sample", sampled_params(options, model));
}

io::TriangleMesh read_mesh_with_warnings(const std::filesystem::path& path, std::ostream& warnings) {
  body::CheckedMesh checked = body::read_checked_mesh(path);
  for (const std::string& line : checked.defects.warnings())
    warnings << "smplsynth: warning: " << path.string() << ": " << line << "\n";
  return std::move(checked.mesh);
}

}  // namespace smplsynth::cli
