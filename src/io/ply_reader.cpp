// PLY, ascii or binary of either byte order: the header's elements in their order. `vertex`
// gives the positions (its scalar x, y and z, of any type), `face` the polygons (its list
// `vertex_indices` or `vertex_index`, of any integer count and index types); every other
// property and element is read past. In an ascii file each instance of an element is a line.
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>

#include "mesh_reader.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/printable.hpp"

namespace smplsynth::io::detail {
namespace {

// A PLY scalar type: `kind` 'i' (signed integer), 'u' (unsigned) or 'f' (IEEE float), of `size`
// bytes.
struct ScalarType {
  char kind;
  std::size_t size;
  bool integral() const { return kind != 'f'; }
};

std::optional<ScalarType> scalar_type(std::string_view word) {
  struct Named {
    std::string_view name, alias;
    ScalarType type;
  };
  static constexpr std::array<Named, 8> kTypes{{{"char", "int8", {'i', 1}},
                                                {"uchar", "uint8", {'u', 1}},
                                                {"short", "int16", {'i', 2}},
                                                {"ushort", "uint16", {'u', 2}},
                                                {"int", "int32", {'i', 4}},
                                                {"uint", "uint32", {'u', 4}},
                                                {"float", "float32", {'f', 4}},
                                                {"double", "float64", {'f', 8}}}};
  for (const Named& named : kTypes)
    if (word == named.name || word == named.alias) return named.type;
  return std::nullopt;
}

struct PlyProperty {
  std::string name;
  ScalarType type;                       // of the value, or of a list's items
  std::optional<ScalarType> count_type;  // a list's count (an integer type); none for a scalar
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;  // in the header

  // The fewest bytes an instance can take: in ascii a value and the space or newline after it
  // take at least 2; in binary a list takes at least its count.
  std::size_t min_bytes(bool ascii) const {
    std::size_t bytes = 0;
    for (const PlyProperty& property : properties)
      bytes += ascii ? 2 : property.count_type ? property.count_type->size : property.type.size;
    return bytes;
  }
};

enum class PlyEncoding { kAscii, kLittleEndian, kBigEndian };

struct PlyHeader {
  std::optional<PlyEncoding> encoding;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // the first byte after the end_header line
  std::size_t body_line = 0;    // its line number (for ascii)
};

std::optional<PlyEncoding> encoding_of(std::string_view word) {
  if (word == "ascii") return PlyEncoding::kAscii;
  if (word == "binary_little_endian") return PlyEncoding::kLittleEndian;
  if (word == "binary_big_endian") return PlyEncoding::kBigEndian;
  return std::nullopt;
}

// Digits only: PLY counts have no sign.
std::optional<std::size_t> decimal_count(std::string_view word) {
  std::size_t count = 0;
  if (word.empty() || word.size() > 18 || word.find_first_not_of("0123456789") != word.npos)
    return std::nullopt;
  std::from_chars(word.data(), word.data() + word.size(), count);
  return count;
}

bool has_control_byte(std::string_view word) {
  return std::any_of(word.begin(), word.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) == 0x7f;
  });
}

// Adds a `format`, `element` or `property` line to `header`; false for a line of no such form.
// Names with a control byte (a NUL would end an error message that quotes them) are no form.
bool add_header_line(std::span<const std::string_view> words, std::size_t line, PlyHeader& header) {
  if (std::any_of(words.begin(), words.end(), has_control_byte)) return false;
  const std::string_view first = words.empty() ? std::string_view() : words[0];
  if (first == "format" && words.size() == 3 && words[2] == "1.0" && encoding_of(words[1])) {
    header.encoding = encoding_of(words[1]);
    return true;
  }
  if (first == "element" && words.size() == 3 && decimal_count(words[2])) {
    header.elements.push_back({std::string(words[1]), *decimal_count(words[2]), {}, line});
    return true;
  }
  if (first != "property" || header.elements.empty()) return false;
  std::vector<PlyProperty>& properties = header.elements.back().properties;
  if (words.size() == 3 && scalar_type(words[1])) {
    properties.push_back({std::string(words[2]), *scalar_type(words[1]), std::nullopt});
    return true;
  }
  const auto count_type = words.size() == 5 ? scalar_type(words[2]) : std::nullopt;
  if (words.size() == 5 && words[1] == "list" && count_type && count_type->integral() &&
      scalar_type(words[3])) {
    properties.push_back({std::string(words[4]), *scalar_type(words[3]), count_type});
    return true;
  }
  return false;
}

