// smplsynth model synth --out FILE.npz [--seed S] — writes the built-in default body.
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/model_file.hpp"

namespace smplsynth::cli {
namespace {

struct ModelSynthOptions {
  std::string out;
  std::uint64_t seed = 0;
  bool quiet = false;
};

void run_model_synth(const ModelSynthOptions& options, Output& output) {
  const body::Model model = body::synthesize_default_body(options.seed);
  // Deflated: the zero posedirs are 17 of its 19.5 MB.
  body::save_model_npz(model, options.out, io::NpzCompression::kDeflate);
  if (!options.quiet)
    output.out << "wrote " << options.out << ": the default body (seed " << options.seed << "), "
               << model.vertex_count() << " vertices, " << model.face_count() << " faces\n";
}

}  // namespace

void setup_model_synth(CLI::App& model, Output& output) {
  auto options = std::make_shared<ModelSynthOptions>();
  CLI::App* command = model.add_subcommand(
      "synth",
      "Write the built-in default body (procedural SMPL-layout model; docs/default-body.md)");
  command->add_option("--out", options->out, "output .npz")->required();
  command->add_option("--seed", options->seed, "0 = the default body; others vary its proportions")
      ->capture_default_str();
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_model_synth(*options, output); });
}

}  // namespace smplsynth::cli
