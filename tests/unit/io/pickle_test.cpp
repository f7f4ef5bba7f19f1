// Tests for smplsynth/io/pickle.hpp on hand-assembled pickles. The opcode bytes follow Python's
// Lib/pickle.py and Lib/pickletools.py (whose `dis` was used to check them while writing these
// tests; nothing here needs Python to run). Literals that Python itself wrote are marked.
#include "smplsynth/io/pickle.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/core/error.hpp"
#include "smplsynth/io/numpy_pickle.hpp"
#include "support/pickle_bytes.hpp"
#include "support/test_data.hpp"

namespace smplsynth::io {
namespace {

using smplsynth::testing::as_span;
using smplsynth::testing::throws_error_with;

constexpr std::string_view kPickleWhere = "test.pkl";

// -- assembling pickles ------------------------------------------------------------------------

using namespace smplsynth::testing::pickle_bytes;

UnpicklePolicy no_globals() {
  return UnpicklePolicy{};
}
UnpicklePolicy allowing(std::vector<std::string> globals) {
  UnpicklePolicy policy;
  policy.allowed_globals = std::move(globals);
  return policy;
}

PickleGraph load(const std::string& bytes, const UnpicklePolicy& policy = no_globals()) {
  return unpickle(as_span(bytes), policy, kPickleWhere);
}

// A Python-like rendering of the graph, for compact assertions. Bytes print as b'...', text as
// '...', objects as <class args state=...>; a container met again inside itself prints as "...".
class Repr {
 public:
  explicit Repr(const PickleGraph& graph) : graph_(graph) {}
  std::string operator()(PickleRef ref) {
    if (open_.contains(ref)) return "...";
    const PickleObject& o = graph_.at(ref);
    switch (o.kind) {
      case PickleKind::kNone:
        return "None";
      case PickleKind::kBool:
        return o.boolean ? "True" : "False";
      case PickleKind::kInt:
        return std::to_string(o.integer);
      case PickleKind::kFloat: {
        char text[40];
        std::snprintf(text, sizeof text, "%.17g", o.real);
        return text;
      }
      case PickleKind::kBytes:
        return "b" + quoted(o.text);
      case PickleKind::kText:
        return quoted(o.text);
      case PickleKind::kGlobal:
        return o.text;
      default:
        break;
    }
    open_.insert(ref);
    std::string out;
    switch (o.kind) {
      case PickleKind::kTuple:
        out = "(" + join(o.items) + (o.items.size() == 1 ? ",)" : ")");
        break;
      case PickleKind::kList:
        out = "[" + join(o.items) + "]";
        break;
      case PickleKind::kSet:
        out = o.items.empty() ? "set()" : "{" + join(o.items) + "}";
        break;
      case PickleKind::kDict:
        out = "{" + join_pairs(o.items) + "}";
        break;
      case PickleKind::kPersistentId:
        out = "persid(" + join(o.items) + ")";
        break;
      case PickleKind::kObject:
        out = "<" + (*this)(o.callable) + " " + (*this)(o.arguments);
        if (!o.items.empty()) out += " items=[" + join(o.items) + "]";
        if (o.state != kNoPickleRef) out += " state=" + (*this)(o.state);
        out += ">";
        break;
      default:
        out = "?";
    }
    open_.erase(ref);
    return out;
  }

 private:
  static std::string quoted(std::string_view text) {
    std::string out = "'";
    for (const char c : text) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '\'' || c == '\\') {
        out += '\\';
        out += c;
      } else if (u < 0x20 || u == 0x7f) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "\\x%02x", u);
        out += hex;
      } else {
        out += c;  // UTF-8 and latin-1 bytes pass through
      }
    }
    return out + "'";
  }
  std::string join(const std::vector<PickleRef>& items) {
    std::string out;
    for (std::size_t i = 0; i < items.size(); ++i)
      out += (i ? ", " : "") + (*this)(items[i]);
    return out;
  }
  std::string join_pairs(const std::vector<PickleRef>& items) {
    std::string out;
    for (std::size_t i = 0; i + 1 < items.size(); i += 2)
      out += (i ? ", " : "") + (*this)(items[i]) + ": " + (*this)(items[i + 1]);
    return out;
  }
  const PickleGraph& graph_;
  std::set<PickleRef> open_;
};

std::string repr(const PickleGraph& graph) {
  return Repr(graph)(graph.root());
}
std::string repr_of(const std::string& bytes, const UnpicklePolicy& policy = no_globals()) {
  return repr(load(bytes, policy));
}

// -- protocol 0: text opcodes --------------------------------------------------------------------

TEST(PickleProtocol0, Integers) {
  EXPECT_EQ(repr_of("I42\n."), "42");
  EXPECT_EQ(repr_of("I-7\n."), "-7");
  EXPECT_EQ(repr_of("I+7\n."), "7");
  EXPECT_EQ(repr_of("I01\n."), "True");  // Python 2 spelled the bools this way
  EXPECT_EQ(repr_of("I00\n."), "False");
  EXPECT_EQ(repr_of("I9223372036854775807\n."), "9223372036854775807");
  EXPECT_EQ(repr_of("L12345678901234L\n."), "12345678901234");  // Python 2 long
  EXPECT_EQ(repr_of("L-5\n."), "-5");                           // Python 3 spelling
  EXPECT_EQ(repr_of("L-9223372036854775808L\n."), "-9223372036854775808");
  EXPECT_EQ(load("I42\n.").at(load("I42\n.").root()).kind, PickleKind::kInt);
}

