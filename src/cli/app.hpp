// The `smplsynth` command line, callable in-process (tests run it exactly as main does).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"

namespace smplsynth::cli {

// Exit statuses (ninja's convention).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report it

// A command stopped by SIGINT after leaving its output consistent (generate).
class Interrupted : public Error {
 public:
  using Error::Error;
};

// Runs `smplsynth args...` (args excludes the program name), printing to out and err.
// Returns the exit status: 0 ok, 1 failure (an smplsynth::Error: "smplsynth: error: ..."),
// 2 bad usage, 130 interrupted. Every command's `out` is flushed here before it returns, and a
// failed write to it (a full disk) is a failure: "smplsynth: error: write error: REASON", exit 1.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace smplsynth::cli