PlyHeader read_header(std::string_view bytes, const std::string& where) {
  TextLines lines(bytes, where, /*hash_comments=*/false);
  if (!lines.next() || lines.line() != "ply")
    fail(where, "not a PLY file: expected its first line to be 'ply'");
  PlyHeader header;
  while (lines.next()) {
    const auto words = lines.words();
    if (words.size() == 1 && words[0] == "end_header") {
      if (!header.encoding)
        lines.fail_here(
            "PLY header has no 'format ascii|binary_little_endian|"
            "binary_big_endian 1.0' line");
      header.body_offset = lines.next_offset();
      header.body_line = lines.line_number() + 1;
      return header;
    }
    if (!words.empty() && (words[0] == "comment" || words[0] == "obj_info")) continue;
    if (!add_header_line(words, lines.line_number(), header))
      lines.fail_here("PLY header line '" + printable(lines.line()) +
                      "': expected format ascii|binary_little_endian|binary_big_endian 1.0, "
                      "comment, element NAME COUNT (decimal), property TYPE NAME, property list "
                      "COUNT_TYPE (an integer type) TYPE NAME (after an element) or end_header");
  }
  fail(where, "PLY header has no 'end_header' line");
}

// What an element gives the mesh: positions (`xyz`: the numbers of its x, y, z properties),
// polygons (`corners`: the number of its index list) or nothing.
struct ElementRole {
  enum Kind { kOther, kVertex, kFace } kind = kOther;
  std::array<std::size_t, 3> xyz{};
  std::size_t corners = 0;

  std::optional<std::size_t> axis_of(std::size_t property) const {
    for (std::size_t axis = 0; axis < 3; ++axis)
      if (kind == kVertex && xyz[axis] == property) return axis;
    return std::nullopt;
  }
};

std::optional<std::size_t> scalar_named(const PlyElement& element, std::string_view name) {
  for (std::size_t p = 0; p < element.properties.size(); ++p)
    if (element.properties[p].name == name && !element.properties[p].count_type) return p;
  return std::nullopt;
}

std::optional<std::size_t> index_list(const PlyElement& element) {
  for (std::size_t p = 0; p < element.properties.size(); ++p) {
    const PlyProperty& property = element.properties[p];
    if ((property.name == "vertex_indices" || property.name == "vertex_index") &&
        property.count_type && property.type.integral())
      return p;
  }
  return std::nullopt;
}

// Refuses element counts that the `body_bytes` after the header cannot hold (before anything is
// reserved for them), and finds the vertex and face elements.
std::vector<ElementRole> plan_elements(const PlyHeader& header, std::size_t body_bytes,
                                       const std::string& where) {
  const bool ascii = header.encoding == PlyEncoding::kAscii;
  std::size_t left = body_bytes + (ascii ? 1 : 0);  // the last ascii line may lack its '\n'
  std::vector<ElementRole> roles(header.elements.size());
  bool have_vertex = false, have_face = false;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const PlyElement& element = header.elements[e];
    const std::string named = where + ":" + std::to_string(element.line);
    const std::size_t min_bytes = element.min_bytes(ascii);
    if (element.count > 0 && min_bytes == 0)
      fail(named, "element " + element.name + " has " + std::to_string(element.count) +
                      " instances but no properties");
    if (element.count > 0 && element.count > left / min_bytes)
      fail(named, "element " + element.name + " " + std::to_string(element.count) +
                      ": more than the file can hold (each takes at least " +
                      std::to_string(min_bytes) + " bytes; " + std::to_string(body_bytes) +
                      " bytes follow the header, " + std::to_string(left) +
                      " of them for this element)");
    left -= element.count * min_bytes;
    if (element.name == "vertex" && !have_vertex) {
      const auto x = scalar_named(element, "x"), y = scalar_named(element, "y"),
                 z = scalar_named(element, "z");
      if (!x || !y || !z) fail(named, "element vertex has no scalar properties x, y and z");
      if (element.count > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        fail(named, "more vertices than 32-bit face indices can name");
      roles[e] = {ElementRole::kVertex, {*x, *y, *z}, 0};
      have_vertex = true;
    }
    if (element.name == "face" && !have_face) {
      const auto corners = index_list(element);
      if (!corners)
        fail(named,
             "element face has no list property vertex_indices or vertex_index of "
             "integer indices");
      roles[e] = {ElementRole::kFace, {}, *corners};
      have_face = true;
    }
  }
  if (!have_vertex) fail(where, "PLY header has no element vertex");
  return roles;
}