TEST(PickleProtocol0, Floats) {
  EXPECT_EQ(repr_of("F1.5\n."), "1.5");
  EXPECT_EQ(repr_of("F-2.25e3\n."), "-2250");
  EXPECT_EQ(repr_of("F0\n."), "0");
  const PickleGraph graph = load("F0.10000000000000001\n.");
  EXPECT_EQ(graph.at(graph.root()).real, 0.1);
  EXPECT_TRUE(throws_error_with([] { load("F1.5x\n."); }, {kPickleWhere, "offset 0", "float"}));
  EXPECT_TRUE(throws_error_with([] { load("F\n."); }, {kPickleWhere, "offset 0", "float"}));
}

TEST(PickleProtocol0, StringWithEscapes) {
  // Python 2's repr of "a'b\nA\\": the loader undoes \' \n \x41 and \\.
  EXPECT_EQ(repr_of("S'a\\'b\\n\\x41\\\\'\n."), "b'a\\'b\\x0aA\\\\'");
  EXPECT_EQ(repr_of("S\"it's\"\n."), "b'it\\'s'");
  EXPECT_EQ(repr_of("S'tab\\there\\r\\x00!'\n."), "b'tab\\x09here\\x0d\\x00!'");
  EXPECT_EQ(repr_of("S''\n."), "b''");
  const PickleGraph graph = load("S'\\xff\\x80'\n.");
  EXPECT_EQ(graph.at(graph.root()).text, std::string("\xff\x80", 2));
  EXPECT_EQ(graph.at(graph.root()).kind, PickleKind::kBytes);
  for (const char* bad :
       {"Sabc\n.", "S'abc\n.", "S'abc\"\n.", "S'\\x4'\n.", "S'\\xzz'\n.", "S'\n."})
    EXPECT_TRUE(throws_error_with([&] { load(bad); }, {kPickleWhere, "offset 0"})) << bad;
}

TEST(PickleProtocol0, UnicodeWithEscapes) {
  const PickleGraph graph = load("Vcaf\\u00e9 \\u20ac \\U0001f600\n.");
  EXPECT_EQ(graph.at(graph.root()).kind, PickleKind::kText);
  EXPECT_EQ(graph.at(graph.root()).text, "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80");
  // Other bytes are latin-1 code points (Python 3 wrote this: pickle.dumps('\xe9', protocol=0)).
  const PickleGraph latin = load("V\xe9\np0\n.");
  EXPECT_EQ(latin.at(latin.root()).text, "\xc3\xa9");
  EXPECT_EQ(repr_of("Va'b\\u000a\n."), "'a\\'b\\x0a'");
  EXPECT_EQ(repr_of("V\n."), "''");
  EXPECT_TRUE(throws_error_with([] { load("V\\u12\n."); }, {kPickleWhere, "offset 0"}));
  EXPECT_TRUE(throws_error_with([] { load("V\\u12zz\n."); }, {kPickleWhere, "offset 0"}));
  EXPECT_TRUE(throws_error_with([] { load("V\\U00110000\n."); }, {kPickleWhere, "offset 0"}));
}

TEST(PickleProtocol0, ContainersAndMemo) {
  EXPECT_EQ(repr_of("(I1\nI2\nl."), "[1, 2]");
  EXPECT_EQ(repr_of("(I1\nS'x'\nt."), "(1, b'x')");
  EXPECT_EQ(repr_of("(t."), "()");
  EXPECT_EQ(repr_of("(S'a'\nI1\nS'b'\nI2\nd."), "{b'a': 1, b'b': 2}");
  EXPECT_EQ(repr_of("(dp0\nS'k'\np1\nI5\ns."), "{b'k': 5}");
  EXPECT_EQ(repr_of("(lp0\nI1\naI2\na."), "[1, 2]");
  // PUT then GET pushes the very same object again.
  const PickleGraph graph = load("(I1\np0\ng0\nl.");
  const PickleObject& list = graph.at(graph.root());
  ASSERT_EQ(list.items.size(), 2u);
  EXPECT_EQ(list.items[0], list.items[1]);
  // Python 3 wrote this: pickle.dumps({'a': [1, 2.5, 'x', '\xe9'], 'b': (None, True)}, protocol=0)
  const std::string python =
      "(dp0\nVa\np1\n(lp2\nI1\naF2.5\naVx\np3\naV\xe9\np4\nasVb\np5\n(NI01\ntp6\ns.";
  EXPECT_EQ(repr_of(python), "{'a': [1, 2.5, 'x', '\xc3\xa9'], 'b': (None, True)}");
  EXPECT_TRUE(throws_error_with([] { load("(I1\nd."); }, {kPickleWhere, "odd"}));
  EXPECT_TRUE(throws_error_with([] { load("I1\np0\ngx\n."); }, {kPickleWhere, "offset 6"}));
}

TEST(PickleProtocol0, Inst) {
  // An old-style instance as Python 2 wrote it: INST names the class, BUILD sets its __dict__.
  const UnpicklePolicy policy = allowing({"mymod.MyClass"});
  EXPECT_EQ(repr_of("(imymod\nMyClass\np0\n(dp1\nS'a'\nI1\nsb.", policy),
            "<mymod.MyClass () state={b'a': 1}>");
  EXPECT_EQ(repr_of("(I1\nI2\nimymod\nMyClass\n.", policy), "<mymod.MyClass (1, 2)>");
  const PickleGraph graph = load("(imymod\nMyClass\n.", policy);
  EXPECT_EQ(graph.class_name(graph.root()), "mymod.MyClass");
  // INST's class is checked against the policy like any global.
  EXPECT_TRUE(
      throws_error_with([] { load("(ios\nsystem\n."); }, {kPickleWhere, "offset 1", "'os.system'"}));
  // OBJ: class and arguments above a mark.
  EXPECT_EQ(repr_of("(cmymod\nMyClass\nI3\no.", policy), "<mymod.MyClass (3,)>");
  EXPECT_TRUE(throws_error_with([] { load("(I3\no."); }, {kPickleWhere, "OBJ"}));
}

