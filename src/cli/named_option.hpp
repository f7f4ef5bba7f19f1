// Options whose value is one of an enum's names (core/named_values.hpp). The enum's own table
// checks the value while the command line is parsed, so a wrong one is a usage error that lists
// the names and suggests the closest, and the run function parses a value known to be good.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <cstddef>
#include <string>

#include "smplsynth/core/named_values.hpp"

namespace smplsynth::cli {

template <class E, std::size_t N>
CLI::Validator one_of(const std::array<NamedValue<E>, N>& names) {
  std::string choices;
  for (const NamedValue<E>& named : names)  // an unnamed "none" is the option left out
    if (!named.name.empty()) choices.append(choices.empty() ? "" : "|").append(named.name);
  return CLI::Validator(
      [names](std::string& value) -> std::string {
        try {
          parse_named(names, value, "");
          return {};
        } catch (const Error& e) {
          return e.what();
        }
      },
      choices);
}

}  // namespace smplsynth::cli
