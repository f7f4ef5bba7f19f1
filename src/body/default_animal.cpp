// The default animal (docs/default-animal.md): the default body's pipeline on a quadruped's
// blueprint, in SMAL's layout, with SMAL-like built-in identities.
#include <filesystem>
#include <vector>

#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/family.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/data_files.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/io/npz.hpp"
#include "synth/animal_plan.hpp"
#include "synth/synthesis.hpp"

namespace smplsynth::body {
namespace {

constexpr int kToys = 41;               // as SMAL's toys_betas
constexpr double kToySpread = 0.5;      // toys scatter about their family's mean, in units
constexpr std::uint64_t kToySeed = 41;  // any fixed seed: the toys are part of the model

const FamilyLayout& smal() {
  return family_layout(ModelFamily::kSmal);
}

// SMAL's 3889 vertices; a 6 mm grid is fine enough for the 2.4 cm thick tail tip.
synth::SkinResolution animal_resolution() {
  return {.vertices = smal().vertices, .grid_step = 0.006, .relax_steps = 30};
}

// A parameter vector as betas: the meaningful components first, the rest of SMAL's K zero.
Eigen::RowVectorXf as_betas(const synth::AnimalShape& shape) {
  Eigen::RowVectorXf betas = Eigen::RowVectorXf::Zero(smal().shape);
  for (int k = 0; k < synth::kAnimalShapeParameters; ++k)
    betas[k] = static_cast<float>(shape[k]);
  return betas;
}

RowMatrixXf identity_array(const io::NpzArrays& arrays, const std::string& key, int rows,
                           const std::filesystem::path& path) {
  const std::string where = join_context(path.string(), key);
  const io::NdArray& array = arrays.at(key);
  if (array.shape.size() != 2 || array.shape[0] != rows)
    fail(where, "expected (" + std::to_string(rows) + ",K), got " + array.shape_string());
  const std::vector<float> values = io::to_c_order<float>(array, where);
  return Eigen::Map<const RowMatrixXf>(values.data(), array.shape[0], array.shape[1]);
}

}  // namespace

Model synthesize_default_animal() {
  const synth::BodyPlan plan = synth::build_animal_plan({});
  const synth::TriangleMesh skin = synth::synthesize_skin(plan, animal_resolution());
  // Shape component k: towards the blueprint with parameter k at one unit, the others 0.
  std::vector<synth::BodyPlan> moved;
  for (int k = 0; k < synth::kAnimalShapeParameters; ++k) {
    synth::AnimalShape unit{};
    unit[k] = 1.0;
    moved.push_back(synth::build_animal_plan(unit));
  }
  ModelArrays a = synth::rigged_arrays(plan, moved, skin, smal().parents, smal().joint_names);
  // SMAL has 41 components; the ones past the blueprint's parameters move nothing.
  RowMatrixXf shapedirs = RowMatrixXf::Zero(a.shapedirs.rows(), smal().shape);
  shapedirs.leftCols(a.shapedirs.cols()) = a.shapedirs;
  a.shapedirs = std::move(shapedirs);
  return Model(std::move(a), "default animal");
}

std::vector<Eigen::Vector3d> default_animal_skeleton() {
  return synth::build_animal_plan({}).joints;
}

AnimalIdentities default_animal_identities() {
  AnimalIdentities identities;
  const auto& means = synth::animal_family_means();
  identities.cluster_means.resize(synth::kAnimalFamilies, smal().shape);
  for (int f = 0; f < synth::kAnimalFamilies; ++f)
    identities.cluster_means.row(f) = as_betas(means[f]);
  // Round robin over the families, so any run of five toys has one of each.
  identities.toys_betas.resize(kToys, smal().shape);
  for (int i = 0; i < kToys; ++i) {
    RandomStream random(kToySeed, "default-animal-toys", i);
    synth::AnimalShape toy = means[i % synth::kAnimalFamilies];
    for (double& parameter : toy)
      parameter += kToySpread * random.normal();
    identities.toys_betas.row(i) = as_betas(toy);
  }
  return identities;
}

void save_default_animal_npz(const Model& animal, const AnimalIdentities& identities,
                             const std::filesystem::path& path) {
  // save_model_npz writes a model's own keys; the identities join them in the same archive (SMAL
  // ships them in a second file), so the model's are read back from a stored spool beside `path`.
  const std::filesystem::path spool = path.string() + ".model.partial";
  save_model_npz(animal, spool);
  io::NpzArrays arrays = io::read_npz(spool);
  std::filesystem::remove(spool);
  const auto add = [&arrays](const std::string& key, const RowMatrixXf& m) {
    arrays[key] =
        io::make_ndarray<float>(std::span<const float>(m.data(), m.size()), {m.rows(), m.cols()});
  };
  add("toys_betas", identities.toys_betas);
  add("cluster_means", identities.cluster_means);
  io::write_npz(path, arrays, io::NpzCompression::kDeflate);
}

std::optional<AnimalIdentities> load_animal_identities(const std::filesystem::path& path) {
  if (detect_model_format(path) != ModelFileFormat::kNpz) return std::nullopt;
  const io::NpzArrays arrays = io::read_npz(path);
  if (!arrays.contains("toys_betas") || !arrays.contains("cluster_means")) return std::nullopt;
  return AnimalIdentities{
      .toys_betas = identity_array(arrays, "toys_betas", kToys, path),
      .cluster_means = identity_array(arrays, "cluster_means", synth::kAnimalFamilies, path)};
}

std::filesystem::path default_animal_path() {
  return find_data_path("share/smplsynth/default_animal.npz", "SMPLSYNTH_DEFAULT_ANIMAL",
                        "default animal model file",
                        "build it with `smplsynth model synth` (the animal) and set "
                        "SMPLSYNTH_DEFAULT_ANIMAL to the file it writes, or pass `model`");
}

Model load_default_animal() {
  return load_model(default_animal_path());
}

}  // namespace smplsynth::body
