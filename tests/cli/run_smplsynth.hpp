// Runs the `smplsynth` command in-process, exactly as main() does, capturing what it prints.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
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

// Success when the command exited with `status` and its stderr holds every fragment.
inline ::testing::AssertionResult fails_with(const Result& r, int status,
                                             std::initializer_list<std::string_view> fragments) {
  if (r.status != status)
    return ::testing::AssertionFailure() << "status " << r.status << ", stderr: " << r.err;
  for (const std::string_view fragment : fragments)
    if (r.err.find(fragment) == std::string::npos)
      return ::testing::AssertionFailure()
             << "stderr \"" << r.err << "\" lacks \"" << fragment << "\"";
  return ::testing::AssertionSuccess();
}

}  // namespace smplsynth::cli
