// The matrix types every module passes meshes and bases in: row-major, so that row v of a V×3
// matrix is vertex v's (x, y, z), the layout of the model files, HDF5 datasets and NumPy arrays.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>

namespace smplsynth {

// Every row-major matrix alias of smplsynth is one of these, or a name for one of them.
template <class Scalar>
using RowMatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXf = RowMatrixX<float>;
// The float64 arrays of the reference forward pass (body/reference_forward.hpp).
using RowMatrixXd = RowMatrixX<double>;
using SparseRowMatrixXf = Eigen::SparseMatrix<float, Eigen::RowMajor, int>;
// F×3 0-based vertex indices, one triangle a row.
using FaceMatrix = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

}  // namespace smplsynth
