// The built-in default body: a procedural, SMPL-compatible human model made by smplsynth itself,
// so the tool runs with no downloaded model (the official SMPL files cannot be redistributed).
// docs/default-body.md describes it: mesh, skeleton, weights, regressor and shape space. Beside
// it, the default animal: a procedural quadruped in SMAL's layout (docs/default-animal.md).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "smplsynth/body/model.hpp"

namespace smplsynth::body {

// Builds the default body: V = 6890, F = 13776, SMPL's 24 joints, 10 shape components, zero
// pose correctives (posedirs (6890,3,207) of zeros). Deterministic: the same seed gives the same
// arrays, bit for bit. Seed 0 is the default body; other seeds move its proportions a little
// (a different mean person). Takes a few seconds.
Model synthesize_default_body(std::uint64_t seed = 0);

// The default body's skeleton at rest (betas 0): joint positions in metres, SMPL order. The
// model's J_regressor reproduces them from v_template.
std::array<Eigen::Vector3d, kSmplJointCount> default_body_skeleton(std::uint64_t seed = 0);

// The default body's model file, written at build time by `smplsynth model synth` and installed
// beside the executable: $SMPLSYNTH_DEFAULT_MODEL if set, else share/smplsynth/default_body.npz
// in the executable's folder or its parent. Throws Error naming the places it looked.
std::filesystem::path default_model_path();

// load_model(default_model_path()).
Model load_default_model();

// Builds the default animal: SMAL's layout (family_layout(ModelFamily::kSmal)): V = 3889,
// F = 7774, SMAL's 33 joints, 41 shape components of which the first 16 are meaningful and the
// rest zero, zero pose correctives (posedirs (3889,3,288) of zeros). Deterministic, bit for bit.
// Takes a few seconds.
Model synthesize_default_animal();

// The default animal's skeleton at rest (betas 0): 33 joint positions, metres, SMAL order; x
// forward, y left, z up. The model's J_regressor reproduces them from v_template.
std::vector<Eigen::Vector3d> default_animal_skeleton();

// SMAL's five families, in the order of its cluster_means.
inline constexpr std::array<std::string_view, 5> kAnimalFamilyNames = {"cats", "dogs", "horses",
                                                                       "cows", "hippos"};

// The default animal's built-in identities, in the place of SMAL's smal_CVPR2017_data.pkl.
struct AnimalIdentities {
  RowMatrixXf toys_betas;     // 41×K betas: the 41 toys; toy i is of family i mod 5
  RowMatrixXf cluster_means;  // 5×K betas: the family means, kAnimalFamilyNames' order
};

// The identities the default animal is built with. Deterministic.
AnimalIdentities default_animal_identities();

// Writes the default animal as save_model_npz does, deflated, with its identities beside the
// model's keys: toys_betas float32 (41,K) and cluster_means float32 (5,K).
void save_default_animal_npz(const Model& animal, const AnimalIdentities& identities,
                             const std::filesystem::path& path);

// The identities a model file holds (the keys toys_betas and cluster_means of an npz), or nullopt
// when it has none (every file but the default animal's). Error naming the file and key when they
// are there but not (N,K) float arrays with N = 41 and 5.
std::optional<AnimalIdentities> load_animal_identities(const std::filesystem::path& path);

// The default animal's model file, written at build time by `smplsynth model synth --animal`:
// $SMPLSYNTH_DEFAULT_ANIMAL if set, else share/smplsynth/default_animal.npz beside the
// executable, as default_model_path().
std::filesystem::path default_animal_path();

// load_model(default_animal_path()).
Model load_default_animal();

// The file a command's model argument names: empty or "default-body" is default_model_path(),
// "default-animal" default_animal_path(), anything else a path.
std::filesystem::path model_argument_path(std::string_view text);

// load_model(model_argument_path(text)).
Model load_model_argument(std::string_view text);

}  // namespace smplsynth::body
