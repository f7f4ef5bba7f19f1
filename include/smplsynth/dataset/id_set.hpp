// Sets of identity or pose ids, as a plan's splits draw from them.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace smplsynth::dataset {

// A set of ids (identities or poses) as sorted, disjoint half-open ranges [first, last).
struct IdSet {
  struct Range {
    std::int64_t first = 0, last = 0;
    bool operator==(const Range&) const = default;
  };
  std::vector<Range> ranges;

  static IdSet interval(std::int64_t first, std::int64_t last);
  std::int64_t size() const;
  // The k-th smallest id, 0 ≤ k < size().
  std::int64_t at(std::int64_t k) const;
  bool contains(std::int64_t id) const;
  // "0-15", "0-199,600-799" (inclusive bounds, as the NPT protocol is written).
  std::string to_string() const;
  bool operator==(const IdSet&) const = default;
};

}  // namespace smplsynth::dataset
