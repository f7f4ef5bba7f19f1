#include "smplsynth/body/forward.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "model_data.hpp"
#include "smplsynth/body/rotation.hpp"
#include "smplsynth/core/aligned_buffer.hpp"
#include "smplsynth/core/error.hpp"

namespace smplsynth::body {
namespace {

// A rigid transform [R | t] in double: the kinematic chain accumulates in double so that at
// zero pose every joint's translation telescopes back to its rest position exactly.
struct Rigid {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
};

constexpr int kVertexBlock = 1024;  // skinning work unit, a multiple of SkinningWeights::kBlock
constexpr int kDeltaEntries = detail::SkinningWeights::kDeltaEntries;

}  // namespace

struct ForwardPass::Workspace {
  Model model;
  int capacity = 0;                   // bodies the buffers below hold
  AlignedFloats betas;                // B×K: betas padded with zeros to K
  AlignedFloats shaped;               // B×padded: v_shaped, 3V rounded up to whole tiles
  AlignedFloats feature;              // B×P: pose feature (R_j − I), j ≥ 1
  AlignedFloats posed;                // B×padded: v_posed (unused without pose blend)
  AlignedFloats delta;                // B × 12 × delta stride: A_j − I, entry-major
  AlignedFloats translation;          // B×3
  std::vector<Eigen::Vector3d> rest;  // B×J: rest joints
  std::vector<Rigid> chain;           // B×J: world transforms G_j

  explicit Workspace(Model m) : model(std::move(m)) {}

  void reserve(int batch) {
    if (batch <= capacity) return;
    const detail::ModelData& d = model.data();
    const std::size_t n = static_cast<std::size_t>(batch);
    const std::size_t padded = d.shape_basis.padded_length();
    betas.resize(n * std::max(1, model.shape_count()));
    shaped.resize(n * padded);
    feature.resize(n * std::max(1, d.pose_basis.count()));
    if (d.has_pose_blend) posed.resize(n * padded);
    delta.resize(n * kDeltaEntries * d.skinning.delta_stride());
    translation.resize(n * 3);
    rest.resize(n * model.joint_count());
    chain.resize(n * model.joint_count());
    capacity = batch;
  }
};

ForwardPass::ForwardPass(Model model) : workspace_(std::make_unique<Workspace>(std::move(model))) {}
ForwardPass::~ForwardPass() = default;
ForwardPass::ForwardPass(ForwardPass&&) noexcept = default;
ForwardPass& ForwardPass::operator=(ForwardPass&&) noexcept = default;
const Model& ForwardPass::model() const {
  return workspace_->model;
}

void ForwardPass::run(const Eigen::Ref<const RowMatrixXf>& betas,
                      const Eigen::Ref<const RowMatrixXf>& pose,
                      const Eigen::Ref<const RowMatrixXf>& transl, BodyBatch& out) {
  const Model& model = workspace_->model;
  out.vertices.resize(pose.rows(), 3 * model.vertex_count());
  out.joints.resize(pose.rows(), 3 * model.joint_count());
  out.transforms.resize(pose.rows(), 16 * model.joint_count());
  run(betas, pose, transl, BodyRows{out.vertices, out.joints, out.transforms});
}

void ForwardPass::run(const Eigen::Ref<const RowMatrixXf>& betas,
                      const Eigen::Ref<const RowMatrixXf>& pose,
                      const Eigen::Ref<const RowMatrixXf>& transl, BodyRows out) {
  Workspace& w = *workspace_;
  const detail::ModelData& d = w.model.data();
  const ModelArrays& a = d.arrays;
  const int B = static_cast<int>(pose.rows());
  const int V = w.model.vertex_count();
  const int J = w.model.joint_count();
  const int K = w.model.shape_count();
  const int P = d.pose_basis.count();
  const std::ptrdiff_t padded = d.shape_basis.padded_length();

  if (pose.cols() != 3 * J)
    fail("forward", "pose: expected " + std::to_string(3 * J) + " columns (3 per joint), got " +
                        std::to_string(pose.cols()));
  if (betas.rows() != B || betas.cols() > K)
    fail("forward", "betas: expected (" + std::to_string(B) + ", at most " + std::to_string(K) +
                        "), got (" + std::to_string(betas.rows()) + "," +
                        std::to_string(betas.cols()) + ")");
  if (transl.size() != 0 && (transl.rows() != B || transl.cols() != 3))
    fail("forward", "transl: expected (" + std::to_string(B) + ",3), got (" +
                        std::to_string(transl.rows()) + "," + std::to_string(transl.cols()) + ")");

  SMPLSYNTH_CHECK(out.vertices.rows() == B && out.vertices.cols() == 3 * V);
  SMPLSYNTH_CHECK(out.joints.rows() == B && out.joints.cols() == 3 * J);
  SMPLSYNTH_CHECK(out.transforms.rows() == B && out.transforms.cols() == 16 * J);
  w.reserve(B);

  // The steps carry the numbers of docs/design.md §4. The pose blend (5) comes after the chain
  // (3–7), so that one product serves the whole batch.
  // Inputs: betas padded to K, translations (zero when absent).
  for (int b = 0; b < B; ++b) {
    float* row = w.betas.data() + static_cast<std::ptrdiff_t>(b) * K;
    std::fill_n(row, K, 0.0f);
    for (Eigen::Index k = 0; k < betas.cols(); ++k)
      row[k] = betas(b, k);
    for (int c = 0; c < 3; ++c)
      w.translation.data()[3 * b + c] = transl.size() ? transl(b, c) : 0;
  }

  // 1. Shape blend: v_shaped = v_template + shapedirs · betas            (B×K)·(K×3V) → B×3V
  d.shape_basis.apply(B, w.betas.data(), K, d.template_flat.data(), 0, w.shaped.data(), padded);

  // 2–4, 6, 7, 9. Per body: rest joints, rotations, pose feature, the kinematic chain, the
  // skinning transforms and the posed joints.
#pragma omp parallel for schedule(static)
  for (int b = 0; b < B; ++b) {
    const float* shaped = w.shaped.data() + b * padded;
    const float* t = w.translation.data() + 3 * b;
    float* feature = w.feature.data() + static_cast<std::ptrdiff_t>(b) * P;
    const int stride = d.skinning.delta_stride();
    float* delta = w.delta.data() + static_cast<std::ptrdiff_t>(b) * kDeltaEntries * stride;
    float* joints_out = out.joints.row(b).data();
    float* transforms_out = out.transforms.row(b).data();

    // 2. Rest joints J = J_regressor · v_shaped                           (J×V)·(V×3) → J×3
    Eigen::Vector3d* rest = w.rest.data() + static_cast<std::ptrdiff_t>(b) * J;
    Rigid* chain = w.chain.data() + static_cast<std::ptrdiff_t>(b) * J;
    for (int j = 0; j < J; ++j) {
      rest[j].setZero();
      for (SparseRowMatrixXf::InnerIterator it(a.j_regressor, j); it; ++it)
        for (int c = 0; c < 3; ++c)
          rest[j][c] += double(it.value()) * shaped[3 * it.col() + c];
    }

    // 3. R_j = Rodrigues(pose_j); 4. the pose feature (R_j − I) flattened row-major for
    //    j = 1..J−1 (only for models with pose correctives: it has no other use); 6. the chain
    //    G_0 = [R_0 | J_0], G_j = G_parent · [R_j | J_j − J_parent].
    for (int j = 0; j < J; ++j) {
      const Eigen::Vector3d axis_angle(pose(b, 3 * j), pose(b, 3 * j + 1), pose(b, 3 * j + 2));
      const Eigen::Matrix3d r = rodrigues(axis_angle);
      if (j > 0 && P != 0)
        for (int e = 0; e < 9; ++e)
          feature[9 * (j - 1) + e] = static_cast<float>(r(e / 3, e % 3) - (e / 3 == e % 3));
      const int parent = a.parents[j];
      if (parent < 0) {
        chain[j] = {r, rest[j]};
      } else {
        const Rigid& g = chain[parent];
        chain[j] = {g.rotation * r, g.rotation * (rest[j] - rest[parent]) + g.translation};
      }
    }

    // 7. Skinning transforms A_j = [R_j | t_j − R_j J_j], stored as A_j − I; outputs G_j and
    //    9. the posed joints, G_j's translations + transl.
    for (int j = 0; j < J; ++j) {
      const Rigid& g = chain[j];
      const Eigen::Vector3d moved = g.translation - g.rotation * rest[j];
      float* gj = transforms_out + 16 * j;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          delta[(4 * r + c) * stride + j] = static_cast<float>(g.rotation(r, c) - (r == c));
          gj[4 * r + c] = static_cast<float>(g.rotation(r, c));
        }
        delta[(4 * r + 3) * stride + j] = static_cast<float>(moved[r]);
        gj[4 * r + 3] = static_cast<float>(g.translation[r] + t[r]);
        joints_out[3 * j + r] = static_cast<float>(g.translation[r] + t[r]);
      }
      gj[12] = gj[13] = gj[14] = 0.0f;
      gj[15] = 1.0f;
    }
  }

  // 5. Pose blend: v_posed = v_shaped + posedirs · feature               (B×P)·(P×3V) → B×3V
  const float* posed = w.shaped.data();
  if (d.has_pose_blend) {
    d.pose_basis.apply(B, w.feature.data(), P, w.shaped.data(), padded, w.posed.data(), padded);
    posed = w.posed.data();
  }

  // 8. Linear blend skinning, T = Σ_j w_vj A_j and v = T · [v_posed; 1] + transl, in blocks of
  //    vertices.
  const int blocks = (V + kVertexBlock - 1) / kVertexBlock;
