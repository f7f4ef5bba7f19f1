#include "smplsynth/io/mesh_file.hpp"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/exporter/BaseExporter.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cctype>
#include <functional>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mesh_reader.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/suggest.hpp"
#include "smplsynth/io/file.hpp"

namespace smplsynth::io {
namespace {

using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;
using StatusInfo = OpenMesh::Attributes::StatusInfo;

// Shows a TriangleMesh to OpenMesh's writers: positions and triangles, and the vertex normals
// and colours of `attributes` where it has them.
class ArrayExporter : public OpenMesh::IO::BaseExporter {
 public:
  ArrayExporter(const TriangleMesh& mesh, const VertexAttributes& attributes)
      : mesh_(mesh), attributes_(attributes) {}

  OpenMesh::Vec3f point(VertexHandle vh) const override {
    return OpenMesh::Vec3f(mesh_.vertices(vh.idx(), 0), mesh_.vertices(vh.idx(), 1),
                           mesh_.vertices(vh.idx(), 2));
  }
  OpenMesh::Vec3d pointd(VertexHandle vh) const override { return OpenMesh::Vec3d(point(vh)); }
  bool is_point_double() const override { return false; }
  unsigned int get_vhandles(FaceHandle fh, std::vector<VertexHandle>& corners) const override {
    corners.clear();
    for (int c = 0; c < 3; ++c)
      corners.emplace_back(mesh_.faces(fh.idx(), c));
    return 3;
  }
  std::size_t n_vertices() const override {
    return static_cast<std::size_t>(mesh_.vertices.rows());
  }
  std::size_t n_faces() const override { return static_cast<std::size_t>(mesh_.faces.rows()); }
  std::size_t n_edges() const override { return 0; }
  bool is_triangle_mesh() const override { return true; }
  // The PLY writer looks for custom properties through the kernel: offer an empty one.
  const OpenMesh::BaseKernel* kernel() override { return &no_properties_; }

