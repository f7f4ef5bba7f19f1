// The mesh readers of io::read_mesh (mesh_file.cpp), one a format (obj_reader.cpp, off_reader.cpp,
// ply_reader.cpp), and what they share: the arrays they fill and a line reader for text files.
//
// They read bytes already in memory (io::read_file_bytes, which refuses FIFOs and devices) and
// open nothing else: an OBJ's `mtllib` is never followed. Memory is bounded by the file's size:
// arrays grow only with what is read, and a count from a header is checked against the bytes
// left before anything is reserved for it. Every error names the file and the line (the byte
// offset in binary PLY) and says what was expected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace smplsynth::io::detail {

// Symbols: V vertices, F triangles.
struct MeshArrays {
  std::vector<float> points;            // V×3, metres, in file order
  std::vector<std::int32_t> triangles;  // F×3, 0-based, in file order

  std::size_t vertex_count() const { return points.size() / 3; }
  void add_vertex(float x, float y, float z) { points.insert(points.end(), {x, y, z}); }
  // A polygon of ≥ 3 corners (0-based) as a fan: corner 0 with each later pair.
  void add_polygon(std::span<const std::int32_t> corners);
};

MeshArrays read_obj(std::string_view text, const std::string& where);
MeshArrays read_off(std::string_view text, const std::string& where);
MeshArrays read_ply(std::string_view bytes, const std::string& where);

// A text file line by line: each line's words (split at white space; with `hash_comments`, from
// a `#` to the end of the line is a comment) and numbers parsed with errors that name the line.
class TextLines {
 public:
  // `text` from byte `offset` on, whose line is number `first_line`.
  TextLines(std::string_view text, const std::string& where, bool hash_comments,
            std::size_t offset = 0, std::size_t first_line = 1);

  // Moves to the next line; false at the end of the text.
  bool next();
  std::string_view line() const { return line_; }  // without its '\n' (or "\r\n")
  std::span<const std::string_view> words() const { return words_; }
  std::size_t line_number() const { return line_number_; }
  std::size_t next_offset() const { return next_; }  // where the next line starts
  std::size_t bytes_left() const { return text_.size() - next_; }

  // "FILE:LINE" of the current line.
  std::string here() const;
  [[noreturn]] void fail_here(std::string_view message) const;

  // A decimal integer (an optional sign, digits); `what` names it in the error otherwise.
  std::int64_t integer(std::string_view word, std::string_view what) const;
  // A real number as float32. NaN and infinities are tallied, not refused at once, so that
  // check_finite() can say how many the file has.
  float coordinate(std::string_view word);
  // Throws for the first NaN or infinity coordinate() met, with the line and the count.
  void check_finite() const;

 private:
  std::string_view text_;
  const std::string& where_;
  bool hash_comments_;
  std::size_t next_;
  std::size_t line_number_;
  std::string_view line_;
  std::vector<std::string_view> words_;
  std::size_t non_finite_ = 0;
  std::string first_non_finite_;  // "FILE:LINE: non-finite number 'nan'"
};

}  // namespace smplsynth::io::detail