#pragma omp parallel for collapse(2) schedule(static)
  for (int b = 0; b < B; ++b) {
    for (int block = 0; block < blocks; ++block) {
      d.skinning.skin(block * kVertexBlock, std::min(V, (block + 1) * kVertexBlock),
                      w.delta.data() + static_cast<std::ptrdiff_t>(b) * kDeltaEntries *
                                           d.skinning.delta_stride(),
                      posed + b * padded, w.translation.data() + 3 * b, out.vertices.row(b).data());
    }
  }
}

BodyBatch forward_batch(const Model& model, const Eigen::Ref<const RowMatrixXf>& betas,
                        const Eigen::Ref<const RowMatrixXf>& pose,
                        const Eigen::Ref<const RowMatrixXf>& transl) {
  BodyBatch out;
  ForwardPass(model).run(betas, pose, transl, out);
  return out;
}

Body forward_body(const Model& model, const Eigen::Ref<const Eigen::VectorXf>& betas,
                  const Eigen::Ref<const Eigen::VectorXf>& pose, const Eigen::Vector3f& transl) {
  const RowMatrixXf betas_row = betas.transpose();
  const RowMatrixXf pose_row = pose.transpose();
  const RowMatrixXf transl_row = transl.transpose();
  const BodyBatch batch = forward_batch(model, betas_row, pose_row, transl_row);
  Body body;
  body.vertices = Eigen::Map<const RowMatrixXf>(batch.vertices.data(), model.vertex_count(), 3);
  body.joints = Eigen::Map<const RowMatrixXf>(batch.joints.data(), model.joint_count(), 3);
  body.transforms = Eigen::Map<const RowMatrixXf>(batch.transforms.data(), model.joint_count(), 16);
  return body;
}

}  // namespace smplsynth::body
