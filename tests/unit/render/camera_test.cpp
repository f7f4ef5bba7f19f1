// Tests for smplsynth/render/camera.hpp: each view's axes as camera.hpp documents them, the
// projection formulas, and fit_camera's framing of a bounding box.
#include "smplsynth/render/camera.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <limits>

#include "smplsynth/core/error.hpp"
#include "support/test_data.hpp"

namespace smplsynth::render {
namespace {

using smplsynth::testing::throws_error_with;

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();
const Eigen::Vector3d kY = Eigen::Vector3d::UnitY();
const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

// Where the view puts a world direction, in camera axes (x right, y up, z towards the viewer).
Eigen::Vector3d seen(View view, const Eigen::Vector3d& world) {
  return view_rotation(view) * world;
}

TEST(ViewRotation, IsAProperRotation) {
  for (View view : {View::kFront, View::kSide, View::kBack, View::kTop}) {
    const Eigen::Matrix3d r = view_rotation(view);
    EXPECT_TRUE((r * r.transpose()).isIdentity(1e-12)) << to_string(view);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12) << to_string(view);
  }
}

TEST(ViewRotation, AxesAsDocumented) {
  // Front: the body faces the camera, its left (+x) on the image's right.
  EXPECT_TRUE(seen(View::kFront, kZ).isApprox(kZ));
  EXPECT_TRUE(seen(View::kFront, kX).isApprox(kX));
  EXPECT_TRUE(seen(View::kFront, kY).isApprox(kY));
  // Side: from the body's left; it faces image-left.
  EXPECT_TRUE(seen(View::kSide, kX).isApprox(kZ));
  EXPECT_TRUE(seen(View::kSide, kZ).isApprox(-kX));
  EXPECT_TRUE(seen(View::kSide, kY).isApprox(kY));
  // Back: the body's back towards the camera, its left on the image's left.
  EXPECT_TRUE(seen(View::kBack, -kZ).isApprox(kZ));
  EXPECT_TRUE(seen(View::kBack, kX).isApprox(-kX));
  // Top: looking down, the front at the image's bottom, the left on the right.
  EXPECT_TRUE(seen(View::kTop, kY).isApprox(kZ));
  EXPECT_TRUE(seen(View::kTop, kZ).isApprox(-kY));
  EXPECT_TRUE(seen(View::kTop, kX).isApprox(kX));
}

TEST(ViewRotation, Names) {
  EXPECT_EQ(to_string(View::kFront), "front");
  EXPECT_EQ(to_string(View::kSide), "side");
  EXPECT_EQ(to_string(View::kBack), "back");
  EXPECT_EQ(to_string(View::kTop), "top");
}

TEST(Camera, ProjectsRightUpAndDepth) {
  Camera camera;
  camera.rotation = view_rotation(View::kFront);
  camera.centre = Eigen::Vector3d(1, 2, 5);
  camera.pixels_per_metre = 10;
  camera.width = 40;
  camera.height = 30;
  EXPECT_TRUE(camera.project({1, 2, 5}).isApprox(Eigen::Vector3d(20, 15, 0)));
  // 1 m right, 0.5 m up and 2 m in front of the camera plane.
  EXPECT_TRUE(camera.project({2, 2.5, 3}).isApprox(Eigen::Vector3d(30, 10, 2)));
}

TEST(Camera, PinholeDividesByDepth) {
  Camera camera;
  camera.projection = Projection::kPinhole;
  camera.centre = Eigen::Vector3d(0, 0, 4);  // the eye
  camera.focal_pixels = 100;
  camera.width = 64;
  camera.height = 48;
  // 1 m right and 0.5 m up at 2 m in front: (32 + 100·1/2, 24 − 100·0.5/2).
  EXPECT_TRUE(camera.project({1, 0.5, 2}).isApprox(Eigen::Vector3d(82, -1, 2)));
  // Twice as far: half the offset from the image centre.
  EXPECT_TRUE(camera.project({1, 0.5, 0}).isApprox(Eigen::Vector3d(57, 11.5, 4)));
}

TEST(Camera, UnprojectInvertsProjectForBothProjections) {
  for (Projection projection : {Projection::kOrthographic, Projection::kPinhole}) {
    Camera camera;
    camera.projection = projection;
    camera.rotation = orbit_rotation(0.7, -0.3);
    camera.centre = Eigen::Vector3d(0.3, 1.0, 2.0);
    camera.pixels_per_metre = 90;
    camera.focal_pixels = 120;
    camera.width = 100;
    camera.height = 80;
    const Eigen::Vector3d world(0.1, 0.8, -0.4);
    const Eigen::Vector3d image = camera.project(world);
    EXPECT_TRUE(camera.unproject(image.x(), image.y(), image.z()).isApprox(world, 1e-12))
        << to_string(projection);
  }
}

TEST(OrbitRotation, MatchesTheNamedViewsAndStaysUpright) {
  EXPECT_TRUE(orbit_rotation(0, 0).isApprox(view_rotation(View::kFront), 1e-12));
  EXPECT_TRUE(orbit_rotation(M_PI / 2, 0).isApprox(view_rotation(View::kSide), 1e-12));
  EXPECT_TRUE(orbit_rotation(M_PI, 0).isApprox(view_rotation(View::kBack), 1e-12));
  const Eigen::Matrix3d r = orbit_rotation(0.4, 0.5);
  EXPECT_TRUE((r * r.transpose()).isIdentity(1e-12));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(r(0, 1), 0.0, 1e-12);  // the image's right axis stays horizontal
  EXPECT_GT((r * kY).y(), 0.0);      // world up points up in the image
  EXPECT_NEAR((r * Eigen::Vector3d(std::sin(0.4) * std::cos(0.5), std::sin(0.5),
                                   std::cos(0.4) * std::cos(0.5)))
                  .z(),
              1.0, 1e-12);  // the orbit direction points at the viewer
  EXPECT_TRUE(throws_error_with([] { orbit_rotation(0, M_PI / 2); }, {"elevation"}));
}

TEST(FitPinholeCamera, FramesTheBoxAtTheFieldOfView) {
  RowMatrixXf vertices(2, 3);
  vertices << -1, 0, -0.5, 1, 2, 0.5;  // 2 m wide, 2 m tall, 1 m deep
  const Camera camera =
      fit_pinhole_camera(view_rotation(View::kFront), vertices, 200, 100, M_PI / 2, 0.1);
  EXPECT_EQ(camera.projection, Projection::kPinhole);
  EXPECT_NEAR(camera.focal_pixels, 50.0, 1e-9);  // (H/2) / tan 45°
  // The near face's top corner sits on the upper margin (height limits: 80 pixels for 2 m).
  const Eigen::Vector3d corner = camera.project({1, 2, 0.5});
  EXPECT_NEAR(corner.y(), 10.0, 1e-6);
  EXPECT_LE(corner.x(), 190.0);
  for (double x : {-1.0, 1.0})
    for (double y : {0.0, 2.0})
      for (double z : {-0.5, 0.5}) {
        const Eigen::Vector3d p = camera.project({x, y, z});
        EXPECT_GE(p.y(), 10.0 - 1e-6);
        EXPECT_LE(p.y(), 90.0 + 1e-6);
        EXPECT_GT(p.z(), 0.0);
      }
  EXPECT_TRUE(throws_error_with(
      [&] { fit_pinhole_camera(view_rotation(View::kFront), vertices, 10, 10, 0.0); },
      {"field of view"}));
}

TEST(FitCamera, FramesTheBoundingBoxInsideTheMargins) {
  // A box 2 m wide (x), 1 m tall (y), 0.5 m deep (z), off the origin.
  RowMatrixXf vertices(2, 3);
  vertices << 1, 2, 3, 3, 3, 3.5;
  const Camera camera = fit_camera(View::kFront, vertices, 200, 200, 0.1);
  // Width limits: 160 usable pixels for 2 m.
  EXPECT_DOUBLE_EQ(camera.pixels_per_metre, 80.0);
  const Eigen::Vector3d low = camera.project({1, 2, 3.5});
  const Eigen::Vector3d high = camera.project({3, 3, 3});
  EXPECT_NEAR(low.x(), 20.0, 1e-9);    // left margin
  EXPECT_NEAR(high.x(), 180.0, 1e-9);  // right margin
  EXPECT_NEAR(low.y(), 140.0, 1e-9);   // centred vertically: 80 pixels tall
  EXPECT_NEAR(high.y(), 60.0, 1e-9);
  EXPECT_NEAR(low.z(), kFitStandoff, 1e-9);  // the nearest point
  EXPECT_NEAR(high.z(), kFitStandoff + 0.5, 1e-9);
}

TEST(FitCamera, TallBoxIsLimitedByTheHeight) {
  RowMatrixXf vertices(2, 3);
  vertices << -0.2, 0, -0.1, 0.2, 1.8, 0.1;
  const Camera camera = fit_camera(View::kSide, vertices, 512, 256, 0.05);
  // The vertices are float32: 1.8f and 0.2f are off by ~1e-8 relative.
  EXPECT_NEAR(camera.pixels_per_metre, 0.9 * 256 / 1.8, 1e-5);
  EXPECT_NEAR(camera.project({0.2f, 0.9, 0}).z(), kFitStandoff, 1e-9);  // +x is nearest
  EXPECT_NEAR(camera.project({0, 0.9, 0}).x(), 256.0, 1e-4);
}

TEST(FitCamera, OnePointFramesOneMetre) {
  RowMatrixXf vertices(1, 3);
  vertices << 0.5, 0.5, 0.5;
  const Camera camera = fit_camera(View::kTop, vertices, 100, 50, 0.0);
  EXPECT_DOUBLE_EQ(camera.pixels_per_metre, 50.0);
  EXPECT_TRUE(camera.project({0.5, 0.5, 0.5}).isApprox(Eigen::Vector3d(50, 25, kFitStandoff)));
}

TEST(FitCamera, RejectsBadInput) {
  RowMatrixXf vertices(2, 3);
  vertices << 0, 0, 0, 1, 1, 1;
  EXPECT_TRUE(throws_error_with([&] { fit_camera(View::kFront, RowMatrixXf(0, 3), 10, 10); },
                                {"camera", "vertices", "none"}));
  EXPECT_TRUE(throws_error_with([&] { fit_camera(View::kFront, RowMatrixXf(4, 2), 10, 10); },
                                {"camera", "vertices", "(V,3)"}));
  RowMatrixXf nan = vertices;
  nan(1, 1) = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(throws_error_with([&] { fit_camera(View::kFront, nan, 10, 10); },
                                {"camera", "NaN or infinity"}));
  EXPECT_TRUE(throws_error_with([&] { fit_camera(View::kFront, vertices, 0, 10); },
                                {"camera", "0x10"}));
  EXPECT_TRUE(throws_error_with([&] { fit_camera(View::kFront, vertices, 10, 10, 0.5); },
                                {"camera", "margin"}));
  EXPECT_TRUE(throws_error_with(
      [&] { fit_camera(View::kFront, vertices, 10, 10, std::numeric_limits<double>::quiet_NaN()); },
      {"camera", "margin"}));
}

// The image-space extent (columns, rows) of `vertices` seen by a camera fitted to them.
Eigen::Vector2d image_extent(const Eigen::Matrix3d& rotation, const RowMatrixXf& vertices) {
  const Camera camera = fit_camera(rotation, vertices, 200, 200);
  Eigen::Vector2d low = Eigen::Vector2d::Constant(1e9), high = -low;
  for (Eigen::Index v = 0; v < vertices.rows(); ++v) {
    const Eigen::Vector3d p = camera.project(vertices.row(v).transpose().cast<double>());
    low = low.cwiseMin(p.head<2>());
    high = high.cwiseMax(p.head<2>());
  }
  return high - low;
}

TEST(WorldFromBody, StandsAZUpBodyUprightInEveryView) {
  EXPECT_TRUE(world_from_body(body::kSmplAxes).isIdentity(0.0));
  const Eigen::Matrix3d animal = world_from_body(body::kSmalAxes);
  EXPECT_EQ(animal.determinant(), 1.0);
  EXPECT_EQ(animal * kZ, kY);  // z up becomes the world's up
  EXPECT_EQ(animal * kX, kZ);  // the head at +x faces where SMPL faces
  // A post standing in SMAL's axes: 0.2 m square, 1 m tall along z; its corners.
  RowMatrixXf post(8, 3);
  for (int c = 0; c < 8; ++c)
    post.row(c) << 0.2f * (c & 1), 0.2f * ((c >> 1) & 1), 1.0f * ((c >> 2) & 1);
  for (View view : {View::kFront, View::kSide, View::kBack}) {
    const Eigen::Vector2d upright = image_extent(view_rotation(view) * animal, post);
    EXPECT_GT(upright.y(), 3 * upright.x()) << to_string(view);  // rows ≫ columns: standing
  }
  // Taken for SMPL's axes, the same post lies along the side view's image rows.
  const Eigen::Vector2d lying = image_extent(view_rotation(View::kSide), post);
  EXPECT_GT(lying.x(), 3 * lying.y());
  // From the side an animal's head (+x) is on the image's left, as a body faces image-left.
  const Eigen::Matrix3d side = view_rotation(View::kSide) * animal;
  EXPECT_LT((side * kX).x(), 0.0);
}

}  // namespace
}  // namespace smplsynth::render