// The values of a PLY body in file order, ascii or binary. Errors name the place of the value
// last read: "FILE:LINE" (ascii) or "FILE: byte N" (binary).
class PlyValues {
 public:
  virtual ~PlyValues() = default;

  // Starts instance `index` of `element` (in ascii, its line).
  void start(const PlyElement& element, std::size_t index) {
    element_ = &element;
    index_ = index;
    next_instance();
  }
  virtual void finish() = 0;  // the instance's values are all read
  virtual void end() = 0;     // the body is all read
  virtual void skip(ScalarType type) = 0;
  virtual std::int64_t integer(ScalarType type) = 0;  // of an integer type
  virtual float coordinate(ScalarType type) = 0;
  // Whether `count` more values of `type` fit in what is left (in ascii, of the line).
  virtual bool can_hold(std::uint64_t count, ScalarType type) const = 0;
  virtual std::string here() const = 0;
  virtual std::string_view holder() const = 0;  // what can_hold() counts in: "line" or "file"

  [[noreturn]] void fail_here(std::string_view message) const { fail(here(), message); }
  // "face 3"
  std::string instance() const { return element_->name + " " + std::to_string(index_); }
  // "face 3 of 4 (element face, header line 9)"
  std::string instance_in_element() const {
    return instance() + " of " + std::to_string(element_->count) + " (element " + element_->name +
           ", header line " + std::to_string(element_->line) + ")";
  }

 protected:
  virtual void next_instance() = 0;

 private:
  const PlyElement* element_ = nullptr;
  std::size_t index_ = 0;
};

class AsciiPlyValues final : public PlyValues {
 public:
  AsciiPlyValues(std::string_view bytes, const std::string& where, const PlyHeader& header)
      : lines_(bytes, where, /*hash_comments=*/false, header.body_offset, header.body_line) {}

  void finish() override {
    if (word_ != lines_.words().size())
      fail_here(instance() + ": more values than the properties of its element hold (line '" +
                printable(lines_.line()) + "')");
  }
  void end() override { lines_.check_finite(); }
  void skip(ScalarType) override { word(); }
  std::int64_t integer(ScalarType) override {
    return lines_.integer(word(), instance() + " value");
  }
  float coordinate(ScalarType) override { return lines_.coordinate(word()); }
  bool can_hold(std::uint64_t count, ScalarType) const override {
    return count <= lines_.words().size() - word_;
  }
  std::string here() const override { return lines_.here(); }
  std::string_view holder() const override { return "line"; }

 private:
  void next_instance() override {
    do {
      if (!lines_.next()) fail(lines_.here(), "end of file in " + instance_in_element());
    } while (lines_.words().empty());
    word_ = 0;
  }
  std::string_view word() {
    if (word_ == lines_.words().size())
      fail_here(instance() + ": the line ends before the values of its element's properties (" +
                "line '" + printable(lines_.line()) + "')");
    return lines_.words()[word_++];
  }

  TextLines lines_;
  std::size_t word_ = 0;  // the next word of the line
};

template <typename T>
T load(const unsigned char* raw) {
  T value;
  std::memcpy(&value, raw, sizeof value);
  return value;
}

class BinaryPlyValues final : public PlyValues {
 public:
  BinaryPlyValues(std::string_view bytes, const std::string& where, const PlyHeader& header)
      : bytes_(bytes),
        where_(where),
        next_(header.body_offset),
        swap_((header.encoding == PlyEncoding::kBigEndian) !=
              (std::endian::native == std::endian::big)) {}

  void finish() override {}
  void end() override {}
  void skip(ScalarType type) override { take(type); }
  std::int64_t integer(ScalarType type) override {
    return static_cast<std::int64_t>(value(type));  // exact: at most 32 bits
  }
  float coordinate(ScalarType type) override {
    const double number = value(type);
    if (std::isfinite(number) && std::abs(number) > std::numeric_limits<float>::max())
      fail_here(instance() + ": coordinate " + std::to_string(number) +
                " is beyond float32's range (3.4e38)");
    return static_cast<float>(number);
  }
  bool can_hold(std::uint64_t count, ScalarType type) const override {
    return count <= (bytes_.size() - next_) / type.size;
  }
  std::string here() const override { return where_ + ": byte " + std::to_string(value_at_); }
  std::string_view holder() const override { return "file"; }

 private:
  void next_instance() override {}

