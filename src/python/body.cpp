// smplsynth.Body: a model and its forward pass, with smplx's argument names.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <mutex>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "errors.hpp"
#include "smplsynth/body/default_body.hpp"
#include "smplsynth/body/forward.hpp"
#include "smplsynth/body/full_pose.hpp"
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
    return body::load_model_argument(model ? model->string() : "");
  });
}

// Body.forward's arguments in the order B is looked for: the first given sets it (1 when none
// is, smplx's default).
std::vector<std::string_view> argument_order() {
  std::vector<std::string_view> names{"betas", "body_pose", "global_orient", "transl"};
  for (const std::string_view name : body::smplx_argument_names())
    if (std::ranges::find(names, name) == names.end()) names.push_back(name);
  return names;
}

// The batch: B from the first argument given, and the shape every argument's first dimension
// must have: "B" for that argument, "B=4" for the others.
struct Batch {
  py::ssize_t size = 1;
  std::string_view source;  // the argument B was taken from
  std::string label;        // "B=4"

  Dim rows(std::string_view argument) const {
    return argument == source ? Dim{-1, "B"} : Dim{size, label};
  }
};

using Given = std::vector<std::pair<std::string_view, py::object>>;

Batch batch_of(const Given& arguments) {
  if (arguments.empty()) return {1, "", "B=1"};
  const auto& [name, value] = arguments.front();
  const py::array array = float_array(value, name);
  const py::ssize_t B = array.ndim() > 0 ? array.shape(0) : 1;
  return {B, name, "B=" + std::to_string(B)};
}

// The keyword arguments: the arrays given (None is left out) in argument_order, and smplx's hand
// options. An unknown keyword is a TypeError, as for any Python function.
struct ForwardCall {
  Given arrays;
  body::HandPoseOptions hands;
};

ForwardCall forward_call(const py::kwargs& kwargs) {
  const std::vector<std::string_view> order = argument_order();
  ForwardCall call;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::cast<std::string>(key);
    if (name == "use_pca")
      call.hands.use_pca = py::cast<bool>(value);
    else if (name == "num_pca_comps")
      call.hands.num_pca_comps = py::cast<int>(value);
    else if (name == "flat_hand_mean")
      call.hands.flat_hand_mean = py::cast<bool>(value);
    else if (std::ranges::find(order, name) == order.end())
      throw py::type_error("forward() got an unexpected keyword argument '" + name + "'");
  }
  for (const std::string_view name : order) {
    const py::str key{std::string(name)};
    if (kwargs.contains(key) && !kwargs[key].is_none()) call.arrays.emplace_back(name, kwargs[key]);
  }
  return call;
}

// The array's rows, copied; a (B,0) array without a loop over its B rows (B may be any size).
RowMatrixXf copied_rows(const FloatArray& array) {
  const Eigen::Map<const RowMatrixXf> rows = as_rows(array);
  return rows.cols() == 0 ? RowMatrixXf(rows.rows(), 0) : RowMatrixXf(rows);
}

class PyBody {
 public:
  explicit PyBody(const std::optional<std::filesystem::path>& model)
      : model_(load_body_model(model)), pass_(model_) {}

  // See the docstring in bind_body.
  BodyOutput forward(const py::kwargs& kwargs) {
    const ForwardCall call = forward_call(kwargs);
    const Batch batch = batch_of(call.arrays);
    const py::ssize_t B = batch.size, J = model_.joint_count();
    // 1. The arguments, checked; the pose parts' columns are the model's family's.
    const int shape_components = model_.shape_count() - model_.arrays().expression_count;
    body::PoseArguments arguments;
    std::optional<FloatArray> translation;
    for (const auto& [name, value] : call.arrays) {
      FloatArray array = checked_floats(value, name, {batch.rows(name), columns(name, call)});
      if (name == "betas" && array.shape(1) > shape_components)
        fail("betas", "expected shape (B, K) with K at most " + std::to_string(shape_components) +
                          " (the model's), got " + shape_string(array));
      if (name == "transl")
        translation = std::move(array);
      else
        arguments.emplace(name, copied_rows(array));
    }
    // 2. smplx's full pose and the forward pass, without the GIL (Ctrl-C between blocks).
    const std::string doing = "posing " + std::to_string(B) + " bodies";
    const auto [full, transl] = run_released("Body.forward", doing, [&] {
      return std::pair{body::full_pose(model_, arguments, call.hands),
                       translation ? RowMatrixXf(as_rows(*translation)) : RowMatrixXf::Zero(B, 3)};
    });
    auto [owner, bodies] = own(pose_bodies(full.betas, full.pose, transl, doing));
    // 3. Its buffers as the arrays' memory.
    return {array_over(bodies->vertices.data(), {B, model_.vertex_count(), 3}, owner),
            array_over(bodies->joints.data(), {B, J, 3}, owner)};
  }

