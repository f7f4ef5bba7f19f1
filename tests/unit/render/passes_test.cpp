// Tests for smplsynth/render/passes.hpp and pass_file.hpp against closed-form answers, read back
// from the EXR file with OpenEXR itself (not through io::read_exr): a unit sphere seen by an
// orthographic and a pinhole camera (depth and normals from ray–sphere intersection), a tilted
// cube with flat faces (ray–box slabs), a two-part sphere (part ids), two objects (object ids)
// and the nearest-vertex pass.
#include "smplsynth/render/passes.hpp"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <optional>

#include "smplsynth/render/pass_file.hpp"
#include "support/test_data.hpp"
#include "support/test_meshes.hpp"

namespace smplsynth::render {
namespace {

using namespace smplsynth::testing;

constexpr int kSide = 128;

// Channel `name` of an EXR file as OpenEXR reads it: H×W floats.
std::vector<float> read_channel(const std::filesystem::path& path, const char* name) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i window = file.header().dataWindow();
  const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
  EXPECT_NE(file.header().channels().findChannel(name), nullptr) << name;
  std::vector<float> values(std::size_t(width) * height, -7.0f);
  Imf::FrameBuffer buffer;
  buffer.insert(name, Imf::Slice::Make(Imf::FLOAT, values.data(), window, sizeof(float),
                                       sizeof(float) * width));
  file.setFrameBuffer(buffer);
  file.readPixels(window.min.y, window.max.y);
  return values;
}

// What a test reads back: the passes written to an EXR file and read through OpenEXR.
struct ReadBack {
  std::vector<float> depth, nx, ny, nz, part, vertex, object;
};

ReadBack write_and_read(const Passes& passes) {
  ScratchDir dir;
  const auto path = dir / "passes.exr";
  write_pass_file(path, passes);
  return {read_channel(path, "depth"),    read_channel(path, "normal.X"),
          read_channel(path, "normal.Y"), read_channel(path, "normal.Z"),
          read_channel(path, "part"),     read_channel(path, "vertex"),
          read_channel(path, "object")};
}

// The ray through the centre of pixel (column, row): origin and unit direction, world axes.
struct Ray {
  Eigen::Vector3d origin, direction;
};

Ray pixel_ray(const Camera& camera, int column, int row) {
  const Eigen::Vector3d near = camera.unproject(column + 0.5, row + 0.5, 1.0);
  const Eigen::Vector3d far = camera.unproject(column + 0.5, row + 0.5, 2.0);
  return {near, (far - near).normalized()};
}

// The nearest t ≥ 0 at which the ray meets the unit sphere about the origin.
std::optional<double> hit_unit_sphere(const Ray& ray) {
  const double b = ray.origin.dot(ray.direction);
  const double c = ray.origin.squaredNorm() - 1.0;
  const double discriminant = b * b - c;
  if (discriminant < 0) return std::nullopt;
  return -b - std::sqrt(discriminant);
}

double camera_depth(const Camera& camera, const Eigen::Vector3d& world) {
  return -(camera.rotation * (world - camera.centre)).z();
}

Eigen::Vector3f pixel_normal(const ReadBack& back, std::size_t i) {
  return {back.nx[i], back.ny[i], back.nz[i]};
}

SceneObject scene_object(const Mesh& mesh, int id = 0) {
  return {mesh.vertices, mesh.faces, {}, id};
}

// Depth to 1e-4 of the depth and normals to 1e-3 where the sphere is seen less than ~45° from
// its normal (near the rim a tessellation's depth error grows without bound).
void expect_sphere(const Camera& camera) {
  const SceneObject sphere = scene_object(icosphere(7));
  const ReadBack back = write_and_read(render_passes(camera, std::span(&sphere, 1)));
  int checked = 0;
  for (int row = 0; row < camera.height; ++row)
    for (int column = 0; column < camera.width; ++column) {
      const std::size_t i = std::size_t(row) * camera.width + column;
      const Ray ray = pixel_ray(camera, column, row);
      const auto t = hit_unit_sphere(ray);
      if (!t) {
        if (back.object[i] >= 0) continue;  // a rim pixel the polyhedron covers (it is inside)
        EXPECT_TRUE(std::isinf(back.depth[i]));
        EXPECT_EQ(back.part[i], -1.0f);
        EXPECT_EQ(back.vertex[i], -1.0f);
        continue;
      }
      const Eigen::Vector3d point = ray.origin + *t * ray.direction;
      const Eigen::Vector3d normal = camera.rotation * point;  // unit sphere: normal = position
      if (-normal.dot(camera.rotation * ray.direction) < 0.7) continue;
      const double depth = camera_depth(camera, point);
      ASSERT_EQ(back.object[i], 0.0f) << column << "," << row;
      EXPECT_NEAR(back.depth[i], depth, 1e-4 * depth) << column << "," << row;
      EXPECT_LT((pixel_normal(back, i).cast<double>() - normal).norm(), 1e-3)
          << column << "," << row;
      ++checked;
    }
  EXPECT_GT(checked, 2000);  // the disc within 45°: ~5300 pixels orthographic, ~2700 pinhole
}

TEST(RenderPasses, UnitSphereOrthographicDepthAndNormalsAreAnalytic) {
  const SceneObject sphere = scene_object(icosphere(1));
  expect_sphere(fit_camera(View::kFront, sphere.vertices, kSide, kSide));
}

TEST(RenderPasses, UnitSpherePinholeDepthAndNormalsAreAnalytic) {
  const SceneObject sphere = scene_object(icosphere(1));
  const Eigen::Matrix3d rotation = orbit_rotation(0.6, 0.3);
  Camera camera = fit_pinhole_camera(rotation, sphere.vertices, kSide, kSide, 50.0 * M_PI / 180);
  expect_sphere(camera);
}

// The cube of edge 1 about the origin with every face's corners its own (a triangle soup), so
// that each face shows its flat normal.
Mesh flat_cube() {
  const Mesh shared = cube();
  Mesh soup;
  soup.vertices.resize(3 * shared.faces.rows(), 3);
  soup.faces.resize(shared.faces.rows(), 3);
  for (Eigen::Index f = 0; f < shared.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      soup.vertices.row(3 * f + k) = shared.vertices.row(shared.faces(f, k));
      soup.faces(f, k) = std::int32_t(3 * f + k);
    }
  return soup;
}

// Ray against the box [−½, ½]³ (slabs): the entry t and the outward normal of the entry face.
std::optional<std::pair<double, Eigen::Vector3d>> hit_unit_cube(const Ray& ray) {
  double enter = -std::numeric_limits<double>::infinity();
  double leave = std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    const double o = ray.origin[axis], d = ray.direction[axis];
    if (std::abs(d) < 1e-12) {
      if (std::abs(o) > 0.5) return std::nullopt;
      continue;
    }
    double t0 = (-0.5 - o) / d, t1 = (0.5 - o) / d;
    double sign = -1.0;
    if (t0 > t1) std::swap(t0, t1), sign = 1.0;
    if (t0 > enter) {
      enter = t0;
      normal = Eigen::Vector3d::Zero();
      normal[axis] = sign;
    }
    leave = std::min(leave, t1);
  }
  if (enter > leave) return std::nullopt;
  return std::pair{enter, normal};
}

