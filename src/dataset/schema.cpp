#include "smplsynth/dataset/schema.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace smplsynth::dataset {

bool is_safe_split_name(std::string_view split) {
  return !split.empty() && split.size() <= 64 &&
         std::all_of(split.begin(), split.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
         });
}

std::string shard_file_name(std::string_view split, std::int64_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "/shard-%05lld.h5", static_cast<long long>(index));
  return std::string(split) + name;
}

}  // namespace smplsynth::dataset
