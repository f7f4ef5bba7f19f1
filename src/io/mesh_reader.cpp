#include "mesh_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/printable.hpp"

namespace smplsynth::io::detail {

void MeshArrays::add_polygon(std::span<const std::int32_t> corners) {
  for (std::size_t i = 1; i + 1 < corners.size(); ++i)
    triangles.insert(triangles.end(), {corners[0], corners[i], corners[i + 1]});
}

namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// from_chars, which takes no leading '+' (text files may have one), over the whole word.
template <typename Number>
std::optional<Number> parse_whole(std::string_view word) {
  if (word.size() > 1 && word[0] == '+' && word[1] != '-') word.remove_prefix(1);
  Number value{};
  const auto [end, status] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (status != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return value;
}

}  // namespace

TextLines::TextLines(std::string_view text, const std::string& where, bool hash_comments,
                     std::size_t offset, std::size_t first_line)
    : text_(text),
      where_(where),
      hash_comments_(hash_comments),
      next_(offset),
      line_number_(first_line - 1) {}

bool TextLines::next() {
  if (next_ >= text_.size()) return false;
  const std::size_t end = std::min(text_.find('\n', next_), text_.size());
  line_ = text_.substr(next_, end - next_);
  if (line_.ends_with('\r')) line_.remove_suffix(1);
  next_ = std::min(end + 1, text_.size());  // a last line without its '\n' ends at the end
  ++line_number_;
  std::string_view content = line_;
  if (hash_comments_) content = content.substr(0, content.find('#'));
  words_.clear();
  for (std::size_t t = 0; t < content.size();) {
    while (t < content.size() && is_space(content[t]))
      ++t;
    std::size_t u = t;
    while (u < content.size() && !is_space(content[u]))
      ++u;
    if (u > t) words_.push_back(content.substr(t, u - t));
    t = u;
  }
  return true;
}

std::string TextLines::here() const {
  return where_ + ":" + std::to_string(line_number_);
}

void TextLines::fail_here(std::string_view message) const {
  fail(here(), message);
}

std::int64_t TextLines::integer(std::string_view word, std::string_view what) const {
  const auto value = parse_whole<std::int64_t>(word);
  if (!value) fail_here(std::string(what) + " '" + printable(word) + "': expected an integer");
  return *value;
}

float TextLines::coordinate(std::string_view word) {
  const auto value = parse_whole<double>(word);
  if (!value)
    fail_here("'" + printable(word) + "': expected a number (line '" + printable(line_) + "')");
  if (std::isfinite(*value) && std::abs(*value) > std::numeric_limits<float>::max())
    fail_here("number '" + printable(word) + "' is beyond float32's range (3.4e38)");
  if (!std::isfinite(*value) && non_finite_++ == 0)
    first_non_finite_ = here() + ": non-finite number '" + printable(word) + "'";
  return static_cast<float>(*value);
}

void TextLines::check_finite() const {
  if (non_finite_ > 0)
    fail(first_non_finite_, "NaN or infinity is an error (" + std::to_string(non_finite_) +
                                " non-finite numbers in the file)");
}

}  // namespace smplsynth::io::detail
