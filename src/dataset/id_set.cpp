#include "smplsynth/dataset/id_set.hpp"

#include "smplsynth/core/error.hpp"

namespace smplsynth::dataset {

IdSet IdSet::interval(std::int64_t first, std::int64_t last) {
  return IdSet{{{first, last}}};
}

std::int64_t IdSet::size() const {
  std::int64_t n = 0;
  for (const Range& range : ranges)
    n += range.last - range.first;
  return n;
}

std::int64_t IdSet::at(std::int64_t k) const {
  for (const Range& range : ranges) {
    if (k < range.last - range.first) return range.first + k;
    k -= range.last - range.first;
  }
  SMPLSYNTH_CHECK(false);
}

bool IdSet::contains(std::int64_t id) const {
  for (const Range& range : ranges)
    if (id >= range.first && id < range.last) return true;
  return false;
}

std::string IdSet::to_string() const {
  std::string text;
  for (const Range& range : ranges) {
    if (!text.empty()) text += ',';
    text += std::to_string(range.first);
    if (range.last - range.first > 1) text += '-' + std::to_string(range.last - 1);
  }
  return text;
}

}  // namespace smplsynth::dataset
