// The --json summaries of the commands: one JSON object a line, built with nlohmann_json so that
// every string is escaped (paths with quotes, backslashes, control characters); non-ASCII text is
// written as UTF-8, and bytes that are not UTF-8 (a path is any bytes) are replaced by U+FFFD
// rather than ending the command.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

namespace smplsynth::cli {

// Keys in the order they are given.
using JsonSummary = nlohmann::ordered_json;

inline void print_json(std::ostream& out, const JsonSummary& summary) {
  out << summary.dump(-1, ' ', false, JsonSummary::error_handler_t::replace) << "\n";
}

}  // namespace smplsynth::cli
