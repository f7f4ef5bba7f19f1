// Enums that have names in files and on the command line. One table of (value, name) pairs per
// enum serves both directions, so a name cannot be written one way and read another, and an
// unknown name is an error that lists the known ones and suggests the closest ("did you mean").
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/core/error.hpp"

namespace smplsynth {

template <class E>
struct NamedValue {
  E value;
  std::string_view name;
};

// Throws Error("field: unknown value 'name'; expected a, b or c; did you mean 'b'?").
[[noreturn]] void fail_unknown_name(std::string_view field, std::string_view name,
                                    std::span<const std::string> known);

// The name of `value` (every value of the enum is in its table).
template <class E, std::size_t N>
std::string_view name_of(const std::array<NamedValue<E>, N>& names, E value) {
  for (const NamedValue<E>& named : names)
    if (named.value == value) return named.name;
  SMPLSYNTH_CHECK(false && "an enum value without a name");
  return {};
}

// The value called `name`; `field` (a request field, a file's key, or a flag) names where the
// name came from in the error.
template <class E, std::size_t N>
E parse_named(const std::array<NamedValue<E>, N>& names, std::string_view name,
              std::string_view field) {
  for (const NamedValue<E>& named : names)
    if (named.name == name) return named.value;
  std::vector<std::string> known;
  for (const NamedValue<E>& named : names) known.emplace_back(named.name);
  fail_unknown_name(field, name, known);
}

}  // namespace smplsynth
