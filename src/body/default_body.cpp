#include "smplsynth/body/default_body.hpp"

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/data_files.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "synth/body_plan.hpp"
#include "synth/synthesis.hpp"

namespace smplsynth::body {
namespace {

// SMPL's 6890 vertices (2V − 4 = 13776 faces for a closed genus-0 mesh); a 7 mm grid is fine
// enough for the 3 cm thick hands.
constexpr synth::SkinResolution kResolution{
    .vertices = 6890, .grid_step = 0.007, .relax_steps = 30};

synth::ShapeVector mean_shape(std::uint64_t seed) {
  synth::ShapeVector shape{};
  if (seed == 0) return shape;
  RandomStream random(seed, "default-body-mean", 0);
  for (double& s : shape)
    s = 0.5 * random.normal();
  return shape;
}

}  // namespace

Model synthesize_default_body(std::uint64_t seed) {
  const synth::ShapeVector mean = mean_shape(seed);
  const synth::BodyPlan plan = synth::build_plan(mean);
  const synth::TriangleMesh skin = synth::synthesize_skin(plan, kResolution);
  // Shape component k: towards the blueprint with parameter k at one unit, the others 0.
  std::vector<synth::BodyPlan> moved;
  for (int k = 0; k < synth::kShapeParameters; ++k) {
    synth::ShapeVector unit{};
    unit[k] = 1.0;
    moved.push_back(synth::build_plan(unit));
  }
  return Model(synth::rigged_arrays(plan, moved, skin, smpl_parents(), smpl_joint_names()),
               "default body");
}

std::array<Eigen::Vector3d, kSmplJointCount> default_body_skeleton(std::uint64_t seed) {
  const std::vector<Eigen::Vector3d> joints = synth::build_plan(mean_shape(seed)).joints;
  std::array<Eigen::Vector3d, kSmplJointCount> skeleton;
  std::copy(joints.begin(), joints.end(), skeleton.begin());
  return skeleton;
}

std::filesystem::path default_model_path() {
  return find_data_path("share/smplsynth/default_body.npz", "SMPLSYNTH_DEFAULT_MODEL",
                        "default body model file",
                        "build it with `smplsynth model synth` and set "
                        "SMPLSYNTH_DEFAULT_MODEL to the file it writes, or pass `model`");
}

Model load_default_model() {
  return load_model(default_model_path());
}

std::filesystem::path model_argument_path(std::string_view text) {
  if (text.empty() || text == "default-body") return default_model_path();
  if (text == "default-animal") return default_animal_path();
  return std::filesystem::path(text);
}

Model load_model_argument(std::string_view text) {
  return load_model(model_argument_path(text));
}

}  // namespace smplsynth::body