TEST(PickleProtocol0, CopyRegReconstructor) {
  // Python 3 wrote this (protocol 0, an instance of a plain class with o.a = 1).
  const std::string python =
      "ccopy_reg\n_reconstructor\np0\n(cmymod\nMyClass\np1\nc__builtin__\nobject\np2\nNtp3\n"
      "Rp4\n(dp5\nVa\np6\nI1\nsb.";
  const UnpicklePolicy policy =
      allowing({"mymod.MyClass", "copyreg._reconstructor", "builtins.object"});
  const PickleGraph graph = load(python, policy);
  EXPECT_EQ(graph.class_name(graph.root()), "mymod.MyClass");  // not "_reconstructor"
  EXPECT_EQ(repr(graph), "<mymod.MyClass () state={'a': 1}>");
  const auto a = graph.find(graph.at(graph.root()).state, "a");
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(graph.at(*a).integer, 1);
}

// -- protocol 2 ----------------------------------------------------------------------------------

TEST(PickleProtocol2, BinaryIntegers) {
  EXPECT_EQ(repr_of(proto(2) + binint1(255) + "."), "255");
  EXPECT_EQ(repr_of(proto(2) + binint2(65535) + "."), "65535");
  EXPECT_EQ(repr_of(proto(2) + binint(-1) + "."), "-1");
  EXPECT_EQ(repr_of(proto(2) + binint(std::numeric_limits<std::int32_t>::min()) + "."),
            "-2147483648");
  EXPECT_EQ(repr_of(proto(2) + binint(123456789) + "."), "123456789");
}

TEST(PicklePrefix, StopsAtStopAndSaysWhere) {
  // PyTorch's legacy checkpoints are pickles in a row: each one ends at its STOP.
  const std::string first = proto(2) + binint2(1001) + ".";
  const std::string bytes = first + proto(2) + binint1(7) + "." + "raw bytes";
  std::size_t consumed = 0;
  const PickleGraph one = unpickle_prefix(as_span(bytes), no_globals(), kPickleWhere, consumed);
  EXPECT_EQ(one.at(one.root()).integer, 1001);
  ASSERT_EQ(consumed, first.size());
  const PickleGraph two =
      unpickle_prefix(as_span(bytes).subspan(consumed), no_globals(), kPickleWhere, consumed);
  EXPECT_EQ(two.at(two.root()).integer, 7);
  EXPECT_EQ(consumed, 5u);
}

TEST(PickleProtocol2, Long1AndLong4) {
  const std::string long1 = byte(0x8a);
  EXPECT_EQ(repr_of(proto(2) + long1 + byte(1) + byte(0xff) + "."), "-1");
  EXPECT_EQ(repr_of(proto(2) + long1 + byte(2) + byte(0x00) + byte(0xff) + "."), "-256");
  EXPECT_EQ(repr_of(proto(2) + long1 + byte(2) + byte(0xff) + byte(0x00) + "."), "255");
  EXPECT_EQ(repr_of(proto(2) + long1 + byte(0) + "."), "0");  // Python writes 0 as LONG1 0
  EXPECT_EQ(repr_of(proto(2) + long1 + byte(8) + le(0, 7) + byte(0x80) + "."),
            "-9223372036854775808");
  EXPECT_EQ(repr_of(proto(2) + long1 + byte(8) + le(~0ull >> 1, 8) + "."), "9223372036854775807");
  // pickle.dumps(2**40, 2): LONG1 with 6 bytes.
  EXPECT_EQ(repr_of(proto(2) + long1 + byte(6) + le(1ull << 40, 6) + "."), "1099511627776");
  EXPECT_EQ(repr_of(proto(2) + byte(0x8b) + le(1, 4) + byte(0xfe) + "."), "-2");  // LONG4
}

TEST(PickleProtocol2, BinFloat) {
  // BINFLOAT is a big-endian IEEE double: 1.5 = 3f f8 00 00 00 00 00 00.
  EXPECT_EQ(repr_of(proto(2) + "G" + byte(0x3f) + byte(0xf8) + le(0, 6) + "."), "1.5");
  EXPECT_EQ(repr_of(proto(2) + "G" + byte(0xc0) + byte(0x04) + le(0, 6) + "."), "-2.5");
}

TEST(PickleProtocol2, StringsAndText) {
  EXPECT_EQ(repr_of(proto(2) + short_binstring("abc") + "."), "b'abc'");
  EXPECT_EQ(repr_of(proto(2) + binstring(std::string(300, 'z')) + "."),
            "b'" + std::string(300, 'z') + "'");
  const PickleGraph text = load(proto(2) + binunicode("\xc3\xa9t\xc3\xa9") + ".");
  EXPECT_EQ(text.at(text.root()).kind, PickleKind::kText);
  EXPECT_EQ(text.at(text.root()).text, "\xc3\xa9t\xc3\xa9");
  EXPECT_EQ(repr_of(proto(4) + short_binunicode("hi") + "."), "'hi'");
  EXPECT_EQ(repr_of(proto(3) + "C" + byte(2) + "ok" + "."), "b'ok'");        // SHORT_BINBYTES
  EXPECT_EQ(repr_of(proto(3) + "B" + le(3, 4) + "raw" + "."), "b'raw'");     // BINBYTES
  EXPECT_EQ(repr_of(proto(4) + byte(0x8e) + le(1, 8) + "!" + "."), "b'!'");  // BINBYTES8
  EXPECT_EQ(repr_of(proto(4) + byte(0x8d) + le(1, 8) + "?" + "."), "'?'");   // BINUNICODE8
  // string_value sees both kinds.
  EXPECT_EQ(text.string_value(text.root()), std::optional<std::string_view>("\xc3\xa9t\xc3\xa9"));
}

