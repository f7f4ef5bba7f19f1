#include "smplsynth/dataset/mesh_tree.hpp"

#include <array>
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

// What a tree layout's files are called and hold: one row per layout (mesh_tree.hpp).
struct TreeLayout {
  Layout layout;
  io::MeshFormat format;
  std::string_view mesh_prefix;  // before "{i}_{p}.<format>" (npt-obj: "id", or "" when plain)
  std::array<std::pair<std::string_view, std::string_view>, 2> named_lists;  // (split, list)
  std::string_view list_prefix, list_suffix;  // around any other split's name
};
constexpr std::array<TreeLayout, 2> kTreeLayouts{{
    {Layout::kNptObj,
     io::MeshFormat::kObj,
     "id",
     {{{"test-seen", "supervised_list_obj.txt"}, {"test-unseen", "unsupervised_list_obj.txt"}}},
     "",
     "_list_obj.txt"},
    // 3D-CoreNet's data/animal_data.py and test.py (MAPConNet's the same).
    {Layout::kPlyTree, io::MeshFormat::kPly, "toy_", {}, "animal_", "_list"},
}};

const TreeLayout& tree_layout(const Plan& plan) {
  for (const TreeLayout& tree : kTreeLayouts)
    if (tree.layout == plan.layout) return tree;
  SMPLSYNTH_CHECK(false);  // the h5 layout has no tree
}

}  // namespace

std::string tree_mesh_name(const Plan& plan, std::int64_t identity, std::int64_t pose) {
  const TreeLayout& tree = tree_layout(plan);
  const bool plain = plan.layout == Layout::kNptObj && plan.obj_names == ObjNames::kPlain;
  return std::string(plain ? "" : tree.mesh_prefix) + std::to_string(identity) + "_" +
         std::to_string(pose) + "." + std::string(io::to_string(tree.format));
}

std::string tree_list_name(const Plan& plan, std::string_view split) {
  const TreeLayout& tree = tree_layout(plan);
  for (const auto& [named, list] : tree.named_lists)
    if (named == split) return std::string(list);
  return std::string(tree.list_prefix) + std::string(split) + std::string(tree.list_suffix);
}

std::string tree_list_text(const Plan& plan, const SplitPlan& split) {
  std::string text;
  for (std::int64_t n = 0; n < split.triplets; ++n) {
    const TripletDraw t = draw_triplet(plan, split, n);
    text += tree_mesh_name(plan, t.identity, t.identity_pose) + " " +
            tree_mesh_name(plan, t.pose_identity, t.pose) + " " +
            tree_mesh_name(plan, t.identity, t.pose) + "\n";
  }
  return text;
}

TreeFaces tree_faces(const Plan& plan, const body::Model& model) {
  TreeFaces faces;
  if (tree_layout(plan).format == io::MeshFormat::kPly) {
    faces.faces = model.arrays().faces;
    return faces;
  }
  const std::vector<std::int32_t> corners(
      model.arrays().faces.data(), model.arrays().faces.data() + model.arrays().faces.size());
  faces.obj_lines = io::obj_face_lines(corners);
  return faces;
}

std::string tree_file_bytes(const Plan& plan, std::span<const float> vertices,
                            const TreeFaces& faces) {
  if (tree_layout(plan).format == io::MeshFormat::kObj) {
    std::string text;
    io::append_obj(text, vertices, faces.obj_lines);
    return text;
  }
  io::TriangleMesh mesh;
  mesh.vertices = Eigen::Map<const decltype(mesh.vertices)>(
      vertices.data(), static_cast<Eigen::Index>(vertices.size() / 3), 3);
  mesh.faces = faces.faces;
  return io::mesh_file_bytes(mesh, io::MeshFormat::kPly, "mesh");
}

std::string tree_mesh_bytes(const Plan& plan, const SampleMaker& parameters,
                            const body::Model& model, std::int64_t identity, std::int64_t pose,
                            const TreeFaces& faces) {
  if (plan.streams == Streams::kNptReleased) {
    const body::ReferenceBody made = parameters.reference_body(identity, pose);
    if (tree_layout(plan).format == io::MeshFormat::kObj) {
      std::string text;
      io::append_obj_fixed6(text,
                            std::span<const double>(made.vertices.data(), made.vertices.size()),
                            faces.obj_lines);
      return text;
    }
    const RowMatrixXf rounded = made.vertices.cast<float>();
    return tree_file_bytes(plan, std::span<const float>(rounded.data(), rounded.size()), faces);
  }
  const std::span<const float> b = parameters.identity_betas(identity),
                               q = parameters.pose_parameters(pose);
  const body::Body made =
      body::forward_body(model, Eigen::Map<const Eigen::VectorXf>(b.data(), b.size()),
                         Eigen::Map<const Eigen::VectorXf>(q.data(), q.size()));
  return tree_file_bytes(plan, std::span<const float>(made.vertices.data(), made.vertices.size()),
                         faces);
}

MeshTreeResult write_mesh_tree(const Plan& plan, const body::Model& model, const fs::path& dir,
                               bool resume, const std::atomic<bool>* stop,
                               const std::function<void(std::int64_t)>& progress) {
  MeshTreeResult result;
  result.total = plan.identities * plan.poses;
  const SampleMaker parameters(plan, model);
  const int B = parameters.beta_count();
  const std::int64_t V = model.vertex_count();

  // 1. The meshes still to make, identity-major.
  std::vector<std::pair<std::int64_t, std::int64_t>> todo;
  for (std::int64_t i = 0; i < plan.identities; ++i) {
    for (std::int64_t p = 0; p < plan.poses; ++p) {
      std::error_code ignored;
      if (resume && fs::is_regular_file(dir / tree_mesh_name(plan, i, p), ignored)) {
        ++result.kept;
        continue;
      }
      todo.emplace_back(i, p);
    }
  }
  if (progress && result.kept > 0) progress(result.kept);

  // 2. Batches: one forward pass, then every mesh formatted and written in parallel.
  const TreeFaces faces = tree_faces(plan, model);
  body::ForwardPass pass(model);
  body::BodyBatch bodies;
  RowMatrixXf betas, poses;
  for (std::size_t first = 0; first < todo.size(); first += kBatch) {
    if (stop && stop->load()) {
      result.interrupted = true;
      return result;
    }
    const std::int64_t count = std::min<std::int64_t>(kBatch, todo.size() - first);
    // The authors' streams make each mesh on its own in float64 (tree_mesh_bytes), ours in batches.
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
      try {
        const std::string text =
            batched ? tree_file_bytes(
                          plan, std::span<const float>(bodies.vertices.row(b).data(), V * 3), faces)
                    : tree_mesh_bytes(plan, parameters, model, i, p, faces);
        io::write_file_atomically(dir / tree_mesh_name(plan, i, p), std::as_bytes(std::span(text)),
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
    const std::string text = tree_list_text(plan, split);
    io::write_file_atomically(dir / tree_list_name(plan, split.name),
                              std::as_bytes(std::span(text)), io::Sync::kLater);
  }
  io::sync_file_system(dir);
  return result;
}

}  // namespace smplsynth::dataset
