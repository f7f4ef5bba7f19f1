#include "smplsynth/body/reference_forward.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "smplsynth/core/error.hpp"

namespace smplsynth::body {
namespace {

using Matrix4 = std::array<std::array<double, 4>, 4>;
using Matrix3 = std::array<std::array<double, 3>, 3>;

// numpy's rodrigues(): theta = |r| floored at the smallest normal double, the unit axis, then
// R = cos·I + (1 − cos)·r̂r̂ᵀ + sin·[r̂]×, summed left to right.
Matrix3 rodrigues(const double* r) {
  const double theta = std::max(std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]),
                                std::numeric_limits<double>::min());
  const double k[3] = {r[0] / theta, r[1] / theta, r[2] / theta};
  const double c = std::cos(theta), s = std::sin(theta);
  const Matrix3 skew{{{0.0, -k[2], k[1]}, {k[2], 0.0, -k[0]}, {-k[1], k[0], 0.0}}};
  Matrix3 rotation;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      rotation[a][b] = (c * (a == b ? 1.0 : 0.0) + (1.0 - c) * (k[a] * k[b])) + s * skew[a][b];
  return rotation;
}

// x · y for 4×4 matrices, each entry summed over k in order (np.dot).
Matrix4 product(const Matrix4& x, const Matrix4& y) {
  Matrix4 out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      out[r][c] = ((x[r][0] * y[0][c] + x[r][1] * y[1][c]) + x[r][2] * y[2][c]) + x[r][3] * y[3][c];
  return out;
}

// [R | t] with the row (0, 0, 0, 1): the authors' with_zeros(hstack(R, t)).
Matrix4 rigid(const Matrix3& rotation, const double* t) {
  Matrix4 m{};
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b)
      m[a][b] = rotation[a][b];
    m[a][3] = t[a];
  }
  m[3][3] = 1.0;
  return m;
}

void check_sizes(const ReferenceModel& model, std::span<const double> betas,
                 std::span<const double> pose) {
  if (betas.size() > static_cast<std::size_t>(model.shapedirs.cols()))
    fail("betas", "expected at most " + std::to_string(model.shapedirs.cols()) + " values, got " +
                      std::to_string(betas.size()));
  if (pose.size() != 3 * static_cast<std::size_t>(model.joint_count()))
    fail("pose", "expected " + std::to_string(3 * model.joint_count()) + " values, got " +
                     std::to_string(pose.size()));
}

}  // namespace

ReferenceModel reference_model_of(const Model& model) {
  const ModelArrays& a = model.arrays();
  ReferenceModel r;
  r.v_template = a.v_template.cast<double>();
  r.shapedirs = a.shapedirs.cast<double>();
  r.posedirs = a.posedirs.cast<double>();
  const Eigen::SparseMatrix<float, Eigen::ColMajor, int> regressor = a.j_regressor;  // by vertex
  for (int v = 0; v < regressor.outerSize(); ++v)
    for (Eigen::SparseMatrix<float, Eigen::ColMajor, int>::InnerIterator it(regressor, v); it; ++it)
      r.j_regressor.push_back({static_cast<int>(it.row()), v, double(it.value())});
  r.weights = RowMatrixXd(Eigen::MatrixXf(a.weights).cast<double>());
  r.parents = a.parents;
  return r;
}

ReferenceBody reference_forward(const ReferenceModel& model, std::span<const double> betas,
                                std::span<const double> pose) {
  check_sizes(model, betas, pose);
  const Eigen::Index V = model.v_template.rows();
  const int J = model.joint_count();

  // 1. v_shaped = shapedirs.dot(beta) + v_template (each dot summed over k from 0).
  RowMatrixXd shaped(V, 3);
  for (Eigen::Index row = 0; row < 3 * V; ++row) {
    double sum = 0.0;
    for (std::size_t k = 0; k < betas.size(); ++k)
      sum += model.shapedirs(row, k) * betas[k];
    shaped(row / 3, row % 3) = sum + model.v_template(row / 3, row % 3);
  }

  // 2. J = J_regressor.dot(v_shaped), vertex by vertex as scipy's sparse product.
  std::vector<std::array<double, 3>> joints(J, {0.0, 0.0, 0.0});
  for (const ReferenceModel::Weight& w : model.j_regressor)
    for (int c = 0; c < 3; ++c)
      joints[w.row][c] += w.value * shaped(w.col, c);

  // 3–5. Rotations, the pose feature R[1:] − I, then v_posed = v_shaped + posedirs.dot(feature).
  std::vector<Matrix3> rotations(J);
  for (int j = 0; j < J; ++j)
    rotations[j] = rodrigues(&pose[3 * j]);
  RowMatrixXd posed = shaped;
  if (model.posedirs.cols() > 0) {
    std::vector<double> feature;
    for (int j = 1; j < J; ++j)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          feature.push_back(rotations[j][a][b] - (a == b ? 1.0 : 0.0));
    for (Eigen::Index row = 0; row < 3 * V; ++row) {
      double sum = 0.0;
      for (std::size_t p = 0; p < feature.size(); ++p)
        sum += model.posedirs(row, p) * feature[p];
      posed(row / 3, row % 3) = shaped(row / 3, row % 3) + sum;
    }
  }

  // 6. The chain G_j = G_parent · [R_j | J_j − J_parent]; 9. its translations are the posed
  // joints; 7. A_j = G_j − pack(G_j · [J_j; 0]).
  std::vector<Matrix4> chain(J);
  chain[0] = rigid(rotations[0], joints[0].data());
  for (int j = 1; j < J; ++j) {
    const int p = model.parents[j];
    const double offset[3] = {joints[j][0] - joints[p][0], joints[j][1] - joints[p][1],
                              joints[j][2] - joints[p][2]};
    chain[j] = product(chain[p], rigid(rotations[j], offset));
  }
  ReferenceBody body;
  body.joints.resize(J, 3);
  for (int j = 0; j < J; ++j)
    for (int r = 0; r < 3; ++r)
      body.joints(j, r) = chain[j][r][3];
  for (Matrix4& g : chain) {
    const int j = static_cast<int>(&g - chain.data());
    for (int r = 0; r < 4; ++r)
      g[r][3] =
          g[r][3] - (((g[r][0] * joints[j][0] + g[r][1] * joints[j][1]) + g[r][2] * joints[j][2]) +
                     g[r][3] * 0.0);
  }

  // 8. T = tensordot(weights, A), v = T · [v_posed; 1] + trans (trans = 0, as the authors pass).
  RowMatrixXd& vertices = body.vertices;
  vertices.resize(V, 3);
  for (Eigen::Index v = 0; v < V; ++v) {
    Matrix4 blended{};
    for (int j = 0; j < J; ++j) {
      const double w = model.weights(v, j);
      if (w == 0.0) continue;  // adds ±0: skipping it changes no sum, not even a zero's sign
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c)
          blended[r][c] += w * chain[j][r][c];
    }
    const double h[4] = {posed(v, 0), posed(v, 1), posed(v, 2), 1.0};
    for (int r = 0; r < 3; ++r)
      vertices(v, r) = (((blended[r][0] * h[0] + blended[r][1] * h[1]) + blended[r][2] * h[2]) +
                        blended[r][3] * h[3]) +
                       0.0;
  }
  return body;
}

}  // namespace smplsynth::body