  bool has_vertex_normals() const override { return attributes_.normals.rows() > 0; }
  bool has_vertex_colors() const override { return attributes_.colours.rows() > 0; }
  OpenMesh::Vec3f normal(VertexHandle vh) const override {
    if (!has_vertex_normals()) return {0, 0, 0};
    const auto row = attributes_.normals.row(vh.idx());
    return {row(0), row(1), row(2)};
  }
  OpenMesh::Vec3d normald(VertexHandle vh) const override { return OpenMesh::Vec3d(normal(vh)); }
  bool is_normal_double() const override { return false; }
  OpenMesh::Vec3uc color(VertexHandle vh) const override {
    if (!has_vertex_colors()) return {0, 0, 0};
    const auto row = attributes_.colours.row(vh.idx());
    return {row(0), row(1), row(2)};
  }
  OpenMesh::Vec4uc colorA(VertexHandle vh) const override {
    const OpenMesh::Vec3uc c = color(vh);
    return {c[0], c[1], c[2], 255};
  }
  OpenMesh::Vec3ui colori(VertexHandle vh) const override { return OpenMesh::Vec3ui(color(vh)); }
  OpenMesh::Vec4ui colorAi(VertexHandle vh) const override { return OpenMesh::Vec4ui(colorA(vh)); }
  OpenMesh::Vec3f colorf(VertexHandle vh) const override {
    return OpenMesh::Vec3f(color(vh)) / 255.0f;
  }
  OpenMesh::Vec4f colorAf(VertexHandle vh) const override {
    return OpenMesh::Vec4f(colorA(vh)) / 255.0f;
  }
  // The flat normal of a face, from its corners (the STL writer asks for it).
  OpenMesh::Vec3f normal(FaceHandle fh) const override {
    const OpenMesh::Vec3f a = point(VertexHandle(mesh_.faces(fh.idx(), 0)));
    const OpenMesh::Vec3f b = point(VertexHandle(mesh_.faces(fh.idx(), 1)));
    const OpenMesh::Vec3f c = point(VertexHandle(mesh_.faces(fh.idx(), 2)));
    const OpenMesh::Vec3f n = OpenMesh::cross(b - a, c - a);
    const float length = n.norm();
    return length > 0 ? n / length : OpenMesh::Vec3f(0, 0, 0);
  }
  OpenMesh::Vec3d normald(FaceHandle fh) const override { return OpenMesh::Vec3d(normal(fh)); }
  OpenMesh::Vec2f texcoord(VertexHandle) const override { return {0, 0}; }
  OpenMesh::Vec2f texcoord(HalfedgeHandle) const override { return {0, 0}; }
  StatusInfo status(VertexHandle) const override { return {}; }
  HalfedgeHandle getHeh(FaceHandle, VertexHandle) const override { return HalfedgeHandle(); }
  unsigned int get_face_texcoords(std::vector<OpenMesh::Vec2f>&) const override { return 0; }
  OpenMesh::Vec3uc color(FaceHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4uc colorA(FaceHandle) const override { return {0, 0, 0, 0}; }
  OpenMesh::Vec3ui colori(FaceHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4ui colorAi(FaceHandle) const override { return {0, 0, 0, 0}; }
  OpenMesh::Vec3f colorf(FaceHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4f colorAf(FaceHandle) const override { return {0, 0, 0, 0}; }
  StatusInfo status(FaceHandle) const override { return {}; }
  OpenMesh::Vec3uc color(OpenMesh::EdgeHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4uc colorA(OpenMesh::EdgeHandle) const override { return {0, 0, 0, 0}; }
  OpenMesh::Vec3ui colori(OpenMesh::EdgeHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4ui colorAi(OpenMesh::EdgeHandle) const override { return {0, 0, 0, 0}; }
  OpenMesh::Vec3f colorf(OpenMesh::EdgeHandle) const override { return {0, 0, 0}; }
  OpenMesh::Vec4f colorAf(OpenMesh::EdgeHandle) const override { return {0, 0, 0, 0}; }
  StatusInfo status(OpenMesh::EdgeHandle) const override { return {}; }
  int get_halfedge_id(VertexHandle) override { return -1; }
  int get_halfedge_id(FaceHandle) override { return -1; }
  int get_next_halfedge_id(HalfedgeHandle) override { return -1; }
  int get_to_vertex_id(HalfedgeHandle) override { return -1; }
  int get_face_id(HalfedgeHandle) override { return -1; }
  StatusInfo status(HalfedgeHandle) const override { return {}; }

 private:
  const TriangleMesh& mesh_;
  const VertexAttributes& attributes_;
  OpenMesh::BaseKernel no_properties_;
};

void check_faces(const TriangleMesh& mesh, std::string_view where) {
  const auto V = mesh.vertices.rows();
  for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (mesh.faces(f, c) < 0 || mesh.faces(f, c) >= V)
        fail(where, "face " + std::to_string(f) + " names vertex " +
                        std::to_string(mesh.faces(f, c)) + ", expected [0, " + std::to_string(V) +
                        ")");
}

// ".obj" for "Mesh.OBJ"; empty without an extension.
std::string lower_case_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

MeshFormat format_or_fail(const std::filesystem::path& path, bool writing) {
  const auto format = mesh_format_of(path);
  if (!format || (writing && *format == MeshFormat::kOff)) {
    static const std::vector<std::string> kWritten{".obj", ".ply"}, kRead{".obj", ".ply", ".off"};
    fail(path.string(),
         unknown_name("mesh extension", lower_case_extension(path), writing ? kWritten : kRead));
  }
  return *format;
}

}  // namespace

std::optional<MeshFormat> mesh_format_of(const std::filesystem::path& path) {
  const std::string extension = lower_case_extension(path);
  if (extension == ".obj") return MeshFormat::kObj;
  if (extension == ".ply") return MeshFormat::kPly;
  if (extension == ".off") return MeshFormat::kOff;
  return std::nullopt;
}

TriangleMesh read_mesh(const std::filesystem::path& path) {
  const std::string where = path.string();
  const MeshFormat format = format_or_fail(path, false);
  // read_file_bytes refuses anything but a regular file: a FIFO or a device would never end.
  const std::vector<std::byte> raw = read_file_bytes(path);
  const std::string_view bytes(reinterpret_cast<const char*>(raw.data()), raw.size());
  const detail::MeshArrays arrays = format == MeshFormat::kObj   ? detail::read_obj(bytes, where)
                                    : format == MeshFormat::kOff ? detail::read_off(bytes, where)
                                                                 : detail::read_ply(bytes, where);

  // The readers checked each face's indices; what is left: faces exist, coordinates are finite
  // (binary PLY stores NaN and infinity as such).
  const auto V = static_cast<Eigen::Index>(arrays.vertex_count());
  const auto F = static_cast<Eigen::Index>(arrays.triangles.size() / 3);
  if (F == 0)
    fail(where, "no faces (" + std::to_string(V) + " vertices); expected a triangle mesh");
  TriangleMesh mesh;
  mesh.vertices = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      arrays.points.data(), V, 3);
  mesh.faces = Eigen::Map<const Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      arrays.triangles.data(), F, 3);
  Eigen::Index non_finite = 0;
  for (Eigen::Index v = 0; v < V; ++v)
    non_finite += !mesh.vertices.row(v).allFinite();
  for (Eigen::Index v = 0; v < V && non_finite > 0; ++v)
    if (!mesh.vertices.row(v).allFinite())
      fail(where, "vertex " + std::to_string(v) + " has a non-finite coordinate (" +
                      std::to_string(non_finite) + " of " + std::to_string(V) +
                      " vertices have; NaN or infinity is an error)");
  return mesh;
}

namespace {

// OpenMesh's writers speak on its streams omlog(), omout() and omerr(), which OpenMesh sends to
// clog, cout and cerr as unprefixed lines. For the life of the process the three streams write
// into buffers of ours instead: what omout and omerr say is kept for the error message when a
// writer fails, and dropped when it succeeds; the log (it only announces each file: "[OBJWriter]
// : write file") is dropped. The streams' own buffers are swapped, not their targets: OpenMesh's
// disconnect() leaks the target it removes.
class OpenMeshMessages : public std::streambuf {
 public:
  explicit OpenMeshMessages(bool keep) : keep_(keep) {}
  std::string take() {
    const std::lock_guard lock(mutex_);
    return std::exchange(text_, {});
  }

 protected:
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      const char said = traits_type::to_char_type(c);
      xsputn(&said, 1);
    }
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* said, std::streamsize count) override {
    const std::lock_guard lock(mutex_);  // omout and omerr may deliver at once
    if (keep_ && text_.size() < kKept)
      text_.append(said, static_cast<std::size_t>(std::min<std::streamsize>(
                             count, static_cast<std::streamsize>(kKept - text_.size()))));
    return count;
  }

 private:
  static constexpr std::size_t kKept = 4096;  // enough for an error message; never grows past
  bool keep_;
  std::mutex mutex_;
  std::string text_;
};

// Made after OpenMesh's streams (its constructor is their first use), so destroyed before them:
// their own buffers are back in place when they go.
class OpenMeshRouting {
 public:
  OpenMeshRouting()
      : log_(omlog().rdbuf(&dropped_)),
        out_(omout().rdbuf(&messages_)),
        err_(omerr().rdbuf(&messages_)) {}
  ~OpenMeshRouting() {
    omlog().rdbuf(log_);
    omout().rdbuf(out_);
    omerr().rdbuf(err_);
  }
  OpenMeshRouting(const OpenMeshRouting&) = delete;
  OpenMeshRouting& operator=(const OpenMeshRouting&) = delete;
  OpenMeshMessages& messages() { return messages_; }