TEST(PickleProtocol2, TuplesAndBools) {
  EXPECT_EQ(repr_of(proto(2) + ")" + "."), "()");
  EXPECT_EQ(repr_of(proto(2) + binint1(1) + kTuple1 + "."), "(1,)");
  EXPECT_EQ(repr_of(proto(2) + binint1(1) + binint1(2) + kTuple2 + "."), "(1, 2)");
  EXPECT_EQ(repr_of(proto(2) + kNewTrue + kNewFalse + "N" + kTuple3 + "."), "(True, False, None)");
  // TUPLE2 takes the top two in order, leaving the rest.
  EXPECT_EQ(repr_of(proto(2) + binint1(1) + binint1(2) + binint1(3) + kTuple2 + kTuple2 + "."),
            "(1, (2, 3))");
}

TEST(PickleProtocol2, DictsListsAndSets) {
  EXPECT_EQ(repr_of(proto(2) + "}" + binput(0) + "(" + short_binstring("a") + binint1(1) +
                    short_binstring("b") + binint1(2) + "u."),
            "{b'a': 1, b'b': 2}");
  EXPECT_EQ(repr_of(proto(2) + "}" + short_binstring("k") + "N" + "s."), "{b'k': None}");
  EXPECT_EQ(repr_of(proto(2) + "]" + binput(0) + "(" + binint1(1) + binint1(2) + binint1(3) + "e."),
            "[1, 2, 3]");
  EXPECT_EQ(repr_of(proto(2) + "](e."), "[]");
  EXPECT_EQ(repr_of(proto(4) + byte(0x8f) + "(" + binint1(1) + binint1(2) + byte(0x90) + "."),
            "{1, 2}");
  EXPECT_EQ(repr_of(proto(4) + "(" + binint1(7) + byte(0x91) + "."), "{7}");  // FROZENSET
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "}(K" + byte(1) + "u."); }, {kPickleWhere, "odd"}));
  EXPECT_TRUE(
      throws_error_with([] { load(proto(2) + ")N" + "a."); }, {kPickleWhere, "offset 4", "APPEND"}));
  EXPECT_TRUE(
      throws_error_with([] { load(proto(2) + "]NN" + "s."); }, {kPickleWhere, "offset 5", "SETITEM"}));
  EXPECT_TRUE(
      throws_error_with([] { load(proto(4) + "](N" + byte(0x90) + "."); }, {kPickleWhere, "ADDITEMS"}));
}

TEST(PickleProtocol2, MemoSharesOneObject) {
  const PickleGraph graph =
      load(proto(2) + "(" + short_binstring("abc") + binput(1) + binget(1) + binget(1) + "t.");
  const PickleObject& tuple = graph.at(graph.root());
  ASSERT_EQ(tuple.items.size(), 3u);
  EXPECT_EQ(tuple.items[0], tuple.items[1]);
  EXPECT_EQ(tuple.items[1], tuple.items[2]);
  EXPECT_EQ(repr(graph), "(b'abc', b'abc', b'abc')");
  // LONG_BINPUT / LONG_BINGET with a 4-byte index, and MEMOIZE (protocol 4).
  const PickleGraph wide = load(proto(2) + "]" + long_binput(70000) + long_binget(70000) + "a.");
  EXPECT_EQ(wide.at(wide.root()).items.at(0), wide.root());
  const PickleGraph memoize = load(proto(4) + "N" + byte(0x94) + "0" + binget(0) + ".");
  EXPECT_EQ(repr(memoize), "None");
  // A later PUT to the same index replaces the entry.
  EXPECT_EQ(repr_of(proto(2) + binint1(1) + binput(0) + binint1(2) + binput(0) + binget(0) +
                    kTuple3 + "."),
            "(1, 2, 2)");
}

TEST(PickleProtocol2, StackOpcodes) {
  EXPECT_EQ(repr_of(proto(2) + binint1(1) + binint1(2) + "0" + "."), "1");    // POP
  EXPECT_EQ(repr_of(proto(2) + binint1(1) + "(NN1" + "."), "1");              // POP_MARK
  EXPECT_EQ(repr_of(proto(2) + binint1(9) + "2" + kTuple2 + "."), "(9, 9)");  // DUP
  // FRAME (protocol 4) is only a length hint.
  EXPECT_EQ(repr_of(proto(4) + byte(0x95) + le(2, 8) + "N."), "None");
}

