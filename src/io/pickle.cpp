#include "smplsynth/io/pickle.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstring>
#include <unordered_map>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/utf8.hpp"

namespace smplsynth::io {

std::string_view PickleGraph::class_name(PickleRef ref) const {
  const PickleObject& object = at(ref);
  if (object.kind != PickleKind::kObject || object.callable == kNoPickleRef) return {};
  return at(object.callable).text;
}

std::optional<std::string_view> PickleGraph::string_value(PickleRef ref) const {
  const PickleObject& object = at(ref);
  if (object.kind != PickleKind::kBytes && object.kind != PickleKind::kText) return std::nullopt;
  return std::string_view(object.text);
}

std::optional<PickleRef> PickleGraph::find(PickleRef dict, std::string_view key) const {
  const PickleObject& object = at(dict);
  if (object.kind != PickleKind::kDict && object.kind != PickleKind::kObject) return std::nullopt;
  for (std::size_t i = 0; i + 1 < object.items.size(); i += 2)
    if (string_value(object.items[i]) == key) return object.items[i + 1];
  return std::nullopt;
}

std::string PickleGraph::describe(PickleRef ref) const {
  const std::string_view name = class_name(ref);
  std::string text(to_string(at(ref).kind));
  if (!name.empty()) text.append(" (").append(name).append(")");
  return text;
}

const PickleObject& expect_pickle_kind(const PickleGraph& graph, PickleRef ref, PickleKind kind,
                                       std::string_view where, std::string_view what) {
  const PickleObject& object = graph.at(ref);
  if (object.kind != kind)
    fail(where, std::string(what) + ": expected " + std::string(to_string(kind)) + ", got " +
                    graph.describe(ref));
  return object;
}

std::int64_t expect_pickle_int(const PickleGraph& graph, PickleRef ref, std::string_view where,
                               std::string_view what) {
  const PickleObject& object = graph.at(ref);
  if (object.kind == PickleKind::kBool) return object.boolean ? 1 : 0;
  return expect_pickle_kind(graph, ref, PickleKind::kInt, where, what).integer;
}

std::vector<std::string> PickleGraph::string_keys(PickleRef dict) const {
  std::vector<std::string> keys;
  const PickleObject& object = at(dict);
  for (std::size_t i = 0; i + 1 < object.items.size(); i += 2)
    if (const auto key = string_value(object.items[i])) keys.emplace_back(*key);
  return keys;
}

constexpr std::size_t kPayloadPerInputByte = 48;
constexpr std::size_t kPayloadSlack = std::size_t{1} << 20;

// The pickle virtual machine (Python's Lib/pickle.py, class _Unpickler, is the reference for
// every opcode below), minus all code execution.
class Unpickler {
 public:
  Unpickler(std::span<const std::byte> bytes, const UnpicklePolicy& policy, std::string_view where)
      : bytes_(bytes), policy_(policy), where_(where) {}

  PickleGraph run() {
    while (true) {
      opcode_offset_ = pos_;
      const std::uint8_t opcode = read_u8();
      if (opcode == '.') break;  // STOP
      execute(opcode);
    }
    if (stack_.size() != 1) error("STOP with " + std::to_string(stack_.size()) + " stack items");
    graph_.root_ = stack_.back();
    return std::move(graph_);
  }
  // Bytes read so far: after run(), the pickle's length through STOP.
  std::size_t consumed() const { return pos_; }

 private:
  // -- errors and input ---------------------------------------------------------------------

  [[noreturn]] void error(const std::string& message) const {
    fail(where_, "offset " + std::to_string(opcode_offset_) + ": " + message);
  }

  std::span<const std::byte> take(std::uint64_t count) {
    if (count > bytes_.size() - pos_)
      error("truncated pickle (needs " + std::to_string(count) + " more bytes)");
    const auto span = bytes_.subspan(pos_, count);
    pos_ += count;
    return span;
  }
  std::uint8_t read_u8() { return static_cast<std::uint8_t>(take(1)[0]); }
  std::uint64_t read_le(std::size_t width) {
    const auto span = take(width);
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < width; ++i)
      value |= std::uint64_t(span[i]) << (8 * i);
    return value;
  }
  std::string read_string(std::uint64_t length) {
    const auto span = take(length);
    return std::string(reinterpret_cast<const char*>(span.data()), span.size());
  }
  // A text-mode argument: everything up to the next '\n'.
  std::string read_line() {
    for (std::size_t end = pos_; end < bytes_.size(); ++end) {
      if (bytes_[end] == std::byte{'\n'}) {
        std::string line = read_string(end - pos_);
        ++pos_;
        return line;
      }
    }
    error("truncated pickle (unterminated line)");
  }

