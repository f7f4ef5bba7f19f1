// JSON integers read without undefined behaviour. nlohmann's get<std::int64_t>() converts a
// floating-point value (a fuzzed 2.1e74) with a cast, which is undefined when it does not fit; a
// plan or manifest field that must be an integer is read through json_integer instead.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace smplsynth::dataset {

// `value` as T when it is a JSON integer that T holds; otherwise nlohmann's type_error, which the
// readers turn into an Error naming the file and the key, as for any other field of a wrong type.
template <class T, class Json>
T json_integer(const Json& value) {
  static_assert(std::numeric_limits<T>::is_integer);
  if (value.is_number_unsigned()) {
    const auto u = value.template get<std::uint64_t>();
    if (u <= static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return static_cast<T>(u);
  } else if (value.is_number_integer()) {
    const auto i = value.template get<std::int64_t>();
    if (std::numeric_limits<T>::is_signed || i >= 0) {
      if (!std::numeric_limits<T>::is_signed ||
          (i >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
           i <= static_cast<std::int64_t>(std::numeric_limits<T>::max())))
        return static_cast<T>(i);
    }
  }
  throw nlohmann::json::type_error::create(
      302,
      "expected an integer from " + std::to_string(std::numeric_limits<T>::min()) + " to " +
          std::to_string(std::numeric_limits<T>::max()) + ", got " + value.dump(),
      nullptr);
}

}  // namespace smplsynth::dataset
