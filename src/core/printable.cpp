#include "smplsynth/core/printable.hpp"

#include <cstdio>

namespace smplsynth {
namespace {

// The escape of a control byte that has a name of its own (\0, \t, \n, \r); null for the rest.
const char* named_escape(unsigned char byte) {
  switch (byte) {
    case '\0':
      return "\\0";
    case '\t':
      return "\\t";
    case '\n':
      return "\\n";
    case '\r':
      return "\\r";
    default:
      return nullptr;
  }
}

}  // namespace

std::string printable(std::string_view text) {
  constexpr std::size_t kShown = 80;
  std::string shown;
  for (const char c : text.substr(0, kShown)) {
    const auto byte = static_cast<unsigned char>(c);
    if (const char* escape = named_escape(byte)) {
      shown += escape;
    } else if (byte < 0x20 || byte >= 0x7f) {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      shown += escaped;
    } else {
      shown += c;
    }
  }
  if (text.size() > kShown) shown += "...";
  return shown;
}

}  // namespace smplsynth
