// A model written as the official files are, for tests: an .npz as numpy's savez writes the
// AMASS and SMPL-X ones, a .pkl as the Python 2 pickles of SMPL, SMPL+H and MANO.
#pragma once

#include <filesystem>

#include "smplsynth/body/model.hpp"
#include "smplsynth/io/npz.hpp"

namespace smplsynth::testing {

// Writes `arrays` (body::model_file_arrays' keys, possibly changed by the test) to `path`, by its
// extension: ".npz" a stored zip of .npy members; ".pkl" a protocol-2 pickle of a dict of numpy
// arrays whose keys are Python 2 str, with J_regressor a scipy csc_matrix of float64 as in the
// official files. Text arrays (joint_names) have no place in a .pkl and are left out of it.
void write_official_arrays(const io::NpzArrays& arrays, const std::filesystem::path& path);

// The model's arrays without joint_names (the official files do not name the joints), written so.
void write_official_model(const body::Model& model, const std::filesystem::path& path);

}  // namespace smplsynth::testing
