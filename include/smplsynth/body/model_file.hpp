// SMPL model files: the official .pkl (read directly, no Python) and .npz, and the canonical npz.
#pragma once

#include <filesystem>
#include <string_view>

#include "smplsynth/body/model.hpp"
#include "smplsynth/body/reference_forward.hpp"
#include "smplsynth/io/npz.hpp"

namespace smplsynth::body {

enum class ModelFileFormat { kNpz, kPickle };
std::string_view to_string(ModelFileFormat format);  // "npz (numpy zip archive)", ...

// Recognises a model file by its first bytes; Error when it is neither kind.
ModelFileFormat detect_model_format(const std::filesystem::path& path);

// Reads an SMPL-family model file, recognised by its content, not its name:
//  * .npz — numpy arrays under the official keys;
//  * .pkl — the official Python 2 pickle (chumpy Ch arrays, scipy csc J_regressor), or the same
//    objects pickled by Python 3 at protocol 2.
// Keys (docs/model-files.md): v_template (V,3), shapedirs (V,3,K) with any K, posedirs (V,3,9(J−1))
// or absent, J_regressor (J,V) dense or scipy-sparse, weights (V,J), kintree_table (2,J) whose root
// parent is −1 or 4294967295, f (F,3) of any integer type, and optionally joint_names (J,) text
// (the family's names otherwise, family.hpp), hand PCA hands_componentsl/r (45,45) and
// hands_meanl/r (45,) (SMPL+H's merged pkl, SMPL-X) or MANO's hands_components and hands_mean.
// SMPL-X's expression components are the last of shapedirs' (expression_count_of). Other keys
// are ignored. All values are converted to float32 / int32. Errors name the file and key and the
// expected shape: "MANO_RIGHT.pkl: hands_components: expected (45,45), got (45,44)".
Model load_model(const std::filesystem::path& path);

// The same file's arrays in double, as stored, for the reference forward pass; the file passes
// load_model's checks first (its errors are load_model's).
ReferenceModel load_reference_model(const std::filesystem::path& path);

// Writes `model` as the canonical npz, atomically:
//   v_template float32 (V,3); shapedirs float32 (V,3,K); posedirs float32 (V,3,P) (omitted when
//   the model has none); J_regressor float32 (J,V) dense; weights float32 (V,J) dense;
//   kintree_table uint32 (2,J) with the root's parent 4294967295, as in the official files;
//   f uint32 (F,3); joint_names '<U' (J,) text; the hand PCA, when the model has it, float32
//   under load_model's keys (MANO's for a MANO tree).
// The bytes depend only on the model, so converting the .pkl and the .npz of one model gives the
// same file.
void save_model_npz(const Model& model, const std::filesystem::path& path,
                    io::NpzCompression compression = io::NpzCompression::kStored);
// The arrays save_model_npz writes, by key.
io::NpzArrays model_file_arrays(const Model& model);

}  // namespace smplsynth::body