  const body::Model& model() const { return model_; }

 private:
  // The columns argument `name` takes: a pose part's (its family's), transl 3, others any.
  Dim columns(std::string_view name, const ForwardCall& call) const {
    if (name == "transl") return {3, ""};
    if (name == "betas") return {-1, "K"};
    for (const body::PosePart& part : body::pose_parts(model_.family(), model_.joint_count()))
      if (part.name == name) return {body::part_columns(part, model_.family(), call.hands), ""};
    return {-1, "n"};  // expression, or an argument of another family: full_pose says which
  }

  // The vertices and joints of the B bodies, written a block of bodies at a time; one block at a
  // time across callers, since the pass keeps scratch (a body's bits do not depend on its block).
  body::BodyBatch pose_bodies(const RowMatrixXf& betas, const RowMatrixXf& pose,
                              const RowMatrixXf& transl, const std::string& doing) {
    const std::int64_t B = pose.rows();
    const int J = model_.joint_count();
    body::BodyBatch out;
    run_released("Body.forward", doing, [&] {
      out.vertices.resize(B, 3 * model_.vertex_count());
      out.joints.resize(B, 3 * J);
    });
    RowMatrixXf transforms;  // of one block
    run_in_blocks("Body.forward", doing, B, kBodiesPerBlock,
                  [&](std::int64_t first, std::int64_t n) {
                    transforms.resize(n, 16 * J);
                    const std::lock_guard lock(mutex_);
                    pass_.run(betas.middleRows(first, n), pose.middleRows(first, n),
                              transl.middleRows(first, n),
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
      .def("forward", &PyBody::forward,
           R"(forward(**kwargs): the forward pass of B bodies, with smplx's keyword arguments
(each may be omitted: zeros); those of the model's family (docs/model-files.md):

betas            (B, K') shape coefficients, K' <= num_betas (SMPL-X: of the shape part)
global_orient    (B, 3) axis-angle radians of the root (joint 0)
body_pose        (B, 3(J-1)) axis-angle radians of joints 1..J-1 (SMPL 69, SMAL 96);
                 SMPL+H and SMPL-X (B, 63): the 21 body joints
left_hand_pose, right_hand_pose   SMPL+H, SMPL-X: (B, num_pca_comps) PCA coefficients with
                 use_pca, else (B, 45) axis-angle radians
hand_pose        MANO: as a hand above
jaw_pose, leye_pose, reye_pose    SMPL-X: (B, 3)
expression       SMPL-X: (B, E') expression coefficients, E' <= the model's (100 or 10)
transl           (B, 3) metres
use_pca=True, num_pca_comps=6, flat_hand_mean=False   smplx's hand options and defaults:
                 flat_hand_mean False adds the model's hands_mean to the hand poses
Any float dtype, C or Fortran order, or anything with __array__ (torch CPU tensors). B comes
from the first array given (1 if none). Returns BodyOutput: vertices (B, V, 3) and joints
(B, J, 3), float32 metres. Wrong shapes and non-finite values raise smplsynth.Error (a
ValueError) naming the argument; an unknown keyword is a TypeError.)")
      .def_property_readonly(
          "faces", [](const PyBody& b) { return faces_of(b.model()); },
          "(F, 3) int32, 0-based vertex indices, counter-clockwise seen from outside")
      .def_property_readonly(
          "parents", [](const PyBody& b) { return parents_of(b.model()); },
          "(J,) int64: each joint's parent, -1 for the root")
      .def_property_readonly(
          "joint_names", [](const PyBody& b) { return b.model().arrays().joint_names; },
          "J names, the model's order")
      .def_property_readonly(
          "num_betas",
          [](const PyBody& b) {
            return b.model().shape_count() - b.model().arrays().expression_count;
          },
          "K - E: the most shape coefficients (betas) the model uses")
      .def_property_readonly(
          "num_expression_coeffs",
          [](const PyBody& b) { return b.model().arrays().expression_count; },
          "E: the model's expression coefficients (SMPL-X: 100, or 10 in v1.0; else 0)")
      .def_property_readonly(
          "family",
          [](const PyBody& b) -> std::optional<std::string> {
            const auto family = b.model().family();
            if (!family) return std::nullopt;
            return std::string(body::to_string(*family));
          },
          "'smpl', 'smplh', 'smplx', 'mano' or 'smal': the model's kinematic tree; None: custom")
      .def_property_readonly(
          "vertex_count", [](const PyBody& b) { return b.model().vertex_count(); }, "V")
      .def_property_readonly(
          "source", [](const PyBody& b) { return b.model().source(); }, "the model file");
}

}  // namespace smplsynth::python
