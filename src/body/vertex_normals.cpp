#include "smplsynth/body/vertex_normals.hpp"

#include <Eigen/Geometry>

namespace smplsynth::body {

Eigen::MatrixX3d vertex_normals(const Eigen::Ref<const RowMatrixXf>& vertices,
                                const FaceMatrix& faces) {
  Eigen::MatrixX3d normals = Eigen::MatrixX3d::Zero(vertices.rows(), 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = vertices.row(faces(f, 0)).cast<double>();
    const Eigen::Vector3d b = vertices.row(faces(f, 1)).cast<double>();
    const Eigen::Vector3d c = vertices.row(faces(f, 2)).cast<double>();
    const Eigen::RowVector3d weighted = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k)
      normals.row(faces(f, k)) += weighted;
  }
  for (Eigen::Index v = 0; v < normals.rows(); ++v)
    normals.row(v).normalize();
  return normals;
}

}  // namespace smplsynth::body
