#include "smplsynth/core/version.hpp"

namespace smplsynth {

std::string_view version() {
  return SMPLSYNTH_VERSION;
}
std::string_view generator_name() {
  return "smplsynth " SMPLSYNTH_VERSION;
}

}  // namespace smplsynth
