// ASCII OFF: a first line `[ST][C][N]OFF` (the counts may follow on it), a counts line
// `VERTICES FACES [EDGES]`, a line per vertex (X Y Z, then whatever the prefixes add: texture
// coordinates, a colour, a normal — ignored) and a line per face (N, N 0-based vertex indices,
// then an optional colour — ignored). Blank lines and `#` comments may stand anywhere. The line
// structure is kept so that a face line with an index missing is an error, not a read of the
// next line's count. Binary OFF and the 4OFF / nOFF variants are refused.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>

#include "mesh_reader.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/printable.hpp"

namespace smplsynth::io::detail {
namespace {

// The next line with words; false at the end of the file.
bool next_content_line(TextLines& lines) {
  while (lines.next())
    if (!lines.words().empty()) return true;
  return false;
}

bool is_off_keyword(std::string_view word) {
  if (word.starts_with("ST")) word.remove_prefix(2);
  if (word.starts_with('C')) word.remove_prefix(1);
  if (word.starts_with('N')) word.remove_prefix(1);
  return word == "OFF";
}

struct OffCounts {
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t line = 0;  // where the counts stand
};

// A non-negative decimal count of at most `limit`; nullopt otherwise.
std::optional<std::size_t> count_of(const TextLines& lines, std::string_view word,
                                    std::size_t limit) {
  const std::int64_t count = lines.integer(word, "OFF count");
  if (count < 0 || static_cast<std::uint64_t>(count) > limit) return std::nullopt;
  return static_cast<std::size_t>(count);
}

// The counts line: `counts` are its words. Each vertex and each face takes a line of at least
// 2 bytes (the last may lack its '\n'): counts the bytes after the line cannot hold are refused
// before anything is reserved for them. (A file that is merely short of records passes, to be
// refused where it ends, with the record it lacks.)
OffCounts read_counts(const TextLines& lines, std::span<const std::string_view> counts) {
  const std::string shown = "OFF counts line '" + printable(lines.line()) + "': ";
  if (counts.size() != 2 && counts.size() != 3)
    lines.fail_here(shown + "expected VERTICES FACES [EDGES]");
  const std::size_t left = lines.bytes_left();
  const auto vertices = count_of(lines, counts[0], left), faces = count_of(lines, counts[1], left);
  if (!vertices || !faces || 2 * (*vertices + *faces) > left + 1)
    lines.fail_here(shown + "expected VERTICES FACES [EDGES], counts ≥ 0 that the " +
                    std::to_string(left) + " bytes after this line can hold (a line each, " +
                    "of at least 2 bytes)");
  if (*vertices > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    lines.fail_here(shown + "more vertices than 32-bit face indices can name");
  return {*vertices, *faces, lines.line_number()};
}

OffCounts read_header(TextLines& lines, const std::string& where) {
  if (!next_content_line(lines) || !is_off_keyword(lines.words()[0]))
    fail(where,
         "not an OFF file: expected its first line to be OFF (or COFF, NOFF, CNOFF, "
         "STOFF, ...); 4OFF, nOFF and binary OFF are not read");
  const auto header = lines.words().subspan(1);
  if (std::find(header.begin(), header.end(), "BINARY") != header.end())
    lines.fail_here("binary OFF is not read; expected ASCII OFF");
  if (!header.empty()) return read_counts(lines, header);
  if (!next_content_line(lines)) fail(where, "OFF file has no counts line");
  return read_counts(lines, lines.words());
}

// Moves to the line of the `index`-th of `count` `what`s, or fails at the end of the file.
void next_record(TextLines& lines, const OffCounts& counts, std::size_t index, std::size_t count,
                 std::string_view what) {
  if (!next_content_line(lines))
    lines.fail_here("end of file after " + std::to_string(index) + " of the " +
                    std::to_string(count) + " " + std::string(what) + " that the counts (line " +
                    std::to_string(counts.line) + ") promise");
}

void read_face(const TextLines& lines, std::size_t face, std::size_t vertices, MeshArrays& mesh,
               std::vector<std::int32_t>& corners) {
  const auto words = lines.words();
  const std::string name = "face " + std::to_string(face);
  const std::int64_t n = lines.integer(words[0], name + " corner count");
  if (n < 3)
    lines.fail_here(name + " has " + std::to_string(n) + " corners; a face needs at least 3");
  if (static_cast<std::uint64_t>(n) > words.size() - 1)
    lines.fail_here(name + " has " + std::to_string(n) + " corners but its line names " +
                    std::to_string(words.size() - 1) + " vertices: '" + printable(lines.line()) +
                    "'");
  corners.clear();
  for (const std::string_view word : words.subspan(1, static_cast<std::size_t>(n))) {
    const std::int64_t index = lines.integer(word, name + " vertex index");
    if (index < 0 || static_cast<std::uint64_t>(index) >= vertices)
      lines.fail_here(name + " names vertex " + std::to_string(index) + ", expected [0, " +
                      std::to_string(vertices) + ")");
    corners.push_back(static_cast<std::int32_t>(index));
  }
  mesh.add_polygon(corners);
}

}  // namespace

MeshArrays read_off(std::string_view text, const std::string& where) {
  TextLines lines(text, where, /*hash_comments=*/true);
  const OffCounts counts = read_header(lines, where);
  MeshArrays mesh;
  mesh.points.reserve(3 * counts.vertices);  // 12 bytes a vertex for the ≥ 2 of its line
  for (std::size_t v = 0; v < counts.vertices; ++v) {
    next_record(lines, counts, v, counts.vertices, "vertices");
    const auto words = lines.words();
    if (words.size() < 3)
      lines.fail_here("vertex " + std::to_string(v) + ": '" + printable(lines.line()) +
                      "': expected X Y Z (three numbers)");
    mesh.add_vertex(lines.coordinate(words[0]), lines.coordinate(words[1]),
                    lines.coordinate(words[2]));
  }
  std::vector<std::int32_t> corners;
  for (std::size_t f = 0; f < counts.faces; ++f) {
    next_record(lines, counts, f, counts.faces, "faces");
    read_face(lines, f, counts.vertices, mesh, corners);
  }
  lines.check_finite();
  return mesh;
}

}  // namespace smplsynth::io::detail
