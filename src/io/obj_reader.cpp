// Wavefront OBJ: `v X Y Z` lines (anything after Z, a W or a colour, is ignored) and `f` lines of
// corners `I`, `I/T`, `I/T/N` or `I//N`, I 1-based or, negative, counting back from the last
// vertex above the line. Every other statement (vt, vn, o, g, s, l, usemtl, mtllib, ...) is
// skipped: texture coordinates and normals are not kept, and no material file is ever opened.
#include <limits>

#include "mesh_reader.hpp"
#include "smplsynth/core/printable.hpp"

namespace smplsynth::io::detail {
namespace {

void read_vertex(TextLines& lines, MeshArrays& mesh) {
  const auto words = lines.words();
  if (words.size() < 4)
    lines.fail_here("'" + printable(lines.line()) + "': expected v X Y Z (three numbers)");
  if (mesh.vertex_count() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    lines.fail_here("more vertices than 32-bit face indices can name");
  mesh.add_vertex(lines.coordinate(words[1]), lines.coordinate(words[2]),
                  lines.coordinate(words[3]));
}

// The 0-based vertex a corner names; `face` counts the file's faces from 0.
std::int32_t corner_vertex(const TextLines& lines, std::string_view corner, std::size_t face,
                           std::size_t vertices_above) {
  const std::string_view index_word = corner.substr(0, corner.find('/'));
  const std::int64_t index = lines.integer(index_word, "face " + std::to_string(face) + " corner");
  const auto above = static_cast<std::int64_t>(vertices_above);
  if (index >= 1 && index <= above) return static_cast<std::int32_t>(index - 1);
  if (index <= -1 && index >= -above) return static_cast<std::int32_t>(above + index);
  lines.fail_here("face " + std::to_string(face) + " names vertex " + std::to_string(index) +
                  "; expected 1 to " + std::to_string(above) + " (or -1 to -" +
                  std::to_string(above) + ", counting back), the " + std::to_string(above) +
                  " vertices above this line");
}

void read_face(const TextLines& lines, std::size_t face, MeshArrays& mesh,
               std::vector<std::int32_t>& corners) {
  const auto words = lines.words().subspan(1);
  if (words.size() < 3)
    lines.fail_here("face " + std::to_string(face) + " has " + std::to_string(words.size()) +
                    " corners; a face needs at least 3");
  corners.clear();
  for (const std::string_view corner : words)
    corners.push_back(corner_vertex(lines, corner, face, mesh.vertex_count()));
  mesh.add_polygon(corners);
}

}  // namespace

MeshArrays read_obj(std::string_view text, const std::string& where) {
  MeshArrays mesh;
  TextLines lines(text, where, /*hash_comments=*/true);
  std::vector<std::int32_t> corners;
  std::size_t faces = 0;
  while (lines.next()) {
    const auto words = lines.words();
    if (words.empty()) continue;
    if (words[0] == "v") read_vertex(lines, mesh);
    if (words[0] == "f") read_face(lines, faces++, mesh, corners);
  }
  lines.check_finite();
  return mesh;
}

}  // namespace smplsynth::io::detail
