// The one exception type of smplsynth, and helpers that give every message its context.
#pragma once

#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace smplsynth {

// An error in user input or in the environment (a file, a key, a value). Its message names
// where the problem is and what was expected, e.g.
//   "model.pkl: posedirs: expected (6890,3,207), got (6890,3,200)".
// Internal invariants are not Errors: they are CHECKs (a bug, not bad input).
//
// The library does not know how its caller spells an option, so a message names the option by
// its field in backquotes, "pass `resume` to finish it": the Python module's keyword arguments are
// those fields, and the command line writes its flags in their place (cli/plan_flags.hpp,
// "pass --resume"). No library message writes a flag (tests/layering/messages_name_fields.py).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Memory ran out while something was read or made; the message names it ("model.pkl: out of
// memory while reading it"), where a bare std::bad_alloc would name nothing.
class OutOfMemory : public Error {
 public:
  using Error::Error;
};

// Joins the non-empty parts with ": " — the house style for "file: key: message".
std::string join_context(std::string_view where, std::string_view what);

// Throws Error("where: message").
[[noreturn]] void fail(std::string_view where, std::string_view message);

// Throws OutOfMemory("what: out of memory while <doing>").
[[noreturn]] void fail_out_of_memory(std::string_view what, std::string_view doing);

// Runs `work` and returns what it returns; a std::bad_alloc from it becomes OutOfMemory naming
// `what` and `doing` ("reading it", "making shard 3"). Nested calls keep the innermost name.
template <class Work>
decltype(auto) naming_memory(std::string_view what, std::string_view doing, Work&& work) {
  try {
    return std::forward<Work>(work)();
  } catch (const std::bad_alloc&) {
    fail_out_of_memory(what, doing);
  }
}

// Internal invariant; on failure aborts with both the expression and location. Never used for
// user input (that is fail()).
#define SMPLSYNTH_CHECK(cond)                                                  \
  do {                                                                         \
    if (!(cond)) ::smplsynth::detail::check_failed(#cond, __FILE__, __LINE__); \
  } while (0)

namespace detail {
[[noreturn]] void check_failed(const char* expression, const char* file, int line);
}  // namespace detail

}  // namespace smplsynth
