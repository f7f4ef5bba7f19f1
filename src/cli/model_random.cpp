// smplsynth model random --family F --out FILE.npz [--seed S] — a random model in the exact layout
// of one SMPL-family model, for trying every command on that layout (and benchmarking it) without
// the licensed file.
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "named_option.hpp"
#include "smplsynth/body/family.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/body/random_model.hpp"

namespace smplsynth::cli {
namespace {

struct ModelRandomOptions {
  std::string family;
  std::string out;
  std::uint64_t seed = 0;
  bool smplx_v1_0 = false;
  bool quiet = false;
};

void run_model_random(const ModelRandomOptions& options, Output& output) {
  const body::ModelFamily family =
      parse_named(body::kModelFamilyNames, options.family, "--family");
  const body::FamilyLayout& layout = body::family_layout(family);
  body::RandomModelOptions random;  // V and K: the family's own
  random.family = family;
  random.smplx_v1_0 = options.smplx_v1_0;
  random.seed = options.seed;
  const body::Model model = body::make_random_model(random);
  body::save_model_npz(model, options.out, io::NpzCompression::kDeflate);
  if (!options.quiet)
    output.out << "wrote " << options.out << ": a random " << layout.title << " model (seed "
               << options.seed << "), " << model.vertex_count() << " vertices, "
               << model.face_count() << " faces, " << model.joint_count() << " joints, "
               << model.shape_count() << " shape components\n";
}

}  // namespace

void setup_model_random(CLI::App& model, Output& output) {
  auto options = std::make_shared<ModelRandomOptions>();
  CLI::App* command = model.add_subcommand(
      "random",
      "Write a random model in the exact layout of SMPL, SMPL+H, SMPL-X, MANO or SMAL (array "
      "sizes, kinematic tree, joint names, hand PCA): not a body, a fixture for every command");
  command->add_option("--family", options->family, "smpl, smplh, smplx, mano or smal")
      ->required()
      ->check(one_of(body::kModelFamilyNames));
  command->add_option("--out", options->out, "output .npz")->required();
  command->add_option("--seed", options->seed, "seed of the random arrays")->capture_default_str();
  command->add_flag("--smplx-v1.0", options->smplx_v1_0,
                    "SMPL-X v1.0's 10 shape + 10 expression components instead of 300 + 100");
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_model_random(*options, output); });
}

}  // namespace smplsynth::cli
