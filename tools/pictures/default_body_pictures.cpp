// Renders the pictures of docs/default-body.md and docs/default-animal.md with smplsynth's own
// rasterizer:
//   default_body_pictures OUT_DIR [BODY.npz [ANIMAL.npz]]
// writes default-body-rest.png (front and side, betas 0), default-body-shapes.png (random betas)
// and default-body-poses.png (Table 5 poses); default-animal-rest.png (side and three-quarter,
// betas 0), default-animal-families.png (the five family means) and default-animal-poses.png
// (toys in random poses); all in body-part colours.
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
  std::vector<Eigen::Matrix3d> views;  // world→camera rotations
};

Eigen::Matrix3d animal_view(double azimuth_degrees, double elevation_degrees) {
  constexpr double kDegree = 3.14159265358979323846 / 180;
  // The animal's axes turned into the renderer's world, so the views see it as they see the body.
  return render::orbit_rotation(azimuth_degrees * kDegree, elevation_degrees * kDegree) *
         render::world_from_body(smplsynth::body::kSmalAxes);
}

// SMPL's 24 part colours; joints past them (the animal's tail and jaw) in darker copies.
Eigen::Vector3f part_colour(int joint) {
  const auto palette = render::part_palette();
  const int n = static_cast<int>(palette.size());
  return joint < n ? palette[joint] : Eigen::Vector3f(0.6f * palette[joint % n]);
}

std::vector<int> face_parts(const smplsynth::body::Model& model) {
  std::vector<int> part(model.face_count());
  const auto& w = model.arrays().weights;
  for (int f = 0; f < model.face_count(); ++f) {
    Eigen::VectorXf sum = Eigen::VectorXf::Zero(model.joint_count());
    for (int c = 0; c < 3; ++c)
      sum += Eigen::VectorXf(w.row(model.arrays().faces(f, c)).transpose());
    sum.maxCoeff(&part[f]);
  }
  return part;
}

// Tiles of tile × height pixels, side by side.
void draw(const smplsynth::body::Model& model, const Sheet& sheet, int tile, int height,
          const std::filesystem::path& out) {
  const int n = static_cast<int>(sheet.bodies.size());
  render::Frame frame(tile * n, height);
  const std::vector<int> part = face_parts(model);
  // Each body on its own tile, all at one scale: the smallest that fits every body.
  std::vector<render::Camera> cameras;
  double scale = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    cameras.push_back(render::fit_camera(sheet.views[i], sheet.bodies[i], tile, height));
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
  const auto rgb = render::shade(frame, [&](int, int face) { return part_colour(part[face]); });
  render::write_png(out, frame.width, frame.height, rgb);
  std::cout << "wrote " << out.string() << "\n";
}

RowMatrixXf pose_body(const smplsynth::body::Model& model, const Eigen::VectorXf& betas,
                      const Eigen::VectorXf& pose) {
  const auto body = smplsynth::body::forward_body(model, betas, pose);
  return body.vertices;
}

void draw_body(const smplsynth::body::Model& model, const std::filesystem::path& dir) {
  const Eigen::VectorXf zero_pose = Eigen::VectorXf::Zero(72),
                        zero_betas = Eigen::VectorXf::Zero(10);
  const Eigen::Matrix3d front = render::view_rotation(render::View::kFront),
                        side = render::view_rotation(render::View::kSide);

  Sheet rest;
  rest.bodies = {model.arrays().v_template, model.arrays().v_template};
  rest.views = {front, side};
  draw(model, rest, 400, 800, dir / "default-body-rest.png");

  Sheet shapes;
  smplsynth::RandomStream random(1, "pictures", 0);
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXf betas(10);
    for (int k = 0; k < 10; ++k)
      betas[k] = static_cast<float>(2.0 * random.normal());
    shapes.bodies.push_back(pose_body(model, betas, zero_pose));
    shapes.views.push_back(front);
  }
  draw(model, shapes, 260, 520, dir / "default-body-shapes.png");

  Sheet poses;
  for (int i = 0; i < 5; ++i) {
    poses.bodies.push_back(pose_body(model, zero_betas, smplsynth::testing::table5_pose(random)));
    poses.views.push_back(i % 2 ? side : front);
  }
  draw(model, poses, 260, 520, dir / "default-body-poses.png");
}

void draw_animal(const smplsynth::body::Model& model,
                 const smplsynth::body::AnimalIdentities& identities,
                 const std::filesystem::path& dir) {
  const int P = 3 * model.joint_count();
  const Eigen::Matrix3d side = animal_view(90, 0), three_quarter = animal_view(45, 20);

  Sheet rest;
  rest.bodies = {model.arrays().v_template, model.arrays().v_template};
  rest.views = {side, three_quarter};
  draw(model, rest, 400, 300, dir / "default-animal-rest.png");

  Sheet families;
  for (int f = 0; f < identities.cluster_means.rows(); ++f) {
    families.bodies.push_back(
        pose_body(model, identities.cluster_means.row(f).transpose(), Eigen::VectorXf::Zero(P)));
    families.views.push_back(three_quarter);
  }
  draw(model, families, 260, 220, dir / "default-animal-families.png");

  // Modest random rotations of every joint but the root (SMAL's range tables come later).
  Sheet poses;
  smplsynth::RandomStream random(2, "animal-pictures", 0);
  for (int i = 0; i < 5; ++i) {
    poses.bodies.push_back(pose_body(model, identities.toys_betas.row(i).transpose(),
                                     smplsynth::testing::modest_animal_pose(random)));
    poses.views.push_back(three_quarter);
  }
  draw(model, poses, 260, 220, dir / "default-animal-poses.png");
}

}  // namespace

int main(int argc, char** argv) try {
  namespace body = smplsynth::body;
  if (argc < 2) {
    std::cerr << "usage: default_body_pictures OUT_DIR [BODY.npz [ANIMAL.npz]]\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  draw_body(argc > 2 ? body::load_model(argv[2]) : body::load_default_model(), dir);
  const std::filesystem::path animal = argc > 3 ? argv[3] : body::default_animal_path();
  const auto identities = body::load_animal_identities(animal);
  if (!identities) smplsynth::fail(animal.string(), "has no toys_betas and cluster_means");
  draw_animal(body::load_model(animal), *identities, dir);
  return 0;
} catch (const smplsynth::Error& e) {
  std::cerr << "default_body_pictures: error: " << e.what() << "\n";
  return 1;
}
