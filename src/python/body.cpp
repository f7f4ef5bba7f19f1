// smplsynth.Body: a model and its forward pass, with smplx's argument names.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <mutex>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/model_file.hpp"
#include "smplsynth/core/error.hpp"

namespace smplsynth::python {
namespace {

// What Body.forward returns, as smplx's output does: B bodies, V vertices, J joints.
struct BodyOutput {
  py::array_t<float> vertices;  // (B, V, 3) float32, metres
  py::array_t<float> joints;    // (B, J, 3) float32, metres: posed joints, transl included
};

// Bodies posed between two looks for Ctrl-C: about 10 ms of the default body on 2 cores.
constexpr std::int64_t kBodiesPerBlock = 256;

body::Model load_body_model(const std::optional<std::filesystem::path>& model) {
  return run_released("Body", "loading the model", [&] {
    return model ? body::load_model(*model) : body::load_default_model();
  });
}

// The batch: B from the first argument given (its first dimension; 1 when none is, smplx's
// default), and the shape every argument's first dimension must have: "B" for that argument, "B=4"
// for the others.
struct Batch {
  py::ssize_t size = 1;
  std::string_view source;  // the argument B was taken from
  std::string label;        // "B=4"

  Dim rows(std::string_view argument) const {
    return argument == source ? Dim{-1, "B"} : Dim{size, label};
  }
};

Batch batch_of(std::initializer_list<std::pair<std::string_view, py::handle>> arguments) {
  for (const auto& [name, value] : arguments)
    if (!value.is_none()) {
      const py::array array = float_array(value, name);
      const py::ssize_t B = array.ndim() > 0 ? array.shape(0) : 1;
      return {B, name, "B=" + std::to_string(B)};
    }
  return {1, "", "B=1"};
}

// The command's pose of bodies: the global orientation in columns 0..2, then the body joints' (an
// argument of 0 columns: zeros).
void join_pose(const Eigen::Ref<const RowMatrixXf>& global_orient,
               const Eigen::Ref<const RowMatrixXf>& body_pose, int J, RowMatrixXf& pose) {
  pose.setZero(global_orient.rows(), 3 * J);
  if (global_orient.cols() > 0) pose.leftCols(3) = global_orient;
  if (body_pose.cols() > 0) pose.rightCols(3 * (J - 1)) = body_pose;
}

class PyBody {
 public:
  explicit PyBody(const std::optional<std::filesystem::path>& model)
      : model_(load_body_model(model)), pass_(model_) {}

  // See the docstring in bind_body.
  BodyOutput forward(const py::object& betas, const py::object& body_pose,
                     const py::object& global_orient, const py::object& transl) {
    const Batch batch = batch_of({{"betas", betas},
                                  {"body_pose", body_pose},
                                  {"global_orient", global_orient},
                                  {"transl", transl}});
    const py::ssize_t B = batch.size, J = model_.joint_count();
    // 1. The arguments, checked, as B rows (float32 C-order ones in place); one left out has no
    // columns (zeros).
    const auto argument = [&](const py::object& value, std::string_view name, Dim columns) {
      if (value.is_none()) return FloatArray(std::vector<py::ssize_t>{B, 0});
      return checked_floats(value, name, {batch.rows(name), columns});
    };
    const FloatArray shape_coefficients = argument(betas, "betas", {-1, "K"});
    if (shape_coefficients.shape(1) > model_.shape_count())
      fail("betas", "expected shape (B, K) with K at most " + std::to_string(model_.shape_count()) +
                        " (the model's), got " + shape_string(shape_coefficients));
    const FloatArray orientation = argument(global_orient, "global_orient", {3, ""});
    const FloatArray joint_rotations = argument(body_pose, "body_pose", {3 * (J - 1), ""});
    const FloatArray translation = argument(transl, "transl", {3, ""});
    // 2. The forward pass, without the GIL and in blocks (Ctrl-C between them).
    auto [owner, bodies] = own(pose_bodies(as_rows(shape_coefficients), as_rows(orientation),
                                           as_rows(joint_rotations), as_rows(translation)));
    // 3. Its buffers as the arrays' memory.
    return {array_over(bodies->vertices.data(), {B, model_.vertex_count(), 3}, owner),
            array_over(bodies->joints.data(), {B, J, 3}, owner)};
  }

  const body::Model& model() const { return model_; }

