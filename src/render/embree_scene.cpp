#include "embree_scene.hpp"

#include <embree3/rtcore.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "smplsynth/body/vertex_normals.hpp"
#include "smplsynth/core/error.hpp"

namespace smplsynth::render::detail {
namespace {

constexpr std::string_view kWhere = "render (embree)";

std::string error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
    default:
      return "unknown error " + std::to_string(int(code));
  }
}

// The one place where Embree's error codes become Errors: after each group of calls.
void check_device(RTCDevice device, std::string_view step) {
  const RTCError code = rtcGetDeviceError(device);
  if (code != RTC_ERROR_NONE) fail(kWhere, std::string(step) + ": Embree " + error_name(code));
}

// One RAII type per Embree handle.
class Device {
 public:
  Device() : handle_(rtcNewDevice(nullptr)) {
    if (handle_ == nullptr)
      fail(kWhere, "Embree could not create a device: " + error_name(rtcGetDeviceError(nullptr)));
  }
  ~Device() { rtcReleaseDevice(handle_); }
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  RTCDevice get() const { return handle_; }

 private:
  RTCDevice handle_;
};

class Scene {
 public:
  explicit Scene(const Device& device) : handle_(rtcNewScene(device.get())) {
    check_device(device.get(), "rtcNewScene");
  }
  ~Scene() { rtcReleaseScene(handle_); }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  RTCScene get() const { return handle_; }

 private:
  RTCScene handle_;
};

// Step 1 for one object: its triangles, copied into Embree-owned buffers (Embree wants 16-byte
// padding after the last vertex, which the object's arrays do not promise).
void attach_object(const Device& device, const Scene& scene, const SceneObject& object,
                   unsigned geometry_id) {
  RTCGeometry geometry = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  check_device(device.get(), "rtcNewGeometry");
  const std::size_t V = std::size_t(object.vertices.rows()), F = std::size_t(object.faces.rows());
  auto* positions = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), V));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), F));
  if (positions == nullptr || indices == nullptr) {
    rtcReleaseGeometry(geometry);
    check_device(device.get(), "rtcSetNewGeometryBuffer");
    fail(kWhere, "Embree gave no geometry buffer");
  }
  std::copy_n(object.vertices.data(), 3 * V, positions);
  for (std::size_t i = 0; i < 3 * F; ++i)
    indices[i] = unsigned(object.faces.data()[i]);
  rtcCommitGeometry(geometry);
  rtcAttachGeometryByID(scene.get(), geometry, geometry_id);
  rtcReleaseGeometry(geometry);  // the scene holds it now
  check_device(device.get(), "attaching a mesh");
}

// What step 3 needs per object, in camera axes.
struct ObjectShading {
  Eigen::MatrixX3f normals;  // V×3 unit vertex normals, camera axes
};

}  // namespace

void cast_rays(const Camera& camera, std::span<const SceneObject> objects, Frame& frame) {
  for (const SceneObject& object : objects)
    check_draw(camera, object.vertices, object.faces, frame, object.id);

  // 1. The scene.
  Device device;
  Scene scene(device);
  std::vector<ObjectShading> shading;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    attach_object(device, scene, objects[i], unsigned(i));
    shading.push_back(
        {(body::vertex_normals(objects[i].vertices, objects[i].faces) * camera.rotation.transpose())
             .cast<float>()});
  }
  rtcCommitScene(scene.get());
  check_device(device.get(), "rtcCommitScene (building the BVH)");

  // 2–3. One ray per pixel centre.
  const Eigen::Vector3d view_axis = -camera.rotation.row(2).transpose();  // world, unit
  const bool pinhole = camera.projection == Projection::kPinhole;
#pragma omp parallel for schedule(dynamic, 8)
  for (int row = 0; row < frame.height; ++row) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int column = 0; column < frame.width; ++column) {
      const Eigen::Vector3d origin =
          pinhole ? camera.centre : camera.unproject(column + 0.5, row + 0.5, 0.0);
      const Eigen::Vector3d direction =
          pinhole ? Eigen::Vector3d(camera.unproject(column + 0.5, row + 0.5, 1.0) - camera.centre)
                        .normalized()
                  : view_axis;
      RTCRayHit hit{};
      hit.ray.org_x = float(origin.x()), hit.ray.org_y = float(origin.y());
      hit.ray.org_z = float(origin.z());
      hit.ray.dir_x = float(direction.x()), hit.ray.dir_y = float(direction.y());
      hit.ray.dir_z = float(direction.z());
      hit.ray.tnear = 0.0f;
      hit.ray.tfar = std::numeric_limits<float>::infinity();
      hit.ray.mask = ~0u;
      hit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene.get(), &context, &hit);
      if (hit.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;

      const SceneObject& object = objects[hit.hit.geomID];
      const int face = int(hit.hit.primID);
      const std::size_t i = std::size_t(row) * std::size_t(frame.width) + std::size_t(column);
      frame.depth[i] = float(double(hit.ray.tfar) * direction.dot(view_axis));
      const float u = hit.hit.u, v = hit.hit.v;
      const Eigen::MatrixX3f& n = shading[hit.hit.geomID].normals;
      Eigen::Vector3f normal = (1.0f - u - v) * n.row(object.faces(face, 0)).transpose() +
                               u * n.row(object.faces(face, 1)).transpose() +
                               v * n.row(object.faces(face, 2)).transpose();
      const float length = normal.norm();
      if (length > 1e-6f) {
        normal /= length;
      } else {
        // Embree's Ng = (v1 − v0) × (v2 − v0), world axes.
        normal = (camera.rotation.cast<float>() *
                  Eigen::Vector3f(hit.hit.Ng_x, hit.hit.Ng_y, hit.hit.Ng_z))
                     .normalized();
      }
      frame.normal[i] = normal;
      frame.face[i] = face;
      frame.object[i] = object.id;
    }
  }
  check_device(device.get(), "rtcIntersect1");
}

}  // namespace smplsynth::render::detail