 private:
  OpenMeshMessages messages_{true};
  OpenMeshMessages dropped_{false};
  std::streambuf* log_;
  std::streambuf* out_;
  std::streambuf* err_;
};

OpenMeshMessages& openmesh_messages() {
  static OpenMeshRouting routing;
  return routing.messages();
}

// At start-up, so that OpenMesh is quiet from the first message (its decimater speaks too).
[[maybe_unused]] const bool kOpenMeshRouted = (openmesh_messages(), true);

// Runs `write` with OpenMesh's messages captured; returns its result and what OpenMesh said, on
// one line. One writer at a time, so that messages are not mixed.
std::pair<bool, std::string> with_openmesh_messages(const std::function<bool()>& write) {
  static std::mutex one_writer;
  const std::lock_guard lock(one_writer);
  OpenMeshMessages& messages = openmesh_messages();
  messages.take();  // whatever OpenMesh said before, outside a writer
  const bool ok = write();
  omout().flush();  // a message without its '\n' waits in OpenMesh's buffer
  omerr().flush();
  std::string said = messages.take();
  std::replace(said.begin(), said.end(), '\n', ' ');
  while (!said.empty() && said.back() == ' ')
    said.pop_back();
  return {ok, said};
}

// The mesh formatted by OpenMesh's writer `format_name` into memory; Error naming `where`.
std::string openmesh_bytes(const TriangleMesh& mesh, const VertexAttributes& attributes,
                           OpenMesh::IO::Options options, std::string_view format_name,
                           const std::string& where) {
  if (mesh.vertices.cols() != 3)
    fail(where, "vertices: expected V×3, got " + std::to_string(mesh.vertices.cols()) + " columns");
  check_faces(mesh, where);
  ArrayExporter exporter(mesh, attributes);
  std::ostringstream text(std::ios::binary);
  const auto [formatted, said] = with_openmesh_messages([&] {
    return OpenMesh::IO::IOManager().write(text, std::string(format_name), exporter, options, 9);
  });
  if (!formatted || !text)
    fail(where, "cannot format the mesh (OpenMesh's " + std::string(format_name) +
                    " writer failed" + (said.empty() ? "" : ": " + said) + ")");
  return std::move(text).str();
}

// Formats the mesh into memory, then writes the bytes through the one checked, synced, atomic
// path (io/file.hpp): OpenMesh's own file writer reported success on a full disk and left a
// truncated file.
void write_through_openmesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                            const VertexAttributes& attributes, OpenMesh::IO::Options options,
                            std::string_view format_name) {
  const std::string bytes = openmesh_bytes(mesh, attributes, options, format_name, path.string());
  write_file_atomically(path, std::as_bytes(std::span(bytes)));
}

void check_attribute_rows(const std::string& where, const char* name, Eigen::Index rows,
                          Eigen::Index cols, Eigen::Index V) {
  if (rows != 0 && (rows != V || cols != 3))
    fail(where, std::string(name) + ": expected V×3 = " + std::to_string(V) + "×3, got " +
                    std::to_string(rows) + "×" + std::to_string(cols));
}

}  // namespace

std::string mesh_file_bytes(const TriangleMesh& mesh, MeshFormat format, std::string_view where) {
  SMPLSYNTH_CHECK(format != MeshFormat::kOff);
  OpenMesh::IO::Options options;
  if (format == MeshFormat::kPly)
    options = OpenMesh::IO::Options::Binary | OpenMesh::IO::Options::LSB;
  return openmesh_bytes(mesh, VertexAttributes{}, options, to_string(format), std::string(where));
}

void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh) {
  const std::string bytes = mesh_file_bytes(mesh, format_or_fail(path, true), path.string());
  write_file_atomically(path, std::as_bytes(std::span(bytes)));
}