  // -- the object arena and the stack -------------------------------------------------------

  PickleRef make(PickleObject object) {
    if (graph_.objects_.size() >= policy_.max_objects)
      error("more than " + std::to_string(policy_.max_objects) + " objects");
    charge(object.text.size() + object.items.size() * sizeof(PickleRef));
    graph_.objects_.push_back(std::move(object));
    return static_cast<PickleRef>(graph_.objects_.size() - 1);
  }
  PickleRef make_kind(PickleKind kind) { return make(PickleObject{.kind = kind}); }
  PickleRef make_int(std::int64_t value) {
    return make(PickleObject{.kind = PickleKind::kInt, .integer = value});
  }
  PickleRef make_text(PickleKind kind, std::string text) {
    return make(PickleObject{.kind = kind, .text = std::move(text)});
  }
  PickleObject& object(PickleRef ref) { return graph_.objects_[ref]; }

  // Every byte the graph holds is charged against a budget proportional to the input, so that
  // memo references cannot multiply the input (set(x) or _codecs.encode(x) repeated on one big x).
  void charge(std::size_t bytes) {
    payload_ += bytes;
    const std::size_t budget = kPayloadPerInputByte * bytes_.size() + kPayloadSlack;
    if (payload_ > budget)
      error("the pickle builds more than " + std::to_string(budget) + " bytes of objects from " +
            std::to_string(bytes_.size()) + " bytes of input");
  }

  void push(PickleRef ref) { stack_.push_back(ref); }
  PickleRef pop() {
    if (stack_.size() <= stack_floor()) error("stack underflow");
    const PickleRef ref = stack_.back();
    stack_.pop_back();
    return ref;
  }
  PickleRef& top() {
    if (stack_.size() <= stack_floor()) error("stack underflow");
    return stack_.back();
  }
  std::size_t stack_floor() const { return marks_.empty() ? 0 : marks_.back(); }
  // Everything above the topmost MARK, which is removed.
  std::vector<PickleRef> pop_mark() {
    if (marks_.empty()) error("no MARK on the stack");
    const std::size_t mark = marks_.back();
    marks_.pop_back();
    std::vector<PickleRef> items(stack_.begin() + static_cast<std::ptrdiff_t>(mark), stack_.end());
    stack_.resize(mark);
    return items;
  }
  PickleRef make_sequence(PickleKind kind, std::vector<PickleRef> items) {
    return make(PickleObject{.kind = kind, .items = std::move(items)});
  }

  void memo_put(std::uint64_t index) { memo_[index] = top(); }
  void memo_get(std::uint64_t index) {
    const auto found = memo_.find(index);
    if (found == memo_.end()) error("memo key " + std::to_string(index) + " is undefined");
    push(found->second);
  }

  // -- values ------------------------------------------------------------------------------

