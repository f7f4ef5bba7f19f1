// Runs the `smplsynth` command in-process, exactly as main() does, capturing what it prints.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "cli/app.hpp"

namespace smplsynth::cli {

struct Result {
  int status;
  std::string out;
  std::string err;
};

inline Result smplsynth(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = run(args, out, err);
  return {status, out.str(), err.str()};
}

}  // namespace smplsynth::cli