std::optional<ExportFormat> export_format_of(const std::filesystem::path& path) {
  const std::string extension = lower_case_extension(path);
  if (extension.empty() || extension.front() != '.') return std::nullopt;
  for (const NamedValue<ExportFormat>& format : kExportFormatNames)
    if (std::string_view(extension).substr(1) == format.name) return format.value;
  return std::nullopt;
}

void export_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                 const VertexAttributes& attributes) {
  const std::string where = path.string();
  const auto format = export_format_of(path);
  if (!format || is_gltf(*format)) {
    static const std::vector<std::string> kExported{".obj", ".ply", ".off", ".stl"};
    fail(where, unknown_name("mesh extension", lower_case_extension(path), kExported));
  }
  const Eigen::Index V = mesh.vertices.rows();
  check_attribute_rows(where, "normals", attributes.normals.rows(), attributes.normals.cols(), V);
  check_attribute_rows(where, "colours", attributes.colours.rows(), attributes.colours.cols(), V);
  const bool normals = attributes.normals.rows() > 0, colours = attributes.colours.rows() > 0;
  if (colours && (*format == ExportFormat::kObj || *format == ExportFormat::kStl))
    fail(where, "vertex colours: ." + std::string(to_string(*format)) +
                    " files have none; use .ply or .off");
  if (normals && *format == ExportFormat::kStl)
    fail(where, "vertex normals: .stl files have only face normals");

  using Options = OpenMesh::IO::Options;
  Options options;
  if (*format == ExportFormat::kPly) options = Options::Binary | Options::LSB;
  if (*format == ExportFormat::kStl) options = Options::Binary;  // STL is little-endian anyway
  if (normals) options += Options::VertexNormal;
  if (colours) options += Options::VertexColor;
  write_through_openmesh(path, mesh, attributes, options, to_string(*format));
}

}  // namespace smplsynth::io