  // The next value's bytes, in the host's byte order.
  std::array<unsigned char, 8> take(ScalarType type) {
    value_at_ = next_;
    if (type.size > bytes_.size() - next_) fail_here("end of file in " + instance_in_element());
    std::array<unsigned char, 8> raw{};
    std::memcpy(raw.data(), bytes_.data() + next_, type.size);
    if (swap_) std::reverse(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(type.size));
    next_ += type.size;
    return raw;
  }
  double value(ScalarType type) {
    const std::array<unsigned char, 8> raw = take(type);
    if (type.kind == 'f')
      return type.size == 4 ? load<float>(raw.data()) : load<double>(raw.data());
    if (type.kind == 'i')
      return type.size == 1   ? load<std::int8_t>(raw.data())
             : type.size == 2 ? load<std::int16_t>(raw.data())
                              : load<std::int32_t>(raw.data());
    return type.size == 1   ? load<std::uint8_t>(raw.data())
           : type.size == 2 ? load<std::uint16_t>(raw.data())
                            : load<std::uint32_t>(raw.data());
  }

  std::string_view bytes_;
  const std::string& where_;
  std::size_t next_;          // the next value's first byte
  std::size_t value_at_ = 0;  // the last value's first byte, for errors
  bool swap_;                 // the file's byte order is not the host's
};

void read_corners(std::int64_t count, ScalarType type, std::size_t vertices, PlyValues& values,
                  std::vector<std::int32_t>& corners) {
  const std::string face = values.instance();
  if (count < 3)
    values.fail_here(face + " has " + std::to_string(count) + " corners; a face needs at least 3");
  if (!values.can_hold(static_cast<std::uint64_t>(count), type))
    values.fail_here(face + " has " + std::to_string(count) +
                     " corners, more indices than the rest of the " + std::string(values.holder()) +
                     " holds");
  corners.clear();
  for (std::int64_t c = 0; c < count; ++c) {
    const std::int64_t index = values.integer(type);
    if (index < 0 || static_cast<std::uint64_t>(index) >= vertices)
      values.fail_here(face + " names vertex " + std::to_string(index) + ", expected [0, " +
                       std::to_string(vertices) + ")");
    corners.push_back(static_cast<std::int32_t>(index));
  }
}

// Reads instance `index` of `element`: the position of a vertex, the polygon of a face, past
// everything else.
void read_instance(const PlyElement& element, const ElementRole& role, std::size_t index,
                   std::size_t vertices, PlyValues& values, MeshArrays& mesh,
                   std::vector<std::int32_t>& corners) {
  values.start(element, index);
  std::array<float, 3> position{};
  for (std::size_t p = 0; p < element.properties.size(); ++p) {
    const PlyProperty& property = element.properties[p];
    if (!property.count_type) {
      const auto axis = role.axis_of(p);
      if (axis) position[*axis] = values.coordinate(property.type);
      if (!axis) values.skip(property.type);
      continue;
    }
    const std::int64_t count = values.integer(*property.count_type);
    if (role.kind == ElementRole::kFace && p == role.corners) {
      read_corners(count, property.type, vertices, values, corners);
      mesh.add_polygon(corners);
      continue;
    }
    if (count < 0 || !values.can_hold(static_cast<std::uint64_t>(count), property.type))
      values.fail_here(values.instance() + ": list " + property.name + " has " +
                       std::to_string(count) + " items, more than the rest of the " +
                       std::string(values.holder()) + " holds");
    for (std::int64_t i = 0; i < count; ++i)
      values.skip(property.type);
  }
  if (role.kind == ElementRole::kVertex) mesh.add_vertex(position[0], position[1], position[2]);
  values.finish();
}

}  // namespace

MeshArrays read_ply(std::string_view bytes, const std::string& where) {
  const PlyHeader header = read_header(bytes, where);
  const std::vector<ElementRole> roles =
      plan_elements(header, bytes.size() - header.body_offset, where);
  std::unique_ptr<PlyValues> values;
  if (header.encoding == PlyEncoding::kAscii)
    values = std::make_unique<AsciiPlyValues>(bytes, where, header);
  else
    values = std::make_unique<BinaryPlyValues>(bytes, where, header);
  MeshArrays mesh;
  std::size_t vertices = 0;
  for (std::size_t e = 0; e < roles.size(); ++e)
    if (roles[e].kind == ElementRole::kVertex) vertices = header.elements[e].count;
  mesh.points.reserve(3 * vertices);  // the counts are bounded by the file's size
  std::vector<std::int32_t> corners;
  for (std::size_t e = 0; e < roles.size(); ++e)
    for (std::size_t i = 0; i < header.elements[e].count; ++i)
      read_instance(header.elements[e], roles[e], i, vertices, *values, mesh, corners);
  values->end();
  return mesh;
}

}  // namespace smplsynth::io::detail