 private:
  // The vertices and joints of the B bodies (arguments as rows; 0 columns: zeros), written a
  // block of bodies at a time; one block at a time across callers, since the pass keeps scratch
  // (a body's bits do not depend on its block).
  body::BodyBatch pose_bodies(const Eigen::Ref<const RowMatrixXf>& betas,
                              const Eigen::Ref<const RowMatrixXf>& global_orient,
                              const Eigen::Ref<const RowMatrixXf>& body_pose,
                              const Eigen::Ref<const RowMatrixXf>& transl) {
    const std::int64_t B = betas.rows();
    const int J = model_.joint_count();
    const std::string doing = "posing " + std::to_string(B) + " bodies";
    body::BodyBatch out;
    run_released("Body.forward", doing, [&] {
      out.vertices.resize(B, 3 * model_.vertex_count());
      out.joints.resize(B, 3 * J);
    });
    RowMatrixXf pose, transforms;  // of one block
    run_in_blocks(
        "Body.forward", doing, B, kBodiesPerBlock, [&](std::int64_t first, std::int64_t n) {
          join_pose(global_orient.middleRows(first, n), body_pose.middleRows(first, n), J, pose);
          transforms.resize(n, 16 * J);
          const std::lock_guard lock(mutex_);
          pass_.run(betas.middleRows(first, n), pose, transl.middleRows(first, n),
                    body::BodyRows{out.vertices.middleRows(first, n),
                                   out.joints.middleRows(first, n), transforms});
        });
    return out;
  }

  body::Model model_;
  body::ForwardPass pass_;
  std::mutex mutex_;
};

py::array_t<std::int32_t> faces_of(const body::Model& model) {
  const FaceMatrix& faces = model.arrays().faces;
  return py::array_t<std::int32_t>({static_cast<py::ssize_t>(faces.rows()), py::ssize_t{3}},
                                   faces.data());
}

py::array_t<std::int64_t> parents_of(const body::Model& model) {
  const std::vector<int>& parents = model.arrays().parents;
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(parents.size()));
  std::copy(parents.begin(), parents.end(), out.mutable_data());
  return out;
}

}  // namespace

void bind_body(py::module_& m) {
  py::class_<BodyOutput>(m, "BodyOutput", "What Body.forward returns (smplx's names).")
      .def_readonly("vertices", &BodyOutput::vertices, "(B, V, 3) float32, metres")
      .def_readonly("joints", &BodyOutput::joints,
                    "(B, J, 3) float32, metres: the posed joints, transl included");

  py::class_<PyBody>(m, "Body", R"(An SMPL-family body model and its batched forward pass.

Body(model=None): None is the built-in default body (docs/default-body.md); a path is a model
file as the command reads it (.pkl or .npz, docs/model-files.md). Errors name the file and key.)")
      .def(py::init<const std::optional<std::filesystem::path>&>(), py::arg("model") = py::none())
      .def("forward", &PyBody::forward, py::kw_only(), py::arg("betas") = py::none(),
           py::arg("body_pose") = py::none(), py::arg("global_orient") = py::none(),
           py::arg("transl") = py::none(),
           R"(The forward pass of B bodies (smplx's argument names; each may be omitted: zeros).

betas          (B, K') shape coefficients, K' <= num_betas (the rest are 0)
body_pose      (B, 3(J-1)) axis-angle radians of joints 1..J-1, joint-major (69 for SMPL)
global_orient  (B, 3) axis-angle radians of the root (joint 0)
transl         (B, 3) metres
Any float dtype, C or Fortran order, or anything with __array__ (torch CPU tensors); float32
C-order betas and transl are read in place. B comes from the first argument given (1 if none).
Returns BodyOutput: vertices (B, V, 3) and joints (B, J, 3), float32 metres. Wrong shapes and
non-finite values raise smplsynth.Error (a ValueError) naming the argument.)")
      .def_property_readonly(
          "faces", [](const PyBody& b) { return faces_of(b.model()); },
          "(F, 3) int32, 0-based vertex indices, counter-clockwise seen from outside")
      .def_property_readonly(
          "parents", [](const PyBody& b) { return parents_of(b.model()); },
          "(J,) int64: each joint's parent, -1 for the root")
      .def_property_readonly(
          "joint_names", [](const PyBody& b) { return b.model().arrays().joint_names; },
          "J names, SMPL's order")
      .def_property_readonly(
          "num_betas", [](const PyBody& b) { return b.model().shape_count(); },
          "K: the most shape coefficients the model uses")
      .def_property_readonly(
          "vertex_count", [](const PyBody& b) { return b.model().vertex_count(); }, "V")
      .def_property_readonly(
          "source", [](const PyBody& b) { return b.model().source(); }, "the model file");
}

}  // namespace smplsynth::python
