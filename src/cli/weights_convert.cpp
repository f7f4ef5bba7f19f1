// smplsynth weights convert CKPT OUT.h5 — NPT weights (a PyTorch checkpoint, or HDF5 weights) as
// smplsynth HDF5 weights (docs/weights-format.md).
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/transfer/weights_file.hpp"

namespace smplsynth::cli {
namespace {

struct WeightsConvertOptions {
  std::string input;
  std::string output;
  bool quiet = false;
};

void run_weights_convert(const WeightsConvertOptions& options, Output& output) {
  // A mistyped output name must not overwrite a checkpoint with HDF5 bytes.
  const std::filesystem::path out(options.output);
  if (out.extension() != ".h5" && out.extension() != ".hdf5")
    fail(options.output, "the output must end in .h5 or .hdf5 (smplsynth HDF5 weights)");
  refuse_output_over_input("output", options.output, {options.input});

  const transfer::WeightsFormat format = transfer::detect_weights_format(options.input);
  // Loading checks the architecture, so an HDF5 weights file always holds a whole NPT network.
  const transfer::NptWeights weights = transfer::load_npt_weights(options.input);
  transfer::write_hdf5_weights(
      out, weights,
      {options.input, std::string(transfer::to_string(format)), sha256_file(options.input)});
  if (!options.quiet)
    output.out << "wrote " << options.output << ": NPT " << weights.widths().to_string() << ", "
               << weights.parameter_count() << " parameters (from " << options.input << ", "
               << transfer::to_string(format) << ")\n";
}

}  // namespace

void setup_weights_convert(CLI::App& weights, Output& output) {
  auto options = std::make_shared<WeightsConvertOptions>();
  CLI::App* command = weights.add_subcommand(
      "convert", "Write NPT weights as smplsynth HDF5 weights (docs/weights-format.md)");
  command
      ->add_option("input", options->input,
                   "NPT weights: a PyTorch checkpoint (torch.save(state_dict), legacy or zip) or "
                   "smplsynth HDF5 weights")
      ->required();
  command->add_option("output", options->output, "output .h5")->required();
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_weights_convert(*options, output); });
}

}  // namespace smplsynth::cli
