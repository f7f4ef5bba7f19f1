// What the generate tests share: a small plan's command line and a run that must succeed.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cli/run_smplsynth.hpp"

namespace smplsynth::cli {

// A small plan: 5 identities × 7 poses of the released table, 10 train triplets.
inline std::vector<std::string> small(const std::filesystem::path& out,
                                      std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"generate",     "--out", out.string(), "--ranges", "npt-code:7",
                                "--identities", "5",     "--triplets", "10",       "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

inline Result run_ok(const std::vector<std::string>& args) {
  Result r = smplsynth(args);
  EXPECT_EQ(r.status, 0) << r.err;
  return r;
}

}  // namespace smplsynth::cli
