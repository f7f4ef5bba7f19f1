// smplsynth model convert IN OUT.npz — any supported model file to the canonical npz.
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "smplsynth/body/model_file.hpp"

namespace smplsynth::cli {
namespace {

struct ModelConvertOptions {
  std::string input;
  std::string output;
  bool quiet = false;
};

void run_model_convert(const ModelConvertOptions& options, Output& output) {
  refuse_output_over_input("output", options.output, {options.input});
  const body::Model model = body::load_model(options.input);
  body::save_model_npz(model, options.output);
  if (!options.quiet)
    output.out << "wrote " << options.output << ": " << model.vertex_count() << " vertices, "
               << model.joint_count() << " joints, " << model.shape_count() << " betas\n";
}

}  // namespace

void setup_model_convert(CLI::App& model, Output& output) {
  auto options = std::make_shared<ModelConvertOptions>();
  CLI::App* command = model.add_subcommand(
      "convert",
      "Write a model as the canonical npz (float32, dense J_regressor; docs/model-files.md)");
  command->add_option("input", options->input, "SMPL model file (.pkl or .npz)")->required();
  command->add_option("output", options->output, "output .npz")->required();
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_model_convert(*options, output); });
}

}  // namespace smplsynth::cli