  static std::int64_t decode_long(std::span<const std::byte> bytes, bool& fits) {
    // Little-endian two's complement of any width (LONG1/LONG4).
    fits = bytes.size() <= 8;
    if (bytes.empty() || !fits) return 0;
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i)
      value |= std::uint64_t(bytes[i]) << (8 * i);
    if (bytes.size() < 8 && (std::uint8_t(bytes.back()) & 0x80))
      value |= ~std::uint64_t{0} << (8 * bytes.size());
    return static_cast<std::int64_t>(value);
  }

  std::int64_t parse_decimal(std::string_view text) {
    if (!text.empty() && text.back() == 'L') text.remove_suffix(1);
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    std::int64_t value = 0;
    const auto [end, status] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (status == std::errc::result_out_of_range) error("integer wider than 64 bits");
    if (status != std::errc() || end != text.data() + text.size())
      error("bad integer literal '" + std::string(text) + "'");
    return value;
  }

  // Python's repr of a float; from_chars, unlike strtod, ignores the locale.
  double parse_float(const std::string& text) {
    double value = 0;
    const auto [end, status] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || status != std::errc() || end != text.data() + text.size())
      error("bad float literal '" + text + "'");
    return value;
  }

  // A protocol-0 STRING argument: a Python 2 repr, quoted with ' or ", with backslash escapes.
  std::string parse_quoted(const std::string& line) {
    if (line.size() < 2 || (line.front() != '\'' && line.front() != '"') ||
        line.back() != line.front())
      error("STRING argument is not a quoted string");
    std::string out;
    for (std::size_t i = 1; i + 1 < line.size(); ++i) {
      if (line[i] != '\\') {
        out.push_back(line[i]);
        continue;
      }
      if (++i + 1 >= line.size()) error("STRING ends in a backslash");
      const char c = line[i];
      static constexpr std::string_view kSimple = "\\\\''\"\"n\nr\rt\ta\ab\bf\fv\v";
      if (const auto at = kSimple.find(c); at != std::string_view::npos && at % 2 == 0) {
        out.push_back(kSimple[at + 1]);
      } else if (c == 'x') {
        if (i + 3 >= line.size()) error("bad \\x escape in STRING");
        out.push_back(static_cast<char>(hex_value(line[i + 1], "STRING") * 16 +
                                        hex_value(line[i + 2], "STRING")));
        i += 2;
      } else if (c >= '0' && c <= '7') {
        int value = 0;
        for (int n = 0; n < 3 && i + 1 < line.size() && line[i] >= '0' && line[i] <= '7'; ++n)
          value = value * 8 + (line[i++] - '0');
        --i;
        out.push_back(static_cast<char>(value));
      } else {
        out.push_back('\\');
        out.push_back(c);
      }
    }
    return out;
  }
  int hex_value(char c, const char* opcode) const {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    error(std::string("bad hex digit in ") + opcode);
  }

  // A protocol-0 UNICODE argument ("raw-unicode-escape"): \uXXXX and \UXXXXXXXX escapes, all
  // other bytes are latin-1 code points. Stored as UTF-8.
  std::string parse_raw_unicode(const std::string& line) {
    std::string out;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const bool escape =
          line[i] == '\\' && i + 1 < line.size() && (line[i + 1] == 'u' || line[i + 1] == 'U');
      if (!escape) {
        append_utf8(out, static_cast<unsigned char>(line[i]));
        continue;
      }
      const std::size_t digits = line[i + 1] == 'u' ? 4 : 8;
      if (i + 2 + digits > line.size()) error("bad \\u escape in UNICODE");
      std::uint32_t code = 0;
      for (std::size_t d = 0; d < digits; ++d)
        code = code * 16 + hex_value(line[i + 2 + d], "UNICODE");
      if (code > 0x10FFFF) error("code point out of range in UNICODE");
      append_utf8(out, code);
      i += 1 + digits;
    }
    return out;
  }
  // UTF-8 text whose code points are all < 256, as the bytes they stand for (latin-1).
  std::string latin1_bytes(std::string_view utf8) {
    const auto codes = decode_utf8(utf8);
    if (!codes) error("_codecs.encode: text is not UTF-8");
    std::string out;
    for (const std::uint32_t code : *codes) {
      if (code > 0xFF) error("_codecs.encode: text is not latin-1");
      out.push_back(static_cast<char>(code));
    }
    return out;
  }

  // -- globals and calls ----------------------------------------------------------------------

  std::string canonical_module(std::string module) const {
    static const std::pair<std::string, std::string> kPython2[] = {{"__builtin__", "builtins"},
                                                                   {"copy_reg", "copyreg"}};
    const auto rename = [&module](const std::string& from, const std::string& to) {
      if (module == from || module.starts_with(from + ".")) {
        module = to + module.substr(from.size());
        return true;
      }
      return false;
    };
    for (const auto& [from, to] : kPython2)
      if (rename(from, to)) return module;
    for (const auto& [from, to] : policy_.module_aliases)
      if (rename(from, to)) return module;
    return module;
  }

  bool allowed(const std::string& module, const std::string& qualified) const {
    for (const std::string& pattern : policy_.allowed_globals) {
      if (pattern == qualified) return true;
      if (pattern.ends_with(".*")) {
        const std::string_view prefix(pattern.data(), pattern.size() - 2);
        if (module == prefix || module.starts_with(std::string(prefix) + ".")) return true;
      }
    }
    return false;
  }

  PickleRef make_global(std::string module, const std::string& name) {
    module = canonical_module(std::move(module));
    const std::string qualified = module + "." + name;
    if (!allowed(module, qualified)) error("global '" + qualified + "' is not allowed");
    return make_text(PickleKind::kGlobal, qualified);
  }

  const PickleObject& tuple_at(PickleRef ref, const char* opcode) {
    if (object(ref).kind != PickleKind::kTuple)
      error(std::string(opcode) + " expects a tuple of arguments, got " +
            std::string(to_string(object(ref).kind)));
    return object(ref);
  }

  // REDUCE and NEWOBJ: callable(*arguments). See the header for the calls evaluated here.
  PickleRef call(PickleRef callable, PickleRef arguments, const char* opcode) {
    if (object(callable).kind != PickleKind::kGlobal)
      error(std::string(opcode) + " on a " + std::string(to_string(object(callable).kind)) +
            ", expected a global");
    const std::vector<PickleRef> args = tuple_at(arguments, opcode).items;  // copy: make() grows
    const std::string& name = object(callable).text;
    if (name == "_codecs.encode" && args.size() == 2) {
      const auto text = graph_.string_value(args[0]);
      const auto encoding = graph_.string_value(args[1]);
      if (!text || !encoding || (*encoding != "latin1" && *encoding != "latin-1"))
        error("_codecs.encode: expected (str, 'latin1')");
      return make_text(PickleKind::kBytes, latin1_bytes(*text));
    }
    if (name == "builtins.bytes" && args.empty()) return make_text(PickleKind::kBytes, "");
    if ((name == "builtins.set" || name == "builtins.frozenset") && args.size() <= 1) {
      std::vector<PickleRef> items;
      if (!args.empty()) {
        const PickleObject& source = object(args[0]);
        if (source.kind != PickleKind::kList && source.kind != PickleKind::kTuple &&
            source.kind != PickleKind::kSet)
          error("set() expects a list");
        items = source.items;
      }
      return make_sequence(PickleKind::kSet, std::move(items));
    }
    if (name == "copyreg._reconstructor" && args.size() == 3) {
      if (object(args[0]).kind != PickleKind::kGlobal) error("_reconstructor expects a class");
      const PickleRef empty = make_sequence(PickleKind::kTuple, {});
      return make_instance(args[0], empty);
    }
    return make_instance(callable, arguments);
  }

  // An instance of the class `cls` (a kGlobal) made from the tuple `arguments`, kept inert.
  PickleRef make_instance(PickleRef cls, PickleRef arguments) {
    return make(PickleObject{.kind = PickleKind::kObject, .callable = cls, .arguments = arguments});
  }

  // NEWOBJ and NEWOBJ_EX: cls.__new__(cls, *arguments); keyword arguments are ignored.
  PickleRef new_object(const char* opcode) {
    const PickleRef arguments = pop();
    const PickleRef cls = pop();
    tuple_at(arguments, opcode);
    if (object(cls).kind != PickleKind::kGlobal) error(std::string(opcode) + " expects a class");
    return make_instance(cls, arguments);
  }

  // -- containers ------------------------------------------------------------------------------

  void append_items(PickleRef target, const std::vector<PickleRef>& values) {
    PickleObject& container = object(target);
    if (container.kind != PickleKind::kList && container.kind != PickleKind::kObject)
      error("APPEND to a " + std::string(to_string(container.kind)));
    charge(values.size() * sizeof(PickleRef));
    container.items.insert(container.items.end(), values.begin(), values.end());
  }
  void set_items(PickleRef target, const std::vector<PickleRef>& pairs) {
    if (pairs.size() % 2 != 0) error("SETITEMS with an odd number of items");
    PickleObject& container = object(target);
    if (container.kind != PickleKind::kDict && container.kind != PickleKind::kObject)
      error("SETITEM on a " + std::string(to_string(container.kind)));
    charge(pairs.size() * sizeof(PickleRef));
    container.items.insert(container.items.end(), pairs.begin(), pairs.end());
  }
  void add_to_set(PickleRef target, const std::vector<PickleRef>& values) {
    PickleObject& container = object(target);
    if (container.kind != PickleKind::kSet) error("ADDITEMS to a non-set");
    charge(values.size() * sizeof(PickleRef));
    container.items.insert(container.items.end(), values.begin(), values.end());
  }

  // -- the opcodes -----------------------------------------------------------------------------

  // -- the opcodes, one step each, named as Lib/pickle.py names them (load_<opcode>) ------------

  // Protocol framing.
  void load_proto() {
    const int protocol = read_u8();
    if (protocol > 4) error("pickle protocol " + std::to_string(protocol) + " (expected 0-4)");
  }
  void load_frame() { read_le(8); }  // a length hint only

  // Stack manipulation.
  void load_mark() { marks_.push_back(stack_.size()); }
  void load_pop() { pop(); }
  void load_pop_mark() { pop_mark(); }
  void load_dup() { push(top()); }

  // Constants and numbers.
  void load_none() { push(make_kind(PickleKind::kNone)); }
  void load_bool(bool value) { push(make(PickleObject{.kind = PickleKind::kBool, .boolean = value})); }
  void load_true() { load_bool(true); }
  void load_false() { load_bool(false); }
  void load_int() {  // decimal text, or "01"/"00" for True/False
    const std::string line = read_line();
    if (line == "01" || line == "00")
      load_bool(line == "01");
    else
      push(make_int(parse_decimal(line)));
  }
  void load_long() { push(make_int(parse_decimal(read_line()))); }
  void load_binint() { push(make_int(static_cast<std::int32_t>(read_le(4)))); }
  void load_binint1() { push(make_int(read_le(1))); }
  void load_binint2() { push(make_int(read_le(2))); }
  void load_long_bytes(std::size_t width) {
    const std::uint64_t length = read_le(width);
    bool fits = true;
    const std::int64_t value = decode_long(take(length), fits);
    if (!fits) error("integer wider than 64 bits");
    push(make_int(value));
  }
  void load_long1() { load_long_bytes(1); }
  void load_long4() { load_long_bytes(4); }
  void load_float() {
    push(make(PickleObject{.kind = PickleKind::kFloat, .real = parse_float(read_line())}));
  }
  void load_binfloat() {  // big-endian IEEE double
    std::uint64_t bits = 0;
    for (const std::byte b : take(8))
      bits = (bits << 8) | std::uint64_t(b);
    push(make(PickleObject{.kind = PickleKind::kFloat, .real = std::bit_cast<double>(bits)}));
  }

  // Strings: Python 2 str and Python 3 bytes are bytes; unicode is text.
  void load_bytes(std::size_t length_width) {
    push(make_text(PickleKind::kBytes, read_string(read_le(length_width))));
  }
  void load_text(std::size_t length_width) {
    push(make_text(PickleKind::kText, read_string(read_le(length_width))));
  }
  void load_string() { push(make_text(PickleKind::kBytes, parse_quoted(read_line()))); }
  void load_binstring() { load_bytes(4); }
  void load_short_binstring() { load_bytes(1); }
  void load_binbytes() { load_bytes(4); }
  void load_short_binbytes() { load_bytes(1); }
  void load_binbytes8() { load_bytes(8); }
  void load_unicode() { push(make_text(PickleKind::kText, parse_raw_unicode(read_line()))); }
  void load_binunicode() { load_text(4); }
  void load_short_binunicode() { load_text(1); }
  void load_binunicode8() { load_text(8); }

  // Containers.
  void load_empty_tuple() { push(make_sequence(PickleKind::kTuple, {})); }
  void load_tuple() { push(make_sequence(PickleKind::kTuple, pop_mark())); }
  void load_tuple_of(std::size_t count) {
    std::vector<PickleRef> items(count);
    for (std::size_t i = count; i-- > 0;)
      items[i] = pop();
    push(make_sequence(PickleKind::kTuple, std::move(items)));
  }
  void load_tuple1() { load_tuple_of(1); }
  void load_tuple2() { load_tuple_of(2); }
  void load_tuple3() { load_tuple_of(3); }
  void load_empty_list() { push(make_sequence(PickleKind::kList, {})); }
  void load_list() { push(make_sequence(PickleKind::kList, pop_mark())); }
  void load_empty_dict() { push(make_sequence(PickleKind::kDict, {})); }
  void load_dict() {
    std::vector<PickleRef> pairs = pop_mark();
    if (pairs.size() % 2 != 0) error("DICT with an odd number of items");
    push(make_sequence(PickleKind::kDict, std::move(pairs)));
  }
  void load_empty_set() { push(make_sequence(PickleKind::kSet, {})); }
  void load_frozenset() { push(make_sequence(PickleKind::kSet, pop_mark())); }
  void load_append() {
    const PickleRef value = pop();
    append_items(top(), {value});
  }
  void load_appends() {
    const std::vector<PickleRef> values = pop_mark();
    append_items(top(), values);
  }
  void load_setitem() {
    const PickleRef value = pop();
    const PickleRef key = pop();
    set_items(top(), {key, value});
  }
  void load_setitems() {
    const std::vector<PickleRef> pairs = pop_mark();
    set_items(top(), pairs);
  }
  void load_additems() {
    const std::vector<PickleRef> values = pop_mark();
    add_to_set(top(), values);
  }

  // Memo.
  void load_put() { memo_put(static_cast<std::uint64_t>(parse_decimal(read_line()))); }
  void load_binput() { memo_put(read_le(1)); }
  void load_long_binput() { memo_put(read_le(4)); }
  void load_memoize() { memo_put(memo_.size()); }
  void load_get() { memo_get(static_cast<std::uint64_t>(parse_decimal(read_line()))); }
  void load_binget() { memo_get(read_le(1)); }
  void load_long_binget() { memo_get(read_le(4)); }

  // Globals, calls and object construction.
  void load_global() {
    std::string module = read_line();
    push(make_global(std::move(module), read_line()));
  }
  void load_stack_global() {
    const PickleRef name = pop();
    const PickleRef module = pop();
    const auto module_text = graph_.string_value(module);
    const auto name_text = graph_.string_value(name);
    if (!module_text || !name_text) error("STACK_GLOBAL expects two strings");
    push(make_global(std::string(*module_text), std::string(*name_text)));
  }
  void load_reduce() {
    const PickleRef arguments = pop();
    const PickleRef callable = pop();
    push(call(callable, arguments, "REDUCE"));
  }
  void load_newobj() { push(new_object("NEWOBJ")); }
  void load_newobj_ex() {
    pop();  // the keyword arguments
    push(new_object("NEWOBJ_EX"));
  }
  void load_inst() {  // module and name lines, arguments above the mark
    std::string module = read_line();
    const PickleRef cls = make_global(std::move(module), read_line());
    push(make_instance(cls, make_sequence(PickleKind::kTuple, pop_mark())));
  }
  void load_obj() {  // class and arguments above the mark
    std::vector<PickleRef> items = pop_mark();
    if (items.empty() || object(items[0]).kind != PickleKind::kGlobal) error("OBJ expects a class");
    const PickleRef cls = items[0];
    items.erase(items.begin());
    push(make_instance(cls, make_sequence(PickleKind::kTuple, std::move(items))));
  }
  void load_build() {  // attach state (the argument of __setstate__)
    const PickleRef state = pop();
    PickleObject& target = object(top());
    if (target.kind != PickleKind::kObject) error("BUILD on a " + std::string(to_string(target.kind)));
    target.state = state;
  }
  void load_persistent_id(PickleRef id) {
    if (!policy_.allow_persistent_ids) error("persistent ids are not allowed here");
    push(make_sequence(PickleKind::kPersistentId, {id}));
  }
  void load_persid() { load_persistent_id(make_text(PickleKind::kText, read_line())); }
  void load_binpersid() { load_persistent_id(pop()); }
  void load_ext() { error("extension registry opcodes (EXT1/2/4) are not supported"); }

  // -- dispatch: opcode byte → step, as Lib/pickle.py's dispatch table ----------------------------

  using Step = void (Unpickler::*)();
  static const std::array<Step, 256> kDispatch;

  static std::array<Step, 256> dispatch_table() {
    struct Opcode {
      std::uint8_t code;
      Step step;
    };
    // Every opcode of protocols 0-4 (pickletools names them), STOP aside (run() ends there).
    static constexpr Opcode kOpcodes[] = {
      {'(', &Unpickler::load_mark},          {'0', &Unpickler::load_pop},
      {'1', &Unpickler::load_pop_mark},      {'2', &Unpickler::load_dup},
      {'F', &Unpickler::load_float},         {'I', &Unpickler::load_int},
      {'J', &Unpickler::load_binint},        {'K', &Unpickler::load_binint1},
      {'L', &Unpickler::load_long},          {'M', &Unpickler::load_binint2},
      {'N', &Unpickler::load_none},          {'P', &Unpickler::load_persid},
      {'Q', &Unpickler::load_binpersid},     {'R', &Unpickler::load_reduce},
      {'S', &Unpickler::load_string},        {'T', &Unpickler::load_binstring},
      {'U', &Unpickler::load_short_binstring}, {'V', &Unpickler::load_unicode},
      {'X', &Unpickler::load_binunicode},    {'a', &Unpickler::load_append},
      {'b', &Unpickler::load_build},         {'c', &Unpickler::load_global},
      {'d', &Unpickler::load_dict},          {'}', &Unpickler::load_empty_dict},
      {'e', &Unpickler::load_appends},       {'g', &Unpickler::load_get},
      {'h', &Unpickler::load_binget},        {'i', &Unpickler::load_inst},
      {'j', &Unpickler::load_long_binget},   {'l', &Unpickler::load_list},
      {']', &Unpickler::load_empty_list},    {'o', &Unpickler::load_obj},
      {'p', &Unpickler::load_put},           {'q', &Unpickler::load_binput},
      {'r', &Unpickler::load_long_binput},   {'s', &Unpickler::load_setitem},
      {'t', &Unpickler::load_tuple},         {')', &Unpickler::load_empty_tuple},
      {'u', &Unpickler::load_setitems},      {'G', &Unpickler::load_binfloat},
      // protocol 2
      {0x80, &Unpickler::load_proto},        {0x81, &Unpickler::load_newobj},
      {0x82, &Unpickler::load_ext},          {0x83, &Unpickler::load_ext},
      {0x84, &Unpickler::load_ext},          {0x85, &Unpickler::load_tuple1},
      {0x86, &Unpickler::load_tuple2},       {0x87, &Unpickler::load_tuple3},
      {0x88, &Unpickler::load_true},         {0x89, &Unpickler::load_false},
      {0x8a, &Unpickler::load_long1},        {0x8b, &Unpickler::load_long4},
      // protocol 3
      {'B', &Unpickler::load_binbytes},      {'C', &Unpickler::load_short_binbytes},
      // protocol 4
      {0x8c, &Unpickler::load_short_binunicode}, {0x8d, &Unpickler::load_binunicode8},
      {0x8e, &Unpickler::load_binbytes8},    {0x8f, &Unpickler::load_empty_set},
      {0x90, &Unpickler::load_additems},     {0x91, &Unpickler::load_frozenset},
      {0x92, &Unpickler::load_newobj_ex},    {0x93, &Unpickler::load_stack_global},
      {0x94, &Unpickler::load_memoize},      {0x95, &Unpickler::load_frame},
    };
    std::array<Step, 256> table{};
    for (const Opcode& opcode : kOpcodes) table[opcode.code] = opcode.step;
    return table;
  }

  void execute(std::uint8_t opcode) {
    if (const Step step = kDispatch[opcode]) {
      (this->*step)();
      return;
    }
    static constexpr char kHex[] = "0123456789abcdef";
    error(std::string("unknown pickle opcode 0x") + kHex[opcode >> 4] + kHex[opcode & 15]);
  }

  std::span<const std::byte> bytes_;
  const UnpicklePolicy& policy_;
  std::string_view where_;
  std::size_t pos_ = 0;
  std::size_t opcode_offset_ = 0;
  PickleGraph graph_;
  std::vector<PickleRef> stack_;
  std::vector<std::size_t> marks_;
  std::unordered_map<std::uint64_t, PickleRef> memo_;
  std::size_t payload_ = 0;
};

const std::array<Unpickler::Step, 256> Unpickler::kDispatch = Unpickler::dispatch_table();

PickleGraph unpickle(std::span<const std::byte> bytes, const UnpicklePolicy& policy,
                     std::string_view where) {
  return Unpickler(bytes, policy, where).run();
}

PickleGraph unpickle_prefix(std::span<const std::byte> bytes, const UnpicklePolicy& policy,
                            std::string_view where, std::size_t& consumed) {
  Unpickler unpickler(bytes, policy, where);
  PickleGraph graph = unpickler.run();
  consumed = unpickler.consumed();
  return graph;
}

}  // namespace smplsynth::io
