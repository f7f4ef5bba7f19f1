// smplsynth forward --model M --params P.npz --out O.npz — the scriptable forward pass.
#include "smplsynth/body/forward.hpp"

#include <algorithm>
#include <memory>
#include <ostream>

#include "body_params.hpp"
#include "commands.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/threading.hpp"
#include "smplsynth/io/npz.hpp"

namespace smplsynth::cli {
namespace {

constexpr int kChunk = 64;  // bodies per forward call: bounds the memory

struct ForwardOptions {
  std::string model;
  std::string params;
  std::string out;
  int threads = 0;
  bool quiet = false;
};

void run_forward(const ForwardOptions& options, Output& output) {
  set_thread_count(options.threads);
  refuse_output_over_input("--out", options.out, {options.params, options.model});
  const body::Model model =
      options.model.empty() ? body::load_default_model() : body::load_model(options.model);
  const BodyParams params = read_body_params(options.params, model);
  const auto& [betas, pose, transl] = params;
  const std::int64_t K = pose.rows();

  // Streamed to the archive a chunk at a time: memory stays one chunk whatever K is.
  const std::int64_t V = model.vertex_count(), J = model.joint_count();
  io::NpzWriter out(options.out);
  const std::size_t vertices = out.spool("vertices", io::DType::kFloat32, {K, V, 3});
  const std::size_t joints = out.spool("joints", io::DType::kFloat32, {K, J, 3});
  body::ForwardPass pass(model);
  body::BodyBatch batch;
  for (std::int64_t first = 0; first < K; first += kChunk) {
    const std::int64_t count = std::min<std::int64_t>(kChunk, K - first);
    pass.run(betas.middleRows(first, count), pose.middleRows(first, count),
             transl.middleRows(first, count), batch);
    out.append(vertices, std::span<const float>(batch.vertices.data(), batch.vertices.size()));
    out.append(joints, std::span<const float>(batch.joints.data(), batch.joints.size()));
  }
  const FaceMatrix& f = model.arrays().faces;
  out.add("faces", io::make_ndarray<std::int32_t>(std::span(f.data(), f.size()), {f.rows(), 3}));
  out.commit();
  if (!options.quiet)
    output.out << "posed " << K << " bodies of " << V << " vertices; wrote " << options.out << "\n";
}

}  // namespace

void setup_forward(CLI::App& app, Output& output) {
  auto options = std::make_shared<ForwardOptions>();
  CLI::App* command = app.add_subcommand(
      "forward", "Pose bodies: P.npz (betas, pose, transl) to O.npz (vertices, joints, faces)");
  command->add_option("--model", options->model,
                      "SMPL model file (.pkl or .npz); default: the built-in default body");
  command
      ->add_option("--params", options->params,
                   "npz with betas (B,K) and pose (B,3J) axis-angle radians, every joint root "
                   "first; or smplx's arguments instead of pose: global_orient (B,3), body_pose, "
                   "left_hand_pose, right_hand_pose, jaw_pose, leye_pose, reye_pose, hand_pose, "
                   "expression (the model's family's; docs/model-files.md), with smplx's hand "
                   "options as 0-d scalars: use_pca (default 1: hands are PCA coefficients), "
                   "num_pca_comps (6), flat_hand_mean (0: the hand mean is added); optional transl "
                   "(B,3) metres")
      ->required();
  command->add_option("--out", options->out, "output npz: vertices (B,V,3), joints (B,J,3), faces")
      ->required();
  add_threads_option(*command, options->threads);
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_forward(*options, output); });
}

}  // namespace smplsynth::cli