TEST(PickleProtocol2, NewObjAndBuild) {
  const std::string bytes = proto(2) + global("chumpy.ch", "Ch") + binput(0) + ")" + kNewObj +
                            binput(1) + "}" + binput(2) + short_binstring("x") + binint1(5) + "sb.";
  const PickleGraph graph = load(bytes, smpl_pickle_policy());
  EXPECT_EQ(graph.class_name(graph.root()), "chumpy.ch.Ch");
  EXPECT_EQ(repr(graph), "<chumpy.ch.Ch () state={b'x': 5}>");
  const PickleObject& object = graph.at(graph.root());
  EXPECT_EQ(object.kind, PickleKind::kObject);
  const auto x = graph.find(object.state, "x");
  ASSERT_TRUE(x.has_value());
  EXPECT_EQ(graph.at(*x).integer, 5);
  EXPECT_EQ(graph.string_keys(object.state), (std::vector<std::string>{"x"}));
  // Python 3 wrote this: an instance with o.a = 1, protocol 2.
  const std::string python = proto(2) + global("mymod", "MyClass") + binput(0) + ")" + kNewObj +
                             binput(1) + "}" + binput(2) + binunicode("a") + binput(3) +
                             binint1(1) + "sb.";
  EXPECT_EQ(repr_of(python, allowing({"mymod.*"})), "<mymod.MyClass () state={'a': 1}>");
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "N)" + kNewObj + "."); },
                                {kPickleWhere, "offset 4", "NEWOBJ"}));
  EXPECT_TRUE(throws_error_with(
      [&] { load(proto(2) + global("chumpy", "Ch") + "N" + kNewObj + ".", smpl_pickle_policy()); },
      {kPickleWhere, "NEWOBJ", "tuple"}));
}

TEST(PickleProtocol2, CodecsEncodeGivesBytes) {
  // Python 3 wrote this: pickle.dumps(b'\xe9a', protocol=2).
  const std::string python = proto(2) + global("_codecs", "encode") + binput(0) +
                             binunicode(
                                 "\xc3\xa9"
                                 "a") +
                             binput(1) + binunicode("latin1") + binput(2) + kTuple2 + binput(3) +
                             "R" + binput(4) + ".";
  const PickleGraph graph = load(python, smpl_pickle_policy());
  EXPECT_EQ(graph.at(graph.root()).kind, PickleKind::kBytes);
  EXPECT_EQ(graph.at(graph.root()).text,
            "\xe9"
            "a");
  // Code points above 255 cannot be latin-1 bytes.
  EXPECT_TRUE(throws_error_with(
      [] {
        load(proto(2) + global("_codecs", "encode") + binunicode("\xe2\x82\xac") +
                 binunicode("latin1") + kTuple2 + "R.",
             smpl_pickle_policy());
      },
      {kPickleWhere, "latin-1"}));
  EXPECT_TRUE(throws_error_with(
      [] {
        load(proto(2) + global("_codecs", "encode") + binunicode("a") + binunicode("utf-8") +
                 kTuple2 + "R.",
             smpl_pickle_policy());
      },
      {kPickleWhere, "_codecs.encode"}));
  // builtins.bytes() is the empty bytes object (Python 3 at protocol 2).
  const PickleGraph empty =
      load(proto(2) + global("__builtin__", "bytes") + ")R.", smpl_pickle_policy());
  EXPECT_EQ(empty.at(empty.root()).kind, PickleKind::kBytes);
  EXPECT_EQ(empty.at(empty.root()).text, "");
}

TEST(PickleProtocol2, SetFromList) {
  // Python 3 wrote this: pickle.dumps({1, 2}, protocol=2).
  const std::string python = proto(2) + global("__builtin__", "set") + binput(0) + "]" + binput(1) +
                             "(" + binint1(1) + binint1(2) + "e" + kTuple1 + binput(2) + "R" +
                             binput(3) + ".";
  const PickleGraph graph = load(python, smpl_pickle_policy());
  EXPECT_EQ(graph.at(graph.root()).kind, PickleKind::kSet);
  EXPECT_EQ(repr(graph), "{1, 2}");
  EXPECT_EQ(repr_of(proto(2) + global("__builtin__", "set") + ")R.", smpl_pickle_policy()),
            "set()");
  EXPECT_EQ(
      repr_of(proto(2) + global("builtins", "frozenset") + "](K" + byte(4) + "e" + kTuple1 + "R.",
              smpl_pickle_policy()),
      "{4}");
  EXPECT_TRUE(throws_error_with(
      [] {
        load(proto(2) + global("__builtin__", "set") + "N" + kTuple1 + "R.", smpl_pickle_policy());
      },
      {kPickleWhere, "set"}));
}

TEST(PickleProtocol2, ReduceOfOtherCallablesIsRecordedNotCalled) {
  const UnpicklePolicy policy = allowing({"mymod.make"});
  EXPECT_EQ(repr_of(proto(2) + global("mymod", "make") + binint1(1) + kTuple1 + "R.", policy),
            "<mymod.make (1,)>");
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "N)R."); }, {kPickleWhere, "offset 4", "REDUCE"}));
  EXPECT_TRUE(throws_error_with([&] { load(proto(2) + global("mymod", "make") + "NR.", policy); },
                                {kPickleWhere, "REDUCE", "tuple"}));
}

// -- globals and the policy ----------------------------------------------------------------------

TEST(PickleGlobals, RefusedWithTheirName) {
  EXPECT_TRUE(throws_error_with([] { load(global("os", "system") + "."); },
                                {kPickleWhere, "offset 0", "global 'os.system' is not allowed"}));
  EXPECT_TRUE(throws_error_with(
      [] {
        load(proto(2) + global("posix", "system") + binunicode("echo hi") + kTuple1 + "R.",
             smpl_pickle_policy());
      },
      {kPickleWhere, "offset 2", "global 'posix.system' is not allowed"}));
  EXPECT_TRUE(throws_error_with(
      [] { load(proto(2) + global("__builtin__", "eval") + ".", smpl_pickle_policy()); },
      {kPickleWhere, "'builtins.eval'"}));
  EXPECT_TRUE(throws_error_with(
      [] { load(proto(2) + global("subprocess", "Popen") + ".", smpl_pickle_policy()); },
      {kPickleWhere, "'subprocess.Popen'"}));
  // STACK_GLOBAL (protocol 4) is checked the same way.
  EXPECT_TRUE(throws_error_with(
      [] {
        load(proto(4) + short_binunicode("os") + short_binunicode("system") + kStackGlobal + ".",
             smpl_pickle_policy());
      },
      {kPickleWhere, "offset 14", "'os.system'"}));
  EXPECT_EQ(repr_of(proto(4) + short_binunicode("chumpy.ch") + short_binunicode("Ch") +
                        kStackGlobal + ".",
                    smpl_pickle_policy()),
            "chumpy.ch.Ch");
  EXPECT_TRUE(throws_error_with([] { load(proto(4) + "NN" + kStackGlobal + "."); },
                                {kPickleWhere, "STACK_GLOBAL"}));
}

