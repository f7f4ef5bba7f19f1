// A restricted unpickler: reads Python pickles (protocols 0–4) into an inert object graph.
//
// Nothing in a pickle is ever executed. A GLOBAL opcode names a class or function; only names on
// the policy's allow-list are accepted (any other is refused with its name), and even those are
// only recorded: REDUCE, NEWOBJ, INST and OBJ build a PickleObject that says "this callable with
// these arguments", and BUILD attaches the state. Interpreting such objects (a numpy array, a
// chumpy Ch, a scipy matrix) is the caller's job — see numpy_pickle.hpp.
//
// A few calls whose meaning is fixed by Python itself are evaluated here, because Python 3's
// protocol-2 pickles use them to spell plain values: _codecs.encode(text, 'latin1') (bytes),
// builtins.bytes() (empty bytes), builtins.set/frozenset(list), and copyreg._reconstructor(cls,
// base, state) (an instance of cls, as protocols 0 and 1 spell it).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "smplsynth/core/named_values.hpp"

namespace smplsynth::io {

// An object's index in its PickleGraph.
using PickleRef = std::uint32_t;
inline constexpr PickleRef kNoPickleRef = 0xFFFFFFFFu;

enum class PickleKind {
  kNone,
  kBool,
  kInt,  // fits int64
  kFloat,
  kBytes,  // a Python 2 str or Python 3 bytes: raw bytes (latin-1 semantics)
  kText,   // a unicode string, UTF-8
  kTuple,
  kList,
  kDict,
  kSet,
  kGlobal,        // a name from GLOBAL/STACK_GLOBAL: text = "module.name"
  kObject,        // callable(arguments), then state from BUILD
  kPersistentId,  // a persistent id (PERSID/BINPERSID); items[0] is the id object
};
inline constexpr std::array<NamedValue<PickleKind>, 13> kPickleKindNames{
    {{PickleKind::kNone, "None"},
     {PickleKind::kBool, "bool"},
     {PickleKind::kInt, "int"},
     {PickleKind::kFloat, "float"},
     {PickleKind::kBytes, "bytes"},
     {PickleKind::kText, "str"},
     {PickleKind::kTuple, "tuple"},
     {PickleKind::kList, "list"},
     {PickleKind::kDict, "dict"},
     {PickleKind::kSet, "set"},
     {PickleKind::kGlobal, "global"},
     {PickleKind::kObject, "object"},
     {PickleKind::kPersistentId, "persistent id"}}};
inline std::string_view to_string(PickleKind kind) {
  return name_of(kPickleKindNames, kind);
}

struct PickleObject {
  PickleKind kind = PickleKind::kNone;
  bool boolean = false;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string text{};              // kBytes, kText, kGlobal
  std::vector<PickleRef> items{};  // kTuple/kList/kSet: elements; kDict: key, value, key, value...
                                   // kObject: what APPEND(S)/SETITEM(S) added to it
  PickleRef callable = kNoPickleRef;   // kObject: the class or function (a kGlobal)
  PickleRef arguments = kNoPickleRef;  // kObject: a kTuple
  PickleRef state = kNoPickleRef;      // kObject: BUILD's argument
};

// The objects of one pickle, owned together; refs index into it.
class PickleGraph {
 public:
  const PickleObject& at(PickleRef ref) const { return objects_.at(ref); }
  PickleRef root() const { return root_; }
  std::size_t size() const { return objects_.size(); }

  // For a kObject: the name of its class ("chumpy.ch.Ch"); empty for anything else.
  std::string_view class_name(PickleRef ref) const;
  // For a kDict (or a dict-like kObject): the value under a string key (bytes or text).
  std::optional<PickleRef> find(PickleRef dict, std::string_view key) const;
  // For a kDict: its keys that are strings, in pickle order.
  std::vector<std::string> string_keys(PickleRef dict) const;
  // Bytes or text as a string view; nullopt for anything else.
  std::optional<std::string_view> string_value(PickleRef ref) const;
  // What the object is, for error messages: its kind, and the class of an object: "list",
  // "object (collections.OrderedDict)".
  std::string describe(PickleRef ref) const;

 private:
  friend class Unpickler;
  std::vector<PickleObject> objects_;
  PickleRef root_ = kNoPickleRef;
};

struct UnpicklePolicy {
  // Globals that may appear, as "module.name", or "module.*" for every name in a module and its
  // submodules. Module names are matched after `module_aliases` are applied.
  std::vector<std::string> allowed_globals;
  // (from, to) module-name prefixes, applied at a dot boundary: {"numpy._core", "numpy.core"}.
  // Python 2 ↔ 3 renames (__builtin__ → builtins, copy_reg → copyreg) are always applied.
  std::vector<std::pair<std::string, std::string>> module_aliases;
  bool allow_persistent_ids = false;
  // Bounds the memory an adversarial pickle can make us spend.
  std::size_t max_objects = std::size_t{1} << 22;
  // Text and container slots are also bounded, to a multiple of the input size (memo references
  // cannot multiply the input).
};

// For decoders of pickled objects (numpy_pickle.hpp, torch_checkpoint.hpp): the object at `ref`,
// which must be of `kind`; otherwise Error "where: what: expected tuple, got list".
const PickleObject& expect_pickle_kind(const PickleGraph& graph, PickleRef ref, PickleKind kind,
                                       std::string_view where, std::string_view what);
// The same for an integer; a bool counts as 0 or 1.
std::int64_t expect_pickle_int(const PickleGraph& graph, PickleRef ref, std::string_view where,
                               std::string_view what);

// Unpickles `bytes`. Errors name `where`, the byte offset and the opcode:
//   "model.pkl: offset 1234: global 'os.system' is not allowed"
PickleGraph unpickle(std::span<const std::byte> bytes, const UnpicklePolicy& policy,
                     std::string_view where);

// The pickle at the front of `bytes`, which may go on with other data (PyTorch's legacy
// checkpoints are several pickles in a row, then raw storages). `consumed` receives the pickle's
// length in bytes, through its STOP opcode. Offsets in errors count from the front of `bytes`.
PickleGraph unpickle_prefix(std::span<const std::byte> bytes, const UnpicklePolicy& policy,
                            std::string_view where, std::size_t& consumed);

}  // namespace smplsynth::io