TEST(RenderPasses, TiltedCubeDepthAndFlatNormalsAreAnalytic) {
  const SceneObject box = scene_object(flat_cube());
  const Camera camera = fit_camera(orbit_rotation(0.5, 0.4), box.vertices, kSide, kSide);
  const ReadBack back = write_and_read(render_passes(camera, std::span(&box, 1)));
  int checked = 0;
  for (int row = 0; row < kSide; ++row)
    for (int column = 0; column < kSide; ++column) {
      const std::size_t i = std::size_t(row) * kSide + column;
      const Ray ray = pixel_ray(camera, column, row);
      const auto hit = hit_unit_cube(ray);
      // Pixels within a pixel's width of an edge of the silhouette or of a face may go either
      // way; the ray nudged by half a pixel must agree on the face.
      const double half = 0.5 / camera.pixels_per_metre;
      bool stable = true;
      for (const Eigen::Vector3d& nudge :
           {Eigen::Vector3d(half, 0, 0), Eigen::Vector3d(0, half, 0), Eigen::Vector3d(-half, 0, 0),
            Eigen::Vector3d(0, -half, 0)}) {
        const auto other =
            hit_unit_cube({ray.origin + camera.rotation.transpose() * nudge, ray.direction});
        stable = stable && bool(other) == bool(hit) && (!hit || other->second == hit->second);
      }
      if (!stable) continue;
      if (!hit) {
        EXPECT_TRUE(std::isinf(back.depth[i])) << column << "," << row;
        EXPECT_EQ(back.object[i], -1.0f);
        continue;
      }
      const double depth = camera_depth(camera, ray.origin + hit->first * ray.direction);
      EXPECT_NEAR(back.depth[i], depth, 1e-4 * depth) << column << "," << row;
      const Eigen::Vector3d normal = camera.rotation * hit->second;
      EXPECT_LT((pixel_normal(back, i).cast<double>() - normal).norm(), 1e-3)
          << column << "," << row;
      ++checked;
    }
  EXPECT_GT(checked, kSide * kSide / 4);
}