TEST(PickleGlobals, WildcardCoversAModuleAndItsSubmodules) {
  const UnpicklePolicy policy = smpl_pickle_policy();  // holds "chumpy.*"
  EXPECT_EQ(repr_of(global("chumpy.ch", "Ch") + ".", policy), "chumpy.ch.Ch");
  EXPECT_EQ(repr_of(global("chumpy.ch_ops", "add") + ".", policy), "chumpy.ch_ops.add");
  EXPECT_EQ(repr_of(global("chumpy", "Ch") + ".", policy), "chumpy.Ch");
  EXPECT_EQ(repr_of(global("chumpy.reordering", "Select") + ".", policy),
            "chumpy.reordering.Select");
  // The wildcard ends at a dot boundary.
  EXPECT_TRUE(throws_error_with([&] { load(global("chumpyevil", "Ch") + ".", policy); },
                                {"'chumpyevil.Ch'"}));
  // An exact entry allows that name only.
  EXPECT_TRUE(
      throws_error_with([&] { load(global("numpy", "load") + ".", policy); }, {"'numpy.load'"}));
  EXPECT_EQ(repr_of(global("numpy", "dtype") + ".", policy), "numpy.dtype");
}

TEST(PickleGlobals, Python2NamesAreMapped) {
  const UnpicklePolicy policy = allowing({"builtins.set", "copyreg._reconstructor"});
  EXPECT_EQ(repr_of(global("__builtin__", "set") + ".", policy), "builtins.set");
  EXPECT_EQ(repr_of(global("builtins", "set") + ".", policy), "builtins.set");
  EXPECT_EQ(repr_of(global("copy_reg", "_reconstructor") + ".", policy), "copyreg._reconstructor");
  // Only whole module names are renamed.
  EXPECT_TRUE(throws_error_with([&] { load(global("__builtin__x", "set") + ".", policy); },
                                {"'__builtin__x.set'"}));
}

TEST(PickleGlobals, ModuleAliasesAreApplied) {
  const UnpicklePolicy policy = smpl_pickle_policy();
  EXPECT_EQ(repr_of(global("numpy._core.multiarray", "_reconstruct") + ".", policy),
            "numpy.core.multiarray._reconstruct");
  EXPECT_EQ(repr_of(global("scipy.sparse._csc", "csc_matrix") + ".", policy),
            "scipy.sparse.csc.csc_matrix");
  EXPECT_TRUE(throws_error_with([&] { load(global("numpy._corex", "thing") + ".", policy); },
                                {"'numpy._corex.thing'"}));
  UnpicklePolicy custom = allowing({"new.place.Thing"});
  custom.module_aliases = {{"old.place", "new.place"}};
  EXPECT_EQ(repr_of(global("old.place", "Thing") + ".", custom), "new.place.Thing");
  EXPECT_TRUE(throws_error_with([&] { load(global("old.placed", "Thing") + ".", custom); },
                                {"'old.placed.Thing'"}));
}

TEST(PickleGlobals, NoGlobalsAllowedByDefault) {
  EXPECT_TRUE(throws_error_with([] { load(global("chumpy.ch", "Ch") + "."); },
                                {"'chumpy.ch.Ch' is not allowed"}));
}

// -- errors, with offsets ------------------------------------------------------------------------

TEST(PickleErrors, UnknownOpcodeNamesItsHex) {
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + binint1(1) + byte(0xff) + "."); },
                                {kPickleWhere, "offset 4", "0xff"}));
  EXPECT_TRUE(throws_error_with([] { load(op('N', byte(0x01))); }, {kPickleWhere, "offset 1", "0x01"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + byte(0x82) + byte(1) + "."); },
                                {kPickleWhere, "offset 2", "EXT"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(5) + "N."); }, {kPickleWhere, "offset 0", "protocol 5"}));
}

TEST(PickleErrors, TruncatedInput) {
  EXPECT_TRUE(throws_error_with([] { load(""); }, {kPickleWhere, "offset 0", "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "J" + byte(1) + byte(2)); },
                                {kPickleWhere, "offset 2", "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + binint1(1)); },
                                {kPickleWhere, "offset 4", "truncated"}));  // no STOP
  EXPECT_TRUE(throws_error_with([] { load("I12"); }, {kPickleWhere, "offset 0", "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load(byte(0x80)); }, {kPickleWhere, "offset 0", "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load("cos\nsys"); }, {kPickleWhere, "truncated"}));
}

TEST(PickleErrors, StackUnderflow) {
  EXPECT_TRUE(throws_error_with([] { load("0."); }, {kPickleWhere, "offset 0", "stack underflow"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + kTuple1 + "."); },
                                {kPickleWhere, "offset 2", "stack underflow"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "N" + kTuple2 + "."); },
                                {kPickleWhere, "offset 3", "stack underflow"}));
  EXPECT_TRUE(
      throws_error_with([] { load(proto(2) + "2."); }, {kPickleWhere, "offset 2", "stack underflow"}));
  // Items below a MARK are out of reach until the mark is popped (as in Python's metastack).
  EXPECT_TRUE(
      throws_error_with([] { load(proto(2) + "](a."); }, {kPickleWhere, "offset 4", "stack underflow"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "Ne."); }, {kPickleWhere, "offset 3", "MARK"}));
  EXPECT_TRUE(throws_error_with([] { load("t."); }, {kPickleWhere, "offset 0", "MARK"}));
}

