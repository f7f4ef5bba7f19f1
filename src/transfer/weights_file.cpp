#include "smplsynth/transfer/weights_file.hpp"

#include <span>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/version.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/hdf5.hpp"
#include "smplsynth/io/torch_checkpoint.hpp"

namespace smplsynth::transfer {
namespace {

namespace h5 = io::hdf5;

// The string attribute `name` of the root, or Error saying the file is not smplsynth weights.
std::string expect_string(const h5::Group& root, std::string_view name,
                          const std::filesystem::path& path) {
  if (!root.has_attribute(name))
    fail(path.string(), "not smplsynth weights: no '" + std::string(name) +
                            "' attribute (expected an HDF5 file made by `smplsynth weights "
                            "convert`, docs/weights-format.md)");
  return root.string_attribute(name);
}

io::StateDict read_hdf5_state_dict(const std::filesystem::path& path) {
  const h5::File file = h5::File::open(path);
  const h5::Group root = file.root();
  const std::string where = path.string();
  if (const std::string format = expect_string(root, "format", path); format != kWeightsFormat)
    fail(where, "format: expected \"" + std::string(kWeightsFormat) + "\", got \"" + format +
                    "\" (is it a dataset file? weights come from `smplsynth weights convert`)");
  if (const std::int64_t version = root.integer_attribute("format_version");
      version != kWeightsFormatVersion)
    fail(where, "format_version: expected " + std::to_string(kWeightsFormatVersion) + ", got " +
                    std::to_string(version) + " (made by a newer smplsynth?)");
  if (const std::string architecture = expect_string(root, "architecture", path);
      architecture != kWeightsArchitecture)
    fail(where, "architecture: expected \"" + std::string(kWeightsArchitecture) + "\", got \"" +
                    architecture + "\"");
  const h5::Group parameters = root.open_group(kWeightsGroup);
  io::StateDict dict;
  for (const std::string& key : parameters.children())
    dict.tensors.push_back({key, parameters.open_dataset(key).read()});
  return dict;
}

}  // namespace

WeightsFormat detect_weights_format(const std::filesystem::path& path) {
  if (h5::File::is_hdf5(path)) return WeightsFormat::kHdf5;
  // Both PyTorch formats are told apart by their first bytes (a zip's "PK", a pickle's protocol).
  const std::vector<std::byte> head = io::read_file_head(path, 8);
  if (const auto torch = io::detect_torch_format(head))
    return *torch == io::TorchFormat::kZip ? WeightsFormat::kTorchZip : WeightsFormat::kTorchLegacy;
  fail(path.string(),
       "not a weights file: expected a PyTorch checkpoint (torch.save of a state_dict) or "
       "smplsynth HDF5 weights");
}

io::StateDict read_weights_state_dict(const std::filesystem::path& path) {
  switch (detect_weights_format(path)) {
    case WeightsFormat::kTorchLegacy:
    case WeightsFormat::kTorchZip:
      return io::read_torch_checkpoint(path);
    case WeightsFormat::kHdf5:
      return read_hdf5_state_dict(path);
  }
  fail(path.string(), "unknown weights format");
}

NptWeights load_npt_weights(const std::filesystem::path& path) {
  return naming_memory(path.string(), "reading it", [&] {
    return npt_weights_from_state_dict(read_weights_state_dict(path), path.string());
  });
}

void write_hdf5_weights(const std::filesystem::path& path, const NptWeights& weights,
                        const WeightsSource& source) {
  io::write_then_publish(path, [&](const std::filesystem::path& partial) {
    h5::File file = h5::File::create(partial);
    {
      h5::Group root = file.root();
      // 1. What the file is (checked on reading), then what it holds and where it came from.
      root.set_attribute("format", kWeightsFormat);
      root.set_attribute("format_version", kWeightsFormatVersion);
      root.set_attribute("architecture", kWeightsArchitecture);
      root.set_attribute("generator", generator_name());
      root.set_attribute("widths", weights.widths().to_string());
      root.set_attribute("parameter_count", weights.parameter_count());
      root.set_attribute("source_file", source.file);
      root.set_attribute("source_format", source.format);
      root.set_attribute("source_sha256", source.sha256);
      // 2. One float32 dataset per parameter, in PyTorch's module order and shapes.
      h5::Group parameters = root.create_group(kWeightsGroup);
      for (const io::NamedTensor& tensor : to_state_dict(weights).tensors)
        parameters.create_dataset(tensor.key, tensor.array.dtype, tensor.array.shape)
            .write_rows(0, std::span<const std::byte>(tensor.array.data));
    }
    file.close();  // reports write errors (a full disk) before the file gets its name
  });
}

}  // namespace smplsynth::transfer
