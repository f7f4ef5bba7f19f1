#include "scene_views.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "named_option.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/render/layout.hpp"
#include "smplsynth/render/pass_file.hpp"
#include "smplsynth/render/png.hpp"
#include "smplsynth/render/rasterizer.hpp"
#include "smplsynth/render/shade.hpp"

namespace smplsynth::cli {
namespace {

constexpr double kRadiansPerDegree = M_PI / 180.0;

std::vector<render::SceneObject> scene_objects(const std::vector<NamedMesh>& meshes,
                                               const std::vector<std::int32_t>& part) {
  std::vector<render::SceneObject> objects;
  for (std::size_t i = 0; i < meshes.size(); ++i)
    objects.push_back({meshes[i].vertices, meshes[i].faces,
                       meshes[i].model_topology ? part : std::vector<std::int32_t>{}, int(i)});
  return objects;
}

// Every object's vertices stacked (ΣV×3), for fitting one camera to all of them.
RowMatrixXf all_vertices(const std::vector<render::SceneObject>& objects) {
  Eigen::Index rows = 0;
  for (const auto& object : objects)
    rows += object.vertices.rows();
  RowMatrixXf all(rows, 3);
  rows = 0;
  for (const auto& object : objects) {
    all.middleRows(rows, object.vertices.rows()) = object.vertices;
    rows += object.vertices.rows();
  }
  return all;
}

render::Camera fit_view(const Views& views, const Eigen::Matrix3d& rotation,
                        const std::vector<render::SceneObject>& objects) {
  const RowMatrixXf all = all_vertices(objects);
  if (views.projection == render::Projection::kPinhole)
    return render::fit_pinhole_camera(rotation, all, views.width, views.height, views.fov);
  return render::fit_camera(rotation, all, views.width, views.height);
}

}  // namespace

void add_view_options(CLI::App& command, ViewOptions& options, const std::string& prefix) {
  const std::string p = "--" + prefix;
  command
      .add_option(p + "camera", options.cameras,
                  "views, comma-separated: front, side, back, top, custom (" + p + "azimuth, " + p +
                      "elevation)")
      ->capture_default_str();
  command
      .add_option(p + "azimuth", options.azimuth, "custom view: degrees about +y from the front")
      ->capture_default_str();
  command
      .add_option(p + "elevation", options.elevation,
                  "custom view: degrees above the body, in (-90, 90)")
      ->capture_default_str();
  command.add_option(p + "projection", options.projection, "orthographic or pinhole")
      ->capture_default_str()
      ->check(one_of(render::kProjectionNames));
  command.add_option(p + "fov", options.fov, "pinhole: vertical field of view, degrees")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 179.0));
  command.add_option(p + "size", options.size, "image size WxH, pixels")->capture_default_str();
  command
      .add_option(p + "method", options.method, "raster (CPU rasterizer) or embree (ray casting)")
      ->capture_default_str()
      ->check(one_of(render::kMethodNames));
}

Views parse_views(const ViewOptions& options, const std::string& prefix) {
  Views views;
  int width = 0, height = 0;
  char x = 0, extra = 0;
  const int read = std::sscanf(options.size.c_str(), "%d%c%d%c", &width, &x, &height, &extra);
  if (read != 3 || x != 'x' || width < 1 || height < 1 || width > render::kMaxImageSide ||
      height > render::kMaxImageSide)
    fail("--" + prefix + "size", "expected WxH with sides in [1, " +
                                     std::to_string(render::kMaxImageSide) +
                                     "], e.g. 512x512, got '" + options.size + "'");
  views.width = width;
  views.height = height;
  views.projection = render::parse_projection(options.projection, "--" + prefix + "projection");
  views.fov = options.fov * kRadiansPerDegree;
  views.method = render::parse_method(options.method, "--" + prefix + "method");
  std::stringstream list(options.cameras);
  for (std::string camera; std::getline(list, camera, ',');) {
    // "custom" is the orbit of --azimuth and --elevation; any other name is a render::View.
    if (camera == "custom") {
      try {
        views.rotations.push_back(render::orbit_rotation(options.azimuth * kRadiansPerDegree,
                                                         options.elevation * kRadiansPerDegree));
      } catch (const Error& error) {  // name the options ("camera: expected ..." names none)
        fail("--" + prefix + "azimuth, --" + prefix + "elevation", error.what());
      }
    } else {
      std::vector<std::string> known;
      for (const auto& named : render::kViewNames)
        known.emplace_back(named.name);
      known.emplace_back("custom");
      const auto view = std::find(known.begin(), known.end() - 1, camera);
      if (view == known.end() - 1) fail_unknown_name("--" + prefix + "camera", camera, known);
      views.rotations.push_back(
          render::view_rotation(render::kViewNames[view - known.begin()].value));
    }
    views.names.push_back(camera);
  }
  if (views.names.empty())
    fail("--" + prefix + "camera", "expected at least one view, got '" + options.cameras + "'");
  return views;
}

std::vector<std::filesystem::path> render_views(const Views& views,
                                                const std::vector<NamedMesh>& meshes,
                                                const std::vector<std::int32_t>& part,
                                                const body::BodyAxes& axes,
                                                const std::filesystem::path& dir,
                                                const std::string& name, bool preview) {
  std::vector<std::filesystem::path> written;
  for (std::size_t view = 0; view < views.rotations.size(); ++view) {
    const Eigen::Matrix3d rotation = views.rotations[view] * render::world_from_body(axes);
    std::vector<render::SceneObject> objects = scene_objects(meshes, part);
    render::place_side_by_side(objects, rotation.row(0).transpose());
    const render::Camera camera = fit_view(views, rotation, objects);
    const render::Passes passes = render::render_passes(camera, objects, views.method);
    const std::filesystem::path stem = dir / (name + "-" + views.names[view]);
    render::write_pass_file(stem.string() + ".exr", passes);
    if (preview)
      render::write_png(stem.string() + ".png", views.width, views.height,
                        render::shade_parts(passes.frame, passes.part));
    written.push_back(stem.string() + ".exr");
  }
  return written;
}

}  // namespace smplsynth::cli