TEST(PickleErrors, StopNeedsExactlyOneItem) {
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + binint1(1) + binint1(2) + "."); },
                                {kPickleWhere, "offset 6", "STOP with 2 stack items"}));
  EXPECT_TRUE(
      throws_error_with([] { load("."); }, {kPickleWhere, "offset 0", "STOP with 0 stack items"}));
}

TEST(PickleErrors, UndefinedMemoKey) {
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + binget(5) + "."); },
                                {kPickleWhere, "offset 2", "memo key 5 is undefined"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + long_binget(123456) + "."); },
                                {kPickleWhere, "memo key 123456"}));
  EXPECT_TRUE(throws_error_with([] { load("g7\n."); }, {kPickleWhere, "offset 0", "memo key 7"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + binput(0) + "."); },
                                {kPickleWhere, "offset 2", "stack underflow"}));
}

TEST(PickleErrors, BuildOnANonObject) {
  EXPECT_TRUE(
      throws_error_with([] { load(proto(2) + "}}b."); }, {kPickleWhere, "offset 4", "BUILD on a dict"}));
  EXPECT_TRUE(
      throws_error_with([] { load(proto(2) + "]Nb."); }, {kPickleWhere, "offset 4", "BUILD on a list"}));
}

TEST(PickleErrors, PersistentIdsRefusedByDefault) {
  EXPECT_TRUE(throws_error_with([] { load("Pmy-id\n."); }, {kPickleWhere, "offset 0", "persistent id"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + binint1(1) + "Q."); },
                                {kPickleWhere, "offset 4", "persistent id"}));
  UnpicklePolicy policy;
  policy.allow_persistent_ids = true;
  EXPECT_EQ(repr_of("Pmy-id\n.", policy), "persid('my-id')");
  EXPECT_EQ(repr_of(proto(2) + binint1(1) + "Q.", policy), "persid(1)");
}

TEST(PickleErrors, IntegerWiderThan64Bits) {
  EXPECT_TRUE(throws_error_with([] { load("L99999999999999999999L\n."); },
                                {kPickleWhere, "offset 0", "wider than 64 bits"}));
  EXPECT_TRUE(
      throws_error_with([] { load("I9223372036854775808\n."); }, {kPickleWhere, "offset 0", "64 bits"}));
  EXPECT_TRUE(
      throws_error_with([] { load(proto(2) + byte(0x8a) + byte(9) + le(0, 8) + byte(1) + "."); },
                        {kPickleWhere, "offset 2", "wider than 64 bits"}));
  EXPECT_TRUE(throws_error_with(
      [] { load(proto(2) + byte(0x8b) + le(16, 4) + std::string(16, '\x7f') + "."); },
      {kPickleWhere, "offset 2", "64 bits"}));
  EXPECT_TRUE(throws_error_with([] { load("Iabc\n."); }, {kPickleWhere, "offset 0", "integer"}));
}

// -- memory and robustness -----------------------------------------------------------------------

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(PickleRobustness, MillionNestedListsByAppend) {
  // [[[...]]] one million deep: EMPTY_LIST a million times, then APPEND each into the one below.
  constexpr std::size_t kDepth = 1000000;
  const std::string bytes =
      proto(2) + std::string(kDepth, ']') + std::string(kDepth - 1, 'a') + ".";
  const auto start = std::chrono::steady_clock::now();
  try {
    const PickleGraph graph = load(bytes);
    const PickleObject& root = graph.at(graph.root());
    EXPECT_EQ(root.kind, PickleKind::kList);
    EXPECT_EQ(root.items.size(), 1u);
    EXPECT_EQ(graph.size(), kDepth);
  } catch (const Error&) {
    // Refusing is fine too; crashing or hanging is not.
  }
  EXPECT_LT(seconds_since(start), 10.0);
}

TEST(PickleRobustness, MillionNestedMarks) {
  // "((((...llll": a million MARKs, then LIST builds each list from the one above its mark.
  constexpr std::size_t kDepth = 1000000;
  const std::string bytes = std::string(kDepth, '(') + std::string(kDepth, 'l') + ".";
  const auto start = std::chrono::steady_clock::now();
  try {
    const PickleGraph graph = load(bytes);
    EXPECT_EQ(graph.at(graph.root()).kind, PickleKind::kList);
  } catch (const Error&) {
  }
  EXPECT_LT(seconds_since(start), 10.0);
  // Unclosed marks and an overfull stack are refused at STOP.
  EXPECT_TRUE(throws_error_with([&] { load(std::string(kDepth, '(') + "N."); }, {kPickleWhere}) ||
              load(std::string(kDepth, '(') + "N.").size() == 1);
  EXPECT_TRUE(throws_error_with([&] { load(proto(2) + "N" + std::string(kDepth, '2') + "."); },
                                {kPickleWhere, "STOP"}));
}

