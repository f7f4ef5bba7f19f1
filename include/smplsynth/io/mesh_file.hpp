// Triangle meshes in OBJ, PLY and OFF files, read and written through OpenMesh.
//
// The arrays pass through unchanged: vertices keep the file's order and count, and faces keep
// theirs (OpenMesh's own mesh types would split non-manifold faces off onto copied vertices, which
// would break the vertex correspondence that pose transfer relies on). Only positions and faces
// are kept; normals, colours and texture coordinates are dropped.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>

namespace smplsynth::io {

// Symbols: V vertices, F faces.
struct TriangleMesh {
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> vertices;  // V×3, metres
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor> faces;  // F×3, 0-based indices
};

enum class MeshFormat { kObj, kPly, kOff };
std::string_view to_string(MeshFormat format);  // "obj", "ply", "off"

// From the file name's extension (case-insensitive); nullopt for any other.
std::optional<MeshFormat> mesh_format_of(const std::filesystem::path& path);

// Reads an .obj, .ply (ASCII or binary) or .off file. Polygons with more than three corners are
// split into fans (corner 0 with each later pair). Refuses, naming the file: an unknown extension,
// a file OpenMesh cannot parse, no faces, a non-finite vertex coordinate ("vertex 12 has a
// non-finite coordinate"; in text files "mesh.obj:7: non-finite number 'nan'"), a face naming a
// vertex outside [0, V).
TriangleMesh read_mesh(const std::filesystem::path& path);

// Writes an .obj (ASCII, 9 decimal places: a nanometre) or .ply (binary little-endian, exact)
// file. Atomic: the file appears complete or not at all. Faces must name vertices
// in [0, V).
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace smplsynth::io
