#include "remesh.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include "smplsynth/core/error.hpp"

namespace smplsynth::body::synth {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

Eigen::Vector3d to_eigen(const OpenMesh::Vec3d& p) {
  return {p[0], p[1], p[2]};
}
OpenMesh::Vec3d to_openmesh(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}

Mesh to_openmesh(const TriangleMesh& mesh) {
  Mesh out;
  std::vector<Mesh::VertexHandle> handles;
  handles.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& p : mesh.vertices)
    handles.push_back(out.add_vertex(to_openmesh(p)));
  for (const auto& f : mesh.faces)
    if (!out.add_face(handles[f[0]], handles[f[1]], handles[f[2]]).is_valid())
      fail("body synthesis", "isosurface is not 2-manifold");
  return out;
}

TriangleMesh from_openmesh(const Mesh& mesh) {
  TriangleMesh out;
  for (const auto v : mesh.vertices())
    out.vertices.push_back(to_eigen(mesh.point(v)));
  for (const auto f : mesh.faces()) {
    std::array<int, 3> face{};
    int i = 0;
    for (const auto v : mesh.fv_range(f))
      face[i++] = v.idx();
    out.faces.push_back(face);
  }
  return out;
}

void decimate(Mesh& mesh, int vertex_count) {
  using Decimater = OpenMesh::Decimater::DecimaterT<Mesh>;
  Decimater decimater(mesh);
  OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle flipping;
  decimater.add(quadric);
  decimater.add(flipping);
  decimater.module(quadric).unset_max_err();
  decimater.module(flipping).set_max_normal_deviation(60.0);
  decimater.initialize();
  decimater.decimate_to(static_cast<std::size_t>(vertex_count));
  mesh.garbage_collection();
  if (static_cast<int>(mesh.n_vertices()) != vertex_count)
    fail("body synthesis", "decimation stopped at " + std::to_string(mesh.n_vertices()) +
                               " vertices, expected " + std::to_string(vertex_count));
}

// One round of tangential smoothing: each vertex moves halfway to the centroid of its
// neighbours within its tangent plane, then back onto the surface.
void relax(Mesh& mesh, const std::function<double(const Eigen::Vector3d&)>& distance) {
  mesh.update_normals();
  std::vector<Eigen::Vector3d> moved(mesh.n_vertices());
  for (const auto v : mesh.vertices()) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto u : mesh.vv_range(v)) {
      centroid += to_eigen(mesh.point(u));
      ++n;
    }
    const Eigen::Vector3d p = to_eigen(mesh.point(v));
    const Eigen::Vector3d normal = to_eigen(mesh.normal(v)).normalized();
    Eigen::Vector3d step = centroid / n - p;
    step -= normal * normal.dot(step);
    moved[v.idx()] = p + 0.5 * step;
  }
#pragma omp parallel for schedule(static)
  for (int i = 0; i < static_cast<int>(moved.size()); ++i)
    moved[i] = project_to_surface(distance, moved[i]);
  for (const auto v : mesh.vertices())
    mesh.set_point(v, to_openmesh(moved[v.idx()]));
}

}  // namespace

Eigen::Vector3d project_to_surface(const std::function<double(const Eigen::Vector3d&)>& distance,
                                   Eigen::Vector3d x) {
  constexpr double kH = 1e-5;
  for (int iteration = 0; iteration < 8; ++iteration) {
    const double d = distance(x);
    if (std::abs(d) < 1e-9) break;
    Eigen::Vector3d gradient;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = kH;
      gradient[a] = (distance(x + e) - distance(x - e)) / (2 * kH);
    }
    x -= d * gradient / gradient.squaredNorm();
  }
  return x;
}

TriangleMesh remesh_to_vertex_count(const TriangleMesh& mesh, int vertex_count,
                                    const std::function<double(const Eigen::Vector3d&)>& distance,
                                    int relax_steps) {
  Mesh work = to_openmesh(mesh);
  work.request_face_normals();
  work.request_vertex_normals();
  work.update_face_normals();
  decimate(work, vertex_count);
  for (int step = 0; step < relax_steps; ++step)
    relax(work, distance);
  return from_openmesh(work);
}

}  // namespace smplsynth::body::synth
