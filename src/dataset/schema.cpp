#include "smplsynth/dataset/schema.hpp"

#include <cstdio>

namespace smplsynth::dataset {

std::string shard_file_name(std::string_view split, std::int64_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "/shard-%05lld.h5", static_cast<long long>(index));
  return std::string(split) + name;
}

}  // namespace smplsynth::dataset
