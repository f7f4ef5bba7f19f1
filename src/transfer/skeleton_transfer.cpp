#include "smplsynth/transfer/skeleton_transfer.hpp"

#include <Eigen/SVD>
#include <chrono>
#include <exception>
#include <optional>
#include <string>

#include "smplsynth/body/bone_heat.hpp"
#include "smplsynth/body/fit_model.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/linear_blend_skinning.hpp"
#include "smplsynth/body/regress_joints.hpp"
#include "smplsynth/core/error.hpp"

namespace smplsynth::transfer {
namespace {

// Below this ratio of the second to the first singular value, a joint's child bones are
// treated as collinear (they fix no twist).
constexpr double kPlanarBones = 1e-3;

// The rotation R minimising Σ_k |R·a_k − b_k|² over unit vectors (Kabsch): from the SVD of
// Σ_k b_k a_kᵀ, with the sign that keeps det R = +1. Empty when the a_k do not span a plane.
std::optional<Eigen::Matrix3d> fit_rotation(const std::vector<Eigen::Vector3d>& from,
                                            const std::vector<Eigen::Vector3d>& to) {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < from.size(); ++k)
    covariance += to[k] * from[k].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s(1) > kPlanarBones * s(0))) return std::nullopt;
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();
  sign(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * sign * svd.matrixV().transpose();
}

