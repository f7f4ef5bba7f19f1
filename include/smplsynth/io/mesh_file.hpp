// Triangle meshes in OBJ, PLY and OFF files: read by checked readers of our own
// (src/io/*_reader.cpp), written through OpenMesh.
//
// The arrays pass through unchanged: vertices keep the file's order and count, and faces keep
// theirs, collapsed ones too (OpenMesh's own mesh types would split non-manifold faces off onto
// copied vertices, which would break the vertex correspondence that pose transfer relies on).
// Only positions and faces are kept; normals, colours and texture coordinates are dropped.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

#include "smplsynth/core/named_values.hpp"

namespace smplsynth::io {

// Symbols: V vertices, F faces.
struct TriangleMesh {
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> vertices;  // V×3, metres
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor> faces;  // F×3, 0-based indices
};

enum class MeshFormat { kObj, kPly, kOff };
inline constexpr std::array<NamedValue<MeshFormat>, 3> kMeshFormatNames{
    {{MeshFormat::kObj, "obj"}, {MeshFormat::kPly, "ply"}, {MeshFormat::kOff, "off"}}};
inline std::string_view to_string(MeshFormat format) {
  return name_of(kMeshFormatNames, format);
}

// From the file name's extension (case-insensitive); nullopt for any other.
std::optional<MeshFormat> mesh_format_of(const std::filesystem::path& path);

// Reads an .obj, .ply (ascii, binary_little_endian or binary_big_endian) or ASCII .off file.
// Polygons with more than three corners are split into fans (corner 0 with each later pair).
// Only the file itself is read: never an OBJ's `mtllib`, and never a FIFO or a device (refused as
// "not a regular file"); memory stays bounded by the file's size (a 12-byte triangle at most for
// each byte or two of it), whatever its counts say. Refuses, naming the file, the line (the byte
// in binary PLY) and what was expected: an unknown extension, a malformed line or header, a count
// the file cannot hold, a face of fewer than 3 corners or with an index missing or outside the
// vertices, fewer vertices or faces than an OFF or PLY header promises, no faces, a non-finite
// vertex coordinate, with the count ("vertex 12 has a non-finite coordinate (3 of 6890 vertices
// have ...)"; in text files "mesh.obj:7: non-finite number 'nan' ... (3 non-finite numbers in
// the file)"). Vertices and faces are numbered from 0 in messages, as in the arrays.
TriangleMesh read_mesh(const std::filesystem::path& path);

// Writes an .obj (ASCII, 9 decimal places: a nanometre) or .ply (binary little-endian, exact)
// file. Atomic: the file appears complete or not at all. Faces must name vertices
// in [0, V).
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh);

// The bytes write_mesh() puts in a file of `format` (kObj or kPly), for callers that write many
// files their own way (a dataset's tree of meshes, synced once at the end). A PLY file is
//   ply / format binary_little_endian 1.0 / element vertex V / property float x, y, z (one line
//   each) / element face F / property list uchar int vertex_indices / end_header
// then V·12 bytes of float32 positions and F·13 bytes (a count byte 3, three int32 indices).
// Error naming `where` as write_mesh() does.
std::string mesh_file_bytes(const TriangleMesh& mesh, MeshFormat format, std::string_view where);

// What export_mesh() writes besides positions and faces; each array may be empty (not written).
struct VertexAttributes {
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> normals;  // V×3, unit
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> colours;  // V×3 RGB
};

// The formats a mesh is exported in, by extension: .obj, .ply, .off and .stl by export_mesh();
// .gltf and .glb, a skinned and animated body, by write_gltf() (io/gltf_file.hpp).
enum class ExportFormat { kObj, kPly, kOff, kStl, kGltf, kGlb };
inline constexpr std::array<NamedValue<ExportFormat>, 6> kExportFormatNames{
    {{ExportFormat::kObj, "obj"},
     {ExportFormat::kPly, "ply"},
     {ExportFormat::kOff, "off"},
     {ExportFormat::kStl, "stl"},
     {ExportFormat::kGltf, "gltf"},
     {ExportFormat::kGlb, "glb"}}};
inline bool is_gltf(ExportFormat format) {
  return format == ExportFormat::kGltf || format == ExportFormat::kGlb;
}
inline std::string_view to_string(ExportFormat format) {
  return name_of(kExportFormatNames, format);
}
// The format a file name's extension names (any case), or nullopt.
std::optional<ExportFormat> export_format_of(const std::filesystem::path& path);

// Writes `mesh` with OpenMesh as write_mesh() does, with vertex normals and colours where given
// (OpenMesh's messages never reach the terminal: a failing writer's go into the Error):
//   .obj  ASCII, 9 decimals; normals as `vn` lines; no vertex colours (OBJ has none)
//   .ply  binary little-endian; normals nx ny nz (float32), colours red green blue (uchar)
//   .off  ASCII (NOFF / COFF / CNOFF); colours as integers 0..255
//   .stl  binary; one flat normal per face from its corners (STL has no vertex attributes),
//         so `attributes` must be empty
// Atomic. Throws Error naming the file for another extension (.gltf and .glb included), attribute
// arrays that are not V×3, colours for .obj or .stl, normals for .stl, and a failing writer.
void export_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                 const VertexAttributes& attributes);

}  // namespace smplsynth::io
