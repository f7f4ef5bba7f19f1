// The version of smplsynth (CMake's project version), as shown by --version and recorded in the
// files it writes.
#pragma once
#include <string_view>

namespace smplsynth {

// "0.1.0"
std::string_view version();
// "smplsynth 0.1.0"
std::string_view generator_name();

}  // namespace smplsynth