// The smallest rotation turning direction a onto direction b (neither zero).
Eigen::Matrix3d swing(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

// The joints of the model fitted to `mesh` (V×3, the model's topology): J×3, metres, posed.
Eigen::MatrixX3d fitted_joints(const body::Model& model, const Eigen::Ref<const RowMatrixXf>& mesh) {
  const body::ModelFit fit = body::fit_model(model, mesh);
  return body::forward_body(model, fit.betas, fit.pose, fit.transl).joints.cast<double>();
}

// Adds the wall time since the last lap to a stage of SkeletonStageSeconds (nothing without one).
class StageClock {
 public:
  explicit StageClock(SkeletonStageSeconds* seconds) : seconds_(seconds), last_(Clock::now()) {}
  void lap(double SkeletonStageSeconds::*stage) {
    if (!seconds_) return;
    const Clock::time_point now = Clock::now();
    seconds_->*stage += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  SkeletonStageSeconds* seconds_;
  Clock::time_point last_;
};

void require_vertices(const body::Model& model, const Eigen::Ref<const RowMatrixXf>& mesh,
                      const char* name) {
  if (mesh.rows() != model.vertex_count() || mesh.cols() != 3)
    fail(name, std::to_string(mesh.rows()) + " vertices, expected " +
                   std::to_string(model.vertex_count()) +
                   " (the skeleton method needs meshes in the topology of " + model.source() + ")");
}

}  // namespace

std::vector<Eigen::Isometry3d> skeleton_transforms(std::span<const int> parents,
                                                   const Eigen::MatrixX3d& identity_joints,
                                                   const Eigen::MatrixX3d& pose_joints) {
  const auto J = static_cast<Eigen::Index>(parents.size());
  SMPLSYNTH_CHECK(identity_joints.rows() == J && pose_joints.rows() == J);
  std::vector<std::vector<int>> children(static_cast<std::size_t>(J));
  for (Eigen::Index j = 1; j < J; ++j)
    children[static_cast<std::size_t>(parents[static_cast<std::size_t>(j)])].push_back(
        static_cast<int>(j));

  std::vector<Eigen::Matrix3d> rotation(static_cast<std::size_t>(J));
  std::vector<Eigen::Vector3d> position(static_cast<std::size_t>(J));
  std::vector<Eigen::Isometry3d> transforms(static_cast<std::size_t>(J));
  for (Eigen::Index j = 0; j < J; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const int parent = parents[u];
    const Eigen::Matrix3d inherited =
        parent < 0 ? Eigen::Matrix3d::Identity() : rotation[static_cast<std::size_t>(parent)];
    // The child bones as unit directions; a bone of zero length fixes nothing.
    std::vector<Eigen::Vector3d> from, to;
    for (const int c : children[u]) {
      const Eigen::Vector3d a = identity_joints.row(c) - identity_joints.row(j);
      const Eigen::Vector3d b = pose_joints.row(c) - pose_joints.row(j);
      if (a.norm() > 0 && b.norm() > 0) {
        from.push_back(a.normalized());
        to.push_back(b.normalized());
      }
    }
    // Steps 1–3 of the header.
    std::optional<Eigen::Matrix3d> fitted;
    if (from.size() >= 2) fitted = fit_rotation(from, to);
    if (fitted)
      rotation[u] = *fitted;
    else if (!from.empty())
      rotation[u] = swing(inherited * from.front(), to.front()) * inherited;
    else
      rotation[u] = inherited;
    // The joint's new position: the identity's bone, turned as its parent turned.
    position[u] =
        parent < 0
            ? Eigen::Vector3d(pose_joints.row(j))
            : Eigen::Vector3d(
                  position[static_cast<std::size_t>(parent)] +
                  inherited * (identity_joints.row(j) - identity_joints.row(parent)).transpose());
    transforms[u].linear() = rotation[u];
    transforms[u].translation() = position[u] - rotation[u] * identity_joints.row(j).transpose();
  }
  return transforms;
}

SkeletonTransfer::SkeletonTransfer(body::Model model, SkeletonBinding binding)
    : model_(std::move(model)), binding_(binding) {}

RowMatrixXf SkeletonTransfer::transfer(const Eigen::Ref<const RowMatrixXf>& identity,
                                       const Eigen::Ref<const RowMatrixXf>& pose,
                                       SkeletonStageSeconds* seconds) const {
  require_vertices(model_, identity, "identity mesh");
  require_vertices(model_, pose, "pose mesh");
  StageClock clock(seconds);
  // 1. Joints of both meshes; 2. the skeleton's transforms; 3. (C.1) the identity's binding
  //    weights; 4. skinning the identity mesh.
  const std::vector<int>& parents = model_.arrays().parents;
  const bool fitted = binding_ == SkeletonBinding::kFitted;
  const Eigen::MatrixX3d identity_joints =
      fitted ? fitted_joints(model_, identity) : body::regress_joints(model_, identity);
  const Eigen::MatrixX3d pose_joints =
      fitted ? fitted_joints(model_, pose) : body::regress_joints(model_, pose);
  clock.lap(&SkeletonStageSeconds::joints);
  const std::vector<Eigen::Isometry3d> transforms =
      skeleton_transforms(parents, identity_joints, pose_joints);
  clock.lap(&SkeletonStageSeconds::rotations);
  if (!fitted) {
    RowMatrixXf out = body::linear_blend_skinning(model_, identity, transforms);
    clock.lap(&SkeletonStageSeconds::skinning);
    return out;
  }
  const body::BoneHeatWeights binding = body::bone_heat_weights(
      identity, model_.arrays().faces, identity_joints.cast<float>(), parents);
  clock.lap(&SkeletonStageSeconds::binding);
  RowMatrixXf out = body::linear_blend_skinning(binding.weights, identity, transforms);
  clock.lap(&SkeletonStageSeconds::skinning);
  return out;
}

void SkeletonTransfer::run(const RowMatrixXf& identity, const RowMatrixXf& pose,
                           RowMatrixXf& out) const {
  const Eigen::Index V = model_.vertex_count();
  if (identity.cols() != 3 * V || pose.cols() != 3 * V || pose.rows() != identity.rows())
    fail("skeleton method", "expected two B×" + std::to_string(3 * V) +
                                " blocks of meshes in the model's topology, got " +
                                std::to_string(identity.rows()) + "×" +
                                std::to_string(identity.cols()) + " and " +
                                std::to_string(pose.rows()) + "×" + std::to_string(pose.cols()));
  out.resize(identity.rows(), 3 * V);
  const auto one_pair = [&](Eigen::Index b) {
    const RowMatrixXf moved = transfer(Eigen::Map<const RowMatrixXf>(identity.row(b).data(), V, 3),
                                       Eigen::Map<const RowMatrixXf>(pose.row(b).data(), V, 3));
    Eigen::Map<RowMatrixXf>(out.row(b).data(), V, 3) = moved;
  };
  if (binding_ == SkeletonBinding::kFitted) {
    // An error in one pair is kept and thrown after the loop (none may leave a parallel region).
    std::exception_ptr error;
#pragma omp parallel for schedule(dynamic, 1)
    for (Eigen::Index b = 0; b < identity.rows(); ++b) {
      try {
        one_pair(b);
      } catch (...) {
#pragma omp critical(skeleton_fit_error)
        if (!error) error = std::current_exception();
      }
    }
    if (error) std::rethrow_exception(error);
    return;
  }
  for (Eigen::Index b = 0; b < identity.rows(); ++b)
    one_pair(b);
}

}  // namespace smplsynth::transfer
