// smplsynth model synth --out FILE.npz [--seed S] [--animal] — writes the built-in default body,
// or the default animal.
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
  bool animal = false;
  bool quiet = false;
};

void run_model_synth(const ModelSynthOptions& options, Output& output) {
  if (options.animal && options.seed != 0)
    fail_usage("--seed", "the default animal has no seeds; leave --seed out with --animal");
  const body::Model model = options.animal ? body::synthesize_default_animal()
                                           : body::synthesize_default_body(options.seed);
  // Deflated, both: the zero posedirs are most of either file (17 of the body's 19.5 MB).
  if (options.animal)
    body::save_default_animal_npz(model, body::default_animal_identities(), options.out);
  else
    body::save_model_npz(model, options.out, io::NpzCompression::kDeflate);
  if (!options.quiet)
    output.out << "wrote " << options.out << ": "
               << (options.animal ? "the default animal"
                                  : "the default body (seed " + std::to_string(options.seed) + ")")
               << ", " << model.vertex_count() << " vertices, " << model.face_count() << " faces\n";
}

}  // namespace

void setup_model_synth(CLI::App& model, Output& output) {
  auto options = std::make_shared<ModelSynthOptions>();
  CLI::App* command = model.add_subcommand(
      "synth",
      "Write the built-in default body (procedural SMPL-layout model; docs/default-body.md), or "
      "with --animal the default animal (SMAL layout; docs/default-animal.md)");
  command->add_option("--out", options->out, "output .npz")->required();
  command->add_option("--seed", options->seed, "0 = the default body; others vary its proportions")
      ->capture_default_str();
  command->add_flag("--animal", options->animal,
                    "the default animal (SMAL's layout, with its 41 toys) instead of the body");
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_model_synth(*options, output); });
}

}  // namespace smplsynth::cli
