// smplsynth weights info FILE — what a weights file holds: its format, its tensors, and whether
// they are an NPT network (and of which widths).
#include <algorithm>
#include <iomanip>
#include <memory>
#include <ostream>
#include <vector>

#include "commands.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/io/hdf5.hpp"
#include "smplsynth/transfer/weights_file.hpp"

namespace smplsynth::cli {
namespace {

struct WeightsInfoOptions {
  std::string file;
};

// HDF5 weights record where they came from; show it, in the order docs/weights-format.md lists
// the attributes (then any others, by name).
void print_hdf5_attributes(const std::string& file, std::ostream& out) {
  const io::hdf5::Group root = io::hdf5::File::open(file).root();
  std::vector<std::string> names{"format",      "format_version",  "architecture",
                                 "widths",      "parameter_count", "generator",
                                 "source_file", "source_format",   "source_sha256"};
  std::erase_if(names, [&](const std::string& name) { return !root.has_attribute(name); });
  std::vector<std::string> others = root.attribute_names();
  std::sort(others.begin(), others.end());
  for (const std::string& name : others)
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  for (const std::string& name : names) {
    const io::hdf5::AttributeValue value = root.attribute(name);
    out << "  " << std::left << std::setw(16) << name << std::right << " ";
    switch (value.kind) {
      case io::hdf5::AttributeValue::Kind::kString:
        out << value.text;
        break;
      case io::hdf5::AttributeValue::Kind::kInteger:
        out << value.integer;
        break;
      case io::hdf5::AttributeValue::Kind::kReal:
        out << value.real;
        break;
    }
    out << "\n";
  }
}

void run_weights_info(const WeightsInfoOptions& options, Output& output) {
  const transfer::WeightsFormat format = transfer::detect_weights_format(options.file);
  const io::StateDict dict = transfer::read_weights_state_dict(options.file);
  std::ostream& out = output.out;
  out << "file:        " << options.file << "\n";
  out << "format:      " << transfer::to_string(format) << "\n";
  out << "sha256:      " << sha256_file(options.file) << "\n";
  out << "tensors:     " << dict.tensors.size() << ", " << dict.element_count() << " elements\n";
  // Not an NPT network is a finding here, not a failure: the tensors are still worth listing.
  try {
    const transfer::NptWeights weights = transfer::npt_weights_from_state_dict(dict, options.file);
    out << "network:     NPT, " << weights.widths().to_string() << ", " << weights.parameter_count()
        << " parameters (both variants: --variant original|maxpool)\n";
  } catch (const Error& e) {
    out << "network:     not an NPT network (" << e.what() << ")\n";
  }
  if (format == transfer::WeightsFormat::kHdf5) {
    out << "attributes:\n";
    print_hdf5_attributes(options.file, out);
  }
  // Sorted by key, so that a checkpoint and its HDF5 conversion list the same lines.
  std::vector<const io::NamedTensor*> sorted;
  for (const io::NamedTensor& tensor : dict.tensors)
    sorted.push_back(&tensor);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->key < b->key; });
  out << "tensors (key, dtype, shape; sorted by key):\n";
  for (const io::NamedTensor* tensor : sorted)
    out << "  " << std::left << std::setw(56) << tensor->key << std::right << " " << std::setw(7)
        << io::to_string(tensor->array.dtype) << " " << tensor->array.shape_string() << "\n";
}

}  // namespace

void setup_weights_info(CLI::App& weights, Output& output) {
  auto options = std::make_shared<WeightsInfoOptions>();
  CLI::App* command = weights.add_subcommand(
      "info", "What a weights file holds: format, NPT widths and parameter count, every tensor");
  command
      ->add_option("file", options->file,
                   "a PyTorch checkpoint (legacy or zip) or smplsynth HDF5 weights")
      ->required();
  command->callback([options, &output] { run_weights_info(*options, output); });
}

}  // namespace smplsynth::cli
