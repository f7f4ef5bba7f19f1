// Range-table bounds written in degrees, as the tables write them.
#pragma once

#include "smplsynth/ranges/table.hpp"
#include "support/test_data.hpp"

namespace smplsynth::testing {

inline ranges::Bound degrees(double lo, double hi) {
  return {lo * kDegree, hi * kDegree};
}

}  // namespace smplsynth::testing