TEST(RenderPasses, TwoPartSphereShowsEachVertexPart) {
  // Part 3 for vertices with x < 0, part 7 for the rest; a pixel's part is its nearest vertex's,
  // so pixels farther than 0.1 m (level 4: an edge ≤ 0.08 m) from x = 0 are certain.
  SceneObject sphere = scene_object(icosphere(4));
  for (Eigen::Index v = 0; v < sphere.vertices.rows(); ++v)
    sphere.vertex_part.push_back(sphere.vertices(v, 0) < 0 ? 3 : 7);
  const Camera camera = fit_camera(View::kFront, sphere.vertices, kSide, kSide);
  const ReadBack back = write_and_read(render_passes(camera, std::span(&sphere, 1)));
  int left = 0, right = 0;
  for (int row = 0; row < kSide; ++row)
    for (int column = 0; column < kSide; ++column) {
      const std::size_t i = std::size_t(row) * kSide + column;
      if (back.object[i] < 0) {
        EXPECT_EQ(back.part[i], -1.0f);
        continue;
      }
      const Eigen::Vector3d point = camera.unproject(column + 0.5, row + 0.5, back.depth[i]);
      if (point.x() < -0.1) {
        EXPECT_EQ(back.part[i], 3.0f);
        ++left;
      }
      if (point.x() > 0.1) {
        EXPECT_EQ(back.part[i], 7.0f);
        ++right;
      }
      // The vertex pass names a vertex of this mesh near the point seen.
      ASSERT_GE(back.vertex[i], 0.0f);
      ASSERT_LT(back.vertex[i], float(sphere.vertices.rows()));
      const Eigen::Vector3d v = sphere.vertices.row(int(back.vertex[i])).cast<double>().transpose();
      EXPECT_LT((v - point).norm(), 0.08) << column << "," << row;
    }
  EXPECT_GT(left, 1000);
  EXPECT_GT(right, 1000);
}

TEST(RenderPasses, ObjectPassTellsTwoMeshesApart) {
  const SceneObject objects[] = {scene_object(icosphere(2, 0.5, {-1, 0, 0}), 0),
                                 scene_object(cube(1.0, {1, 0, 0}), 2)};
  Eigen::MatrixXf both(objects[0].vertices.rows() + objects[1].vertices.rows(), 3);
  both << objects[0].vertices, objects[1].vertices;
  const Camera camera = fit_camera(View::kFront, RowMatrixXf(both), kSide, kSide);
  const ReadBack back = write_and_read(render_passes(camera, objects));
  for (int row = 0; row < kSide; ++row)
    for (int column = 0; column < kSide; ++column) {
      const std::size_t i = std::size_t(row) * kSide + column;
      const double x = camera.unproject(column + 0.5, row + 0.5, 1.0).x();
      if (back.object[i] == 0.0f) {
        EXPECT_LT(x, -0.45);
      }
      if (back.object[i] == 2.0f) {
        EXPECT_GT(x, 0.45);
      }
      EXPECT_TRUE(back.object[i] == -1.0f || back.object[i] == 0.0f || back.object[i] == 2.0f);
    }
  const Eigen::Index centre_left = (kSide / 2) * kSide + kSide / 4;
  EXPECT_EQ(back.object[std::size_t(centre_left)], 0.0f);
  EXPECT_EQ(back.object[std::size_t(centre_left + kSide / 2)], 2.0f);
}

TEST(RenderPasses, RejectsPartsOfTheWrongSizeAndSharedIds) {
  SceneObject sphere = scene_object(icosphere(1));
  const Camera camera = fit_camera(View::kFront, sphere.vertices, 16, 16);
  sphere.vertex_part = {1, 2};
  EXPECT_TRUE(throws_error_with([&] { render_passes(camera, std::span(&sphere, 1)); },
                                {"vertex_part", "42"}));
  const SceneObject twins[] = {scene_object(icosphere(1)), scene_object(icosphere(1))};
  EXPECT_TRUE(throws_error_with([&] { render_passes(camera, twins); }, {"share the id 0"}));
}