TEST(PickleRobustness, ListAppendedToItself) {
  const PickleGraph graph = load(proto(2) + "]" + binput(0) + binget(0) + "a.");
  const PickleObject& root = graph.at(graph.root());
  ASSERT_EQ(root.items.size(), 1u);
  EXPECT_EQ(root.items[0], graph.root());
  EXPECT_EQ(repr(graph), "[...]");
  // A dict holding itself, and a Ch whose state refers back to the Ch.
  const PickleGraph dict =
      load(proto(2) + "}" + binput(0) + short_binstring("self") + binget(0) + "s.");
  EXPECT_EQ(dict.find(dict.root(), "self"), std::optional<PickleRef>(dict.root()));
  const PickleGraph ch = load(proto(2) + global("chumpy.ch", "Ch") + ")" + kNewObj + binput(0) +
                                  "}" + short_binstring("x") + binget(0) + "sb.",
                              smpl_pickle_policy());
  EXPECT_TRUE(throws_error_with([&] { decode_ndarray(ch, ch.root(), "ch"); }, {"ch"}));
}

TEST(PickleRobustness, MaxObjectsLimit) {
  UnpicklePolicy policy;
  policy.max_objects = 10;
  std::string bytes = "(";
  for (int i = 0; i < 20; ++i)
    bytes += "N";
  bytes += "l.";
  EXPECT_TRUE(throws_error_with([&] { load(bytes, policy); }, {kPickleWhere, "more than 10 objects"}));
  policy.max_objects = 100;
  EXPECT_EQ(load(bytes, policy).size(), 21u);
}

TEST(PickleRobustness, LengthsClaimingMoreThanTheInput) {
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "U" + byte(255) + "abc."); },
                                {kPickleWhere, "offset 2", "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "T" + le(1u << 31, 4) + "abc."); },
                                {kPickleWhere, "offset 2", "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "T" + le(0xFFFFFFFFu, 4) + "."); },
                                {kPickleWhere, "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + "X" + le(1u << 31, 4) + "."); },
                                {kPickleWhere, "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(4) + byte(0x8e) + le(1ull << 63, 8) + "."); },
                                {kPickleWhere, "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(4) + byte(0x8d) + le(~0ull, 8) + "."); },
                                {kPickleWhere, "truncated"}));
  EXPECT_TRUE(throws_error_with([] { load(proto(2) + byte(0x8b) + le(1u << 31, 4) + "."); },
                                {kPickleWhere, "truncated"}));
}

// The bytes and container slots held by a graph: what an attacker can make us allocate.
std::size_t payload_bytes(const PickleGraph& graph) {
  std::size_t total = 0;
  for (PickleRef ref = 0; ref < graph.size(); ++ref)
    total += graph.at(ref).text.size() + graph.at(ref).items.size() * sizeof(PickleRef);
  return total;
}

// A generous bound on what an honest pickle needs: each input byte stands for at most a few
// bytes of payload; the slack covers small inputs.
constexpr std::size_t kAllowedPayload(std::size_t input_bytes) {
  return 64 * input_bytes + (std::size_t{1} << 20);
}

TEST(PickleRobustness, SetCopiesAreBoundedByTheInput) {
  // One list of 50,000 items (one byte each: DUP), then set(list) 1,000 times via the memo:
  // 56 KB of input. Copying the list into every set would hold 50 million slots (200 MB).
  std::string bytes = proto(2) + global("__builtin__", "set") + binput(0) + "0" + "]" + binput(1) +
                      "(N" + std::string(50000, '2') + "e0";
  for (int i = 0; i < 1000; ++i)
    bytes += binget(0) + binget(1) + kTuple1 + "R0";
  bytes += "N.";
  try {
    const PickleGraph graph = load(bytes, smpl_pickle_policy());
    EXPECT_LE(payload_bytes(graph), kAllowedPayload(bytes.size()))
        << "input " << bytes.size() << " bytes";
  } catch (const Error&) {
    // Refusing past a budget is the other correct answer.
  }
}

TEST(PickleRobustness, CodecsEncodeCopiesAreBoundedByTheInput) {
  // One 50,000-character text, encoded to bytes 1,000 times via the memo (57 KB of input).
  std::string bytes = proto(2) + global("_codecs", "encode") + binput(0) + "0" +
                      binunicode(std::string(50000, 'a')) + binput(1) + "0" + binunicode("latin1") +
                      binput(2) + "0";
  for (int i = 0; i < 1000; ++i)
    bytes += binget(0) + binget(1) + binget(2) + kTuple2 + "R0";
  bytes += "N.";
  try {
    const PickleGraph graph = load(bytes, smpl_pickle_policy());
    EXPECT_LE(payload_bytes(graph), kAllowedPayload(bytes.size()))
        << "input " << bytes.size() << " bytes";
  } catch (const Error&) {
  }
}

// -- the graph accessors
// ---------------------------------------------------------------------------

TEST(PickleGraph, AccessorsOnNonMatchingKinds) {
  const PickleGraph graph = load(proto(2) + "(" + short_binstring("a") + binint1(1) +
                                 binunicode("b") + binint1(2) + binint1(3) + binint1(4) + "d.");
  const PickleRef root = graph.root();
  EXPECT_EQ(graph.string_keys(root),
            (std::vector<std::string>{"a", "b"}));  // 3 is not a string key
  EXPECT_TRUE(graph.find(root, "a").has_value());
  EXPECT_TRUE(graph.find(root, "b").has_value());
  EXPECT_FALSE(graph.find(root, "c").has_value());
  EXPECT_EQ(graph.class_name(root), "");
  EXPECT_FALSE(graph.string_value(root).has_value());
  const PickleRef one = *graph.find(root, "a");
  EXPECT_FALSE(graph.find(one, "a").has_value());  // an int is not a dict
  EXPECT_EQ(to_string(PickleKind::kDict), "dict");
  EXPECT_EQ(to_string(PickleKind::kBytes), "bytes");
}

}  // namespace
}  // namespace smplsynth::io
