#include "smplsynth/dataset/obj_tree.hpp"

#include <span>
#include <vector>

#include "smplsynth/body/forward.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/dataset/samples.hpp"
#include "smplsynth/io/file.hpp"
#include "smplsynth/io/obj_text.hpp"

namespace smplsynth::dataset {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kBatch = 64;  // meshes per forward pass

std::string list_text(const Plan& plan, const SplitPlan& split) {
  std::string text;
  for (std::int64_t n = 0; n < split.triplets; ++n) {
    const TripletDraw t = draw_triplet(plan, split, n);
    text += obj_mesh_name(plan, t.identity, t.identity_pose) + " " +
            obj_mesh_name(plan, t.pose_identity, t.pose) + " " +
            obj_mesh_name(plan, t.identity, t.pose) + "\n";
  }
  return text;
}

}  // namespace

std::string obj_mesh_name(const Plan& plan, std::int64_t identity, std::int64_t pose) {
  return (plan.obj_names == ObjNames::kId ? "id" : "") + std::to_string(identity) + "_" +
         std::to_string(pose) + ".obj";
}

std::string obj_mesh_text(const Plan& plan, const SampleMaker& parameters, const body::Model& model,
                          std::int64_t identity, std::int64_t pose, std::string_view face_lines) {
  std::string text;
  if (plan.streams == Streams::kNptReleased) {
    const body::ReferenceBody made = parameters.reference_body(identity, pose);
    io::append_obj_fixed6(text, std::span<const double>(made.vertices.data(), made.vertices.size()),
                          face_lines);
    return text;
  }
  const std::span<const float> b = parameters.identity_betas(identity),
                               q = parameters.pose_parameters(pose);
  const body::Body made =
      body::forward_body(model, Eigen::Map<const Eigen::VectorXf>(b.data(), b.size()),
                         Eigen::Map<const Eigen::VectorXf>(q.data(), q.size()));
  io::append_obj(text, std::span<const float>(made.vertices.data(), made.vertices.size()),
                 face_lines);
  return text;
}

std::string obj_list_name(std::string_view split) {
  if (split == "test-seen") return "supervised_list_obj.txt";
  if (split == "test-unseen") return "unsupervised_list_obj.txt";
  return std::string(split) + "_list_obj.txt";
}

ObjTreeResult write_obj_tree(const Plan& plan, const body::Model& model, const fs::path& dir,
                             bool resume, const std::atomic<bool>* stop,
                             const std::function<void(std::int64_t)>& progress) {
  ObjTreeResult result;
  result.total = plan.identities * plan.poses;
  const SampleMaker parameters(plan, model);
  const int B = parameters.beta_count();
  const std::int64_t V = model.vertex_count();

  // 1. The meshes still to make, identity-major.
  std::vector<std::pair<std::int64_t, std::int64_t>> todo;
  for (std::int64_t i = 0; i < plan.identities; ++i) {
    for (std::int64_t p = 0; p < plan.poses; ++p) {
      std::error_code ignored;
      if (resume && fs::is_regular_file(dir / obj_mesh_name(plan, i, p), ignored)) {
        ++result.kept;
        continue;
      }
      todo.emplace_back(i, p);
    }
  }
  if (progress && result.kept > 0) progress(result.kept);

  // 2. Batches: one forward pass, then every mesh formatted and written in parallel.
  const std::vector<std::int32_t> faces(model.arrays().faces.data(),
                                        model.arrays().faces.data() + model.arrays().faces.size());
  const std::string face_lines = io::obj_face_lines(faces);
  body::ForwardPass pass(model);
  body::BodyBatch bodies;
  RowMatrixXf betas, poses;
  for (std::size_t first = 0; first < todo.size(); first += kBatch) {
    if (stop && stop->load()) {
      result.interrupted = true;
      return result;
    }
    const std::int64_t count = std::min<std::int64_t>(kBatch, todo.size() - first);
    // The authors' streams make each mesh on its own in float64 (obj_mesh_text), ours in batches.
    const bool batched = plan.streams == Streams::kCounter;
    if (batched) {
      betas.resize(count, B);
      poses.resize(count, 3 * model.joint_count());
      for (std::int64_t b = 0; b < count; ++b) {
        const auto [i, p] = todo[first + static_cast<std::size_t>(b)];
        betas.row(b) = Eigen::Map<const Eigen::RowVectorXf>(parameters.identity_betas(i).data(), B);
        poses.row(b) = Eigen::Map<const Eigen::RowVectorXf>(parameters.pose_parameters(p).data(),
                                                            poses.cols());
      }
      pass.run(betas, poses, RowMatrixXf(0, 3), bodies);
    }
    std::int64_t bytes = 0;
    std::string failure;
#pragma omp parallel for schedule(dynamic) reduction(+ : bytes)
    for (std::int64_t b = 0; b < count; ++b) {
      const auto [i, p] = todo[first + static_cast<std::size_t>(b)];
      std::string text;
      if (batched)
        io::append_obj(text, std::span<const float>(bodies.vertices.row(b).data(), V * 3),
                       face_lines);
      else
        text = obj_mesh_text(plan, parameters, model, i, p, face_lines);
      try {
        io::write_file_atomically(dir / obj_mesh_name(plan, i, p), std::as_bytes(std::span(text)),
                                  io::Sync::kLater);
        bytes += static_cast<std::int64_t>(text.size());
      } catch (const Error& error) {
#pragma omp critical
        failure = error.what();
      }
    }
    if (!failure.empty()) throw Error(failure);
    result.written += count;
    result.bytes += bytes;
    if (progress) progress(count);
  }

  // 3. The lists, then everything to disk.
  for (const SplitPlan& split : plan.splits) {
    const std::string text = list_text(plan, split);
    io::write_file_atomically(dir / obj_list_name(split.name), std::as_bytes(std::span(text)),
                              io::Sync::kLater);
  }
  io::sync_file_system(dir);
  return result;
}

}  // namespace smplsynth::dataset
