#include "smplsynth/body/rotation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace smplsynth::body {
namespace {

TEST(Rodrigues, ZeroIsExactlyIdentity) {
  EXPECT_EQ(rodrigues(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
}

TEST(Rodrigues, TinyAngleKeepsFullRelativePrecision) {
  // R = I + [ω]× + O(θ²): at θ = 1e-9 the off-diagonal terms are the components of ω themselves.
  const Eigen::Vector3d omega = 1e-9 * Eigen::Vector3d(0.6, -0.8, 0.0);
  const Eigen::Matrix3d r = rodrigues(omega);
  EXPECT_DOUBLE_EQ(r(2, 1), omega.x());
  EXPECT_DOUBLE_EQ(r(0, 2), omega.y());
  EXPECT_DOUBLE_EQ(r(1, 0), omega.z() + 0.5 * omega.x() * omega.y());  // + ½ K² term
  EXPECT_DOUBLE_EQ(r(1, 2), -omega.x());
  EXPECT_DOUBLE_EQ(r(2, 0), -omega.y());
  EXPECT_NEAR(r(0, 0), 1.0, 1e-17);
}

TEST(Rodrigues, HalfTurnAboutX) {
  const Eigen::Matrix3d r = rodrigues(Eigen::Vector3d(std::numbers::pi, 0, 0));
  const Eigen::Matrix3d expected = Eigen::Vector3d(1, -1, -1).asDiagonal();
  EXPECT_LT((r - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Rodrigues, AgreesWithEigenAngleAxis) {
  // Eigen's AngleAxis builds the matrix from the normalised axis: an independent formula.
  for (const Eigen::Vector3d& omega :
       {Eigen::Vector3d(0.3, -1.2, 0.7), Eigen::Vector3d(2.9, 0.1, -0.4),
        Eigen::Vector3d(1e-3, 2e-3, -1e-3), Eigen::Vector3d(-3.1, 0.0, 0.05)}) {
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(omega.norm(), omega.normalized()).matrix();
    const Eigen::Matrix3d r = rodrigues(omega);
    EXPECT_LT((r - expected).cwiseAbs().maxCoeff(), 1e-14) << omega.transpose();
    EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  }
}

TEST(Rodrigues, SeriesAndClosedFormMeetSmoothly) {
  // Just below and above the switch point (θ² = 1e-6), the two branches agree.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 2) / 3.0;
  const Eigen::Matrix3d below = rodrigues(axis * (1e-3 * (1 - 1e-9)));
  const Eigen::Matrix3d above = rodrigues(axis * (1e-3 * (1 + 1e-9)));
  EXPECT_LT((below - above).cwiseAbs().maxCoeff(), 1e-11);
}

}  // namespace
}  // namespace smplsynth::body
