#include "smplsynth/core/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace smplsynth {

std::string join_context(std::string_view where, std::string_view what) {
  if (where.empty()) return std::string(what);
  if (what.empty()) return std::string(where);
  std::string text;
  text.reserve(where.size() + 2 + what.size());
  text.append(where).append(": ").append(what);
  return text;
}

void fail(std::string_view where, std::string_view message) {
  throw Error(join_context(where, message));
}

void fail_out_of_memory(std::string_view what, std::string_view doing) {
  std::string message = "out of memory";
  if (!doing.empty()) message.append(" while ").append(doing);
  throw OutOfMemory(join_context(what, message));
}

namespace detail {
void check_failed(const char* expression, const char* file, int line) {
  std::fprintf(stderr, "smplsynth: internal check failed: %s at %s:%d\n", expression, file, line);
  std::abort();
}
}  // namespace detail

}  // namespace smplsynth
