// Files that hold NPT weights: PyTorch checkpoints (torch_checkpoint.hpp, both formats) and
// smplsynth's own HDF5 weights format (docs/weights-format.md). The format is told by the file's
// first bytes, not by its name.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "smplsynth/core/named_values.hpp"
#include "smplsynth/io/state_dict.hpp"
#include "smplsynth/transfer/npt_weights.hpp"

namespace smplsynth::transfer {

// The root attributes that mark an HDF5 file as smplsynth weights (docs/weights-format.md).
inline constexpr std::string_view kWeightsFormat = "smplsynth-npt-weights";
inline constexpr std::int64_t kWeightsFormatVersion = 1;
inline constexpr std::string_view kWeightsArchitecture = "npt";
// The group that holds one dataset per state_dict key.
inline constexpr std::string_view kWeightsGroup = "parameters";

enum class WeightsFormat { kTorchLegacy, kTorchZip, kHdf5 };
// "PyTorch legacy (< 1.6)", "PyTorch zip (>= 1.6)", "smplsynth HDF5".
inline constexpr std::array<NamedValue<WeightsFormat>, 3> kWeightsFormatNames{
    {{WeightsFormat::kTorchLegacy, "PyTorch legacy (< 1.6)"},
     {WeightsFormat::kTorchZip, "PyTorch zip (>= 1.6)"},
     {WeightsFormat::kHdf5, "smplsynth HDF5"}}};
inline std::string_view to_string(WeightsFormat format) {
  return name_of(kWeightsFormatNames, format);
}

// The format of `path`; Error naming the file when it is none of them.
WeightsFormat detect_weights_format(const std::filesystem::path& path);

// The tensors of a weights file in any of the formats, under their state_dict keys: a
// checkpoint's in its order, an HDF5 file's sorted by key. For HDF5, Error naming the file when
// the format attributes are missing or of a newer version, or the architecture is not "npt".
io::StateDict read_weights_state_dict(const std::filesystem::path& path);

// read_weights_state_dict, then npt_weights_from_state_dict (errors name the file and the key).
NptWeights load_npt_weights(const std::filesystem::path& path);

// Where HDF5 weights came from, recorded in their root attributes (informative only).
struct WeightsSource {
  std::string file;    // the file converted, as the user named it
  std::string format;  // to_string(WeightsFormat) of that file
  std::string sha256;  // of its bytes, 64 hex digits
};

// Writes `weights` as smplsynth HDF5 weights (docs/weights-format.md): every parameter under its
// official key, float32, in PyTorch's shapes (a Conv1d weight is Cout×Cin×1, a bias Cout).
// Atomic: `path` appears complete or not at all (built as `path`.partial, then renamed).
void write_hdf5_weights(const std::filesystem::path& path, const NptWeights& weights,
                        const WeightsSource& source);

}  // namespace smplsynth::transfer
