// Rendering named meshes from the views the user asks for: shared by `render` (its own options)
// and `generate --render` (the same options behind a --render- prefix); docs/render.md.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "mesh_inputs.hpp"
#include "smplsynth/body/model.hpp"
#include "smplsynth/render/camera.hpp"
#include "smplsynth/render/passes.hpp"

namespace smplsynth::cli {

struct ViewOptions {
  std::string cameras = "front";  // comma-separated view names
  double azimuth = 30.0;          // degrees, camera custom
  double elevation = 15.0;        // degrees, camera custom
  std::string projection = "orthographic";
  double fov = 40.0;  // degrees, pinhole
  std::string size = "512x512";
  std::string method = "raster";
};

// Adds --camera, --azimuth, --elevation, --projection, --fov, --size and --method (each after
// `prefix`, e.g. "render-" for --render-camera) to `command`.
void add_view_options(CLI::App& command, ViewOptions& options, const std::string& prefix = "");

// The views, checked: their world→camera rotations, their names, the image size and method.
struct Views {
  std::vector<Eigen::Matrix3d> rotations;
  std::vector<std::string> names;
  int width = 0;
  int height = 0;
  render::Projection projection = render::Projection::kOrthographic;
  double fov = 0.0;  // radians
  render::Method method = render::Method::kRaster;
};

// Error naming the option for an unknown view name, a size that is not WxH within
// [1, kMaxImageSide] and a custom elevation outside (−90, 90).
Views parse_views(const ViewOptions& options, const std::string& prefix = "");

// For each view: the meshes side by side along its right axis, a camera fitted to them all, the
// passes (render/passes.hpp), written to DIR/NAME-VIEW.exr and, when `preview`, DIR/NAME-VIEW.png.
// `part` is the model's vertex_parts(), used by meshes with its topology; `axes` the model's
// (body::body_axes), so that the views are the body's: a SMAL animal stands, z up, as SMPL does.
// Returns the EXR paths.
std::vector<std::filesystem::path> render_views(const Views& views,
                                                const std::vector<NamedMesh>& meshes,
                                                const std::vector<std::int32_t>& part,
                                                const body::BodyAxes& axes,
                                                const std::filesystem::path& dir,
                                                const std::string& name, bool preview);

}  // namespace smplsynth::cli
