// Renders the pictures of docs/default-body.md with smplsynth's own rasterizer:
//   default_body_pictures OUT_DIR [MODEL.npz]
// writes default-body-rest.png (front and side, betas 0), default-body-shapes.png (random betas)
// and default-body-poses.png (Table 5 poses), in body-part colours.
#include <Eigen/Core>
#include <iostream>
#include <limits>
#include <vector>

#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/random.hpp"
#include "smplsynth/render/camera.hpp"
#include "smplsynth/render/png.hpp"
#include "smplsynth/render/rasterizer.hpp"
#include "smplsynth/render/shade.hpp"
#include "support/npt_table5.hpp"

namespace {

using smplsynth::RowMatrixXf;
namespace render = smplsynth::render;

// Each body's vertices, shifted along the camera's right so the bodies stand side by side.
struct Sheet {
  std::vector<RowMatrixXf> bodies;
  std::vector<render::View> views;
};

std::vector<int> face_parts(const smplsynth::body::Model& model) {
  std::vector<int> part(model.face_count());
  const auto& w = model.arrays().weights;
  for (int f = 0; f < model.face_count(); ++f) {
    Eigen::VectorXf sum = Eigen::VectorXf::Zero(24);
    for (int c = 0; c < 3; ++c)
      sum += Eigen::VectorXf(w.row(model.arrays().faces(f, c)).transpose());
    sum.maxCoeff(&part[f]);
  }
  return part;
}

void draw(const smplsynth::body::Model& model, const Sheet& sheet, int tile,
          const std::filesystem::path& out) {
  const int n = static_cast<int>(sheet.bodies.size());
  render::Frame frame(tile * n, 2 * tile);
  const std::vector<int> part = face_parts(model);
  const auto palette = render::part_palette();
  // Each body on its own tile, all at one scale: the smallest that fits every body.
  std::vector<render::Camera> cameras;
  double scale = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    cameras.push_back(render::fit_camera(sheet.views[i], sheet.bodies[i], tile, 2 * tile));
    scale = std::min(scale, cameras.back().pixels_per_metre);
  }
  for (int i = 0; i < n; ++i) {
    render::Camera camera = cameras[i];
    camera.pixels_per_metre = scale;
    render::Camera wide = camera;
    wide.width = tile * n;
    wide.centre -= camera.rotation.transpose() *
                   Eigen::Vector3d((i - (n - 1) / 2.0) * tile / camera.pixels_per_metre, 0, 0);
    render::rasterize(wide, sheet.bodies[i], model.arrays().faces, frame, i);
  }
  const auto rgb = render::shade(frame, [&](int, int face) { return palette[part[face]]; });
  render::write_png(out, frame.width, frame.height, rgb);
  std::cout << "wrote " << out.string() << "\n";
}

RowMatrixXf pose_body(const smplsynth::body::Model& model, const Eigen::VectorXf& betas,
                      const Eigen::VectorXf& pose) {
  const auto body = smplsynth::body::forward_body(model, betas, pose);
  return body.vertices;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::cerr << "usage: default_body_pictures OUT_DIR [MODEL.npz]\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const auto model =
      argc > 2 ? smplsynth::body::load_model(argv[2]) : smplsynth::body::load_default_model();
  const Eigen::VectorXf zero_pose = Eigen::VectorXf::Zero(72),
                        zero_betas = Eigen::VectorXf::Zero(10);

  Sheet rest;
  rest.bodies = {model.arrays().v_template, model.arrays().v_template};
  rest.views = {render::View::kFront, render::View::kSide};
  draw(model, rest, 400, dir / "default-body-rest.png");

  Sheet shapes;
  smplsynth::RandomStream random(1, "pictures", 0);
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXf betas(10);
    for (int k = 0; k < 10; ++k)
      betas[k] = static_cast<float>(2.0 * random.normal());
    shapes.bodies.push_back(pose_body(model, betas, zero_pose));
    shapes.views.push_back(render::View::kFront);
  }
  draw(model, shapes, 260, dir / "default-body-shapes.png");

  Sheet poses;
  for (int i = 0; i < 5; ++i) {
    poses.bodies.push_back(pose_body(model, zero_betas, smplsynth::testing::table5_pose(random)));
    poses.views.push_back(i % 2 ? render::View::kSide : render::View::kFront);
  }
  draw(model, poses, 260, dir / "default-body-poses.png");
  return 0;
} catch (const smplsynth::Error& e) {
  std::cerr << "default_body_pictures: error: " << e.what() << "\n";
  return 1;
}
