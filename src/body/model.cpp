#include "smplsynth/body/model.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "model_data.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/io/ndarray.hpp"

namespace smplsynth::body {
namespace {

constexpr double kWeightSumTolerance = 1e-3;

class Validator {
 public:
  explicit Validator(const std::string& source) : source_(source) {}

  [[noreturn]] void error(std::string_view key, const std::string& message) const {
    fail(join_context(source_, key), message);
  }
  void expect_shape(std::string_view key, std::vector<std::int64_t> got,
                    std::vector<std::int64_t> expected) const {
    if (got != expected)
      error(key, "expected " + io::shape_string(expected) + ", got " + io::shape_string(got));
  }
  template <class Values>
  void expect_finite(std::string_view key, const Values& values) const {
    for (Eigen::Index i = 0; i < values.size(); ++i)
      if (!std::isfinite(values.data()[i]))
        error(key, "contains NaN or infinity (element " + std::to_string(i) + ")");
  }

 private:
  const std::string& source_;
};

// Each hand's PCA components (45,45) and mean (45,), or none; named by the SMPL-X file's keys.
void validate_hands(const ModelArrays& a, const Validator& check) {
  constexpr std::int64_t n = kHandPoseSize;
  for (const auto& [key, components] : {std::pair{"hands_componentsl", &a.hands_components_left},
                                        std::pair{"hands_componentsr", &a.hands_components_right}})
    if (components->size() != 0) {
      check.expect_shape(key, {components->rows(), components->cols()}, {n, n});
      check.expect_finite(key, *components);
    }
  for (const auto& [key, mean] : {std::pair{"hands_meanl", &a.hands_mean_left},
                                  std::pair{"hands_meanr", &a.hands_mean_right}})
    if (mean->size() != 0) {
      check.expect_shape(key, {mean->size()}, {n});
      check.expect_finite(key, *mean);
    }
}

void validate(const ModelArrays& a, const std::string& source) {
  const Validator check(source);
  const std::int64_t V = a.v_template.rows();
  const std::int64_t J = static_cast<std::int64_t>(a.parents.size());
  if (V == 0 || a.v_template.cols() != 3)
    check.error("v_template",
                "expected (V,3) with V > 0, got " +
                    io::shape_string(std::vector{V, std::int64_t(a.v_template.cols())}));
  if (J == 0) check.error("kintree_table", "expected at least one joint");
  if (a.shapedirs.rows() != 3 * V)
    check.error("shapedirs", "expected (" + std::to_string(V) + ",3,K), got " +
                                 std::to_string(a.shapedirs.rows()) + " rows for 3V");
  if (a.posedirs.cols() != 0)
    check.expect_shape("posedirs", {a.posedirs.rows() / 3, 3, a.posedirs.cols()},
                       {V, 3, 9 * (J - 1)});
  if (a.posedirs.cols() != 0 && a.posedirs.rows() != 3 * V)
    check.error("posedirs", "expected 3V = " + std::to_string(3 * V) + " rows");
  check.expect_shape("J_regressor", {a.j_regressor.rows(), a.j_regressor.cols()}, {J, V});
  check.expect_shape("weights", {a.weights.rows(), a.weights.cols()}, {V, J});
  if (static_cast<std::int64_t>(a.joint_names.size()) != J)
    check.error("joint_names", "expected " + std::to_string(J) + " names, got " +
                                   std::to_string(a.joint_names.size()));

  if (a.expression_count < 0 || a.expression_count > a.shapedirs.cols())
    check.error("shapedirs", "expected at least " + std::to_string(a.expression_count) +
                                 " columns (the expression components), got " +
                                 std::to_string(a.shapedirs.cols()));
  validate_hands(a, check);

  check.expect_finite("v_template", a.v_template);
  check.expect_finite("shapedirs", a.shapedirs);
  check.expect_finite("posedirs", a.posedirs);
  for (const auto& [key, sparse] :
       {std::pair{"J_regressor", &a.j_regressor}, std::pair{"weights", &a.weights}}) {
    for (Eigen::Index i = 0; i < sparse->nonZeros(); ++i)
      if (!std::isfinite(sparse->valuePtr()[i])) check.error(key, "contains NaN or infinity");
  }

  for (Eigen::Index v = 0; v < a.weights.outerSize(); ++v) {
    double sum = 0.0;
    for (SparseRowMatrixXf::InnerIterator it(a.weights, v); it; ++it)
      sum += it.value();
    if (std::abs(sum - 1.0) > kWeightSumTolerance)
      check.error("weights", "row " + std::to_string(v) + " sums to " + std::to_string(sum) +
                                 ", expected 1 (skinning weights are a partition of unity)");
  }

  if (a.parents[0] != -1)
    check.error("kintree_table", "joint 0 must be the root (parent -1 or 4294967295), got parent " +
                                     std::to_string(a.parents[0]));
  for (std::int64_t j = 1; j < J; ++j)
    if (a.parents[j] < 0 || a.parents[j] >= j)
      check.error("kintree_table",
                  "parent of joint " + std::to_string(j) + " is " + std::to_string(a.parents[j]) +
                      ", expected a joint before it (0.." + std::to_string(j - 1) + ")");

  // A model is a surface: every writer, renderer and metric of a mesh needs its triangles.
  if (a.faces.rows() == 0) check.error("f", "expected at least one face (F,3), got (0,3)");
  for (Eigen::Index i = 0; i < a.faces.size(); ++i)
    if (a.faces.data()[i] < 0 || a.faces.data()[i] >= V)
      check.error("f", "face " + std::to_string(i / 3) + " uses vertex " +
                           std::to_string(a.faces.data()[i]) + ", expected 0.." +
                           std::to_string(V - 1));
}

std::shared_ptr<detail::ModelData> prepare(ModelArrays arrays, std::string source) {
  auto data = std::make_shared<detail::ModelData>();
  const auto V = arrays.v_template.rows();

  // 1. The blend bases and the template in the kernels' padded layout.
  data->has_pose_blend = arrays.posedirs.cols() != 0 && !arrays.posedirs.isZero(0.0f);
  data->shape_basis = detail::BlendBasis(arrays.shapedirs);
  if (data->has_pose_blend) data->pose_basis = detail::BlendBasis(arrays.posedirs);
  data->template_flat.resize(data->shape_basis.padded_length());
  std::copy_n(arrays.v_template.data(), 3 * V, data->template_flat.data());

  // 2. Skinning weights in the kernel's layouts.
  arrays.weights.makeCompressed();
  arrays.j_regressor.makeCompressed();
  data->skinning = detail::SkinningWeights(arrays.weights);

  data->arrays = std::move(arrays);
  data->source = std::move(source);
  return data;
}

}  // namespace

Model::Model(ModelArrays arrays, std::string source) {
  validate(arrays, source);
  data_ = prepare(std::move(arrays), std::move(source));
}

const ModelArrays& Model::arrays() const {
  return data_->arrays;
}
const std::string& Model::source() const {
  return data_->source;
}
int Model::vertex_count() const {
  return static_cast<int>(data_->arrays.v_template.rows());
}
int Model::face_count() const {
  return static_cast<int>(data_->arrays.faces.rows());
}
int Model::joint_count() const {
  return static_cast<int>(data_->arrays.parents.size());
}
int Model::shape_count() const {
  return static_cast<int>(data_->arrays.shapedirs.cols());
}
std::optional<ModelFamily> Model::family() const {
  return family_of_tree(data_->arrays.parents);
}
bool Model::has_pose_blend() const {
  return data_->has_pose_blend;
}

}  // namespace smplsynth::body