// The Embree backend against the rasterizer on the same scenes: both sample pixel centres, so
// they agree except where a centre lies within rounding of an edge (a different face, or
// background against a sliver of surface) — the rasterizer snaps vertices to 1/256 pixel —, and
// where depth and nearest vertex are compared, only on surfaces facing the camera within ~70°
// (there the snapping moves depth by less than 1e-4 of it).
void expect_backends_agree(const Camera& camera, std::span<const SceneObject> objects) {
  const Passes raster = render_passes(camera, objects, Method::kRaster);
  const Passes embree = render_passes(camera, objects, Method::kEmbree);
  const std::size_t pixels = raster.frame.depth.size();
  std::size_t covered = 0, coverage_differs = 0, face_differs = 0, vertex_differs = 0;
  for (std::size_t i = 0; i < pixels; ++i) {
    const bool r = raster.frame.face[i] >= 0, e = embree.frame.face[i] >= 0;
    covered += r;
    if (r != e) {
      ++coverage_differs;
      continue;
    }
    if (!r) {
      EXPECT_TRUE(std::isinf(embree.frame.depth[i]));
      EXPECT_EQ(embree.part[i], -1);
      continue;
    }
    if (raster.frame.face[i] != embree.frame.face[i] ||
        raster.frame.object[i] != embree.frame.object[i]) {
      ++face_differs;
      continue;
    }
    EXPECT_LT((raster.frame.normal[i] - embree.frame.normal[i]).norm(), 1e-3) << i;
    if (std::abs(raster.frame.normal[i].z()) < 0.35f) continue;
    EXPECT_NEAR(raster.frame.depth[i], embree.frame.depth[i], 1e-4 * raster.frame.depth[i]) << i;
    vertex_differs += raster.vertex[i] != embree.vertex[i] || raster.part[i] != embree.part[i];
  }
  ASSERT_GT(covered, pixels / 10);
  EXPECT_LE(coverage_differs, covered / 200) << "pixels covered by one backend only";
  EXPECT_LE(face_differs, covered / 100) << "pixels showing different faces";
  EXPECT_LE(vertex_differs, covered / 200) << "pixels naming different nearest vertices";
}

TEST(RenderPasses, EmbreeAgreesWithTheRasterizer) {
  SceneObject sphere = scene_object(icosphere(3, 0.6, {-0.8, 0, 0}), 1);
  for (Eigen::Index v = 0; v < sphere.vertices.rows(); ++v)
    sphere.vertex_part.push_back(sphere.vertices(v, 1) < 0 ? 4 : 9);
  const SceneObject objects[] = {sphere, scene_object(flat_cube(), 3)};
  Eigen::MatrixXf both(objects[0].vertices.rows() + objects[1].vertices.rows(), 3);
  both << objects[0].vertices, objects[1].vertices;
  const RowMatrixXf all(both);
  const Eigen::Matrix3d rotation = orbit_rotation(0.9, 0.35);
  expect_backends_agree(fit_camera(rotation, all, 160, 120), objects);
  expect_backends_agree(fit_pinhole_camera(rotation, all, 160, 120, 0.8), objects);
}

TEST(RenderPasses, EmbreeSphereDepthIsAnalytic) {
  const SceneObject sphere = scene_object(icosphere(6));
  const Camera camera = fit_camera(View::kFront, sphere.vertices, 64, 64);
  const Passes passes = render_passes(camera, std::span(&sphere, 1), Method::kEmbree);
  // The centre pixel's ray passes (almost) through the pole, 1 m in front of the plane.
  const std::size_t centre = 32 * 64 + 32;
  const Ray ray = pixel_ray(camera, 32, 32);
  const double depth = camera_depth(camera, ray.origin + *hit_unit_sphere(ray) * ray.direction);
  EXPECT_NEAR(passes.frame.depth[centre], depth, 1e-4 * depth);
}

TEST(ChannelStatistics, CountsFiniteInfiniteAndNan) {
  io::ExrImage image;
  image.width = 2;
  image.height = 2;
  image.channels.push_back({"depth",
                            {1.0f, 3.0f, std::numeric_limits<float>::infinity(),
                             std::numeric_limits<float>::quiet_NaN()}});
  const auto stats = channel_statistics(image);
  ASSERT_EQ(stats.size(), 1u);
  EXPECT_EQ(stats[0].finite, 2);
  EXPECT_EQ(stats[0].infinite, 1);
  EXPECT_EQ(stats[0].nan, 1);
  EXPECT_EQ(stats[0].min, 1.0);
  EXPECT_EQ(stats[0].max, 3.0);
  EXPECT_EQ(stats[0].mean, 2.0);
}

}  // namespace
}  // namespace smplsynth::render
