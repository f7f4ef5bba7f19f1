// libFuzzer target: parse_table on arbitrary bytes.
//
// Contract under test (table_file.hpp): any input either parses or throws smplsynth::Error;
// nothing else may escape (another exception, a sanitizer report or an abort is a bug). A parsed
// table must also satisfy what validation promises: every bound has lo <= hi, finite, and every
// tie has at least two members with one shared bound.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "smplsynth/core/error.hpp"
#include "smplsynth/ranges/table_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const smplsynth::ranges::RangeTable table = smplsynth::ranges::parse_table(text, "fuzz.toml");
    for (const auto& joint : table.bounds)
      for (const auto& b : joint)
        if (!(std::isfinite(b.lo) && std::isfinite(b.hi) && b.lo <= b.hi)) std::abort();
    for (const auto& tie : table.ties) {
      if (tie.members.size() < 2) std::abort();
      const auto first = table.bounds[tie.members[0].joint][tie.members[0].axis];
      for (const auto& m : tie.members)
        if (table.bounds[m.joint][m.axis].fixed() != first.fixed()) std::abort();
    }
    if (table.betas.count < 1) std::abort();
  } catch (const smplsynth::Error&) {
    // Refusing bad input is the expected outcome for most inputs.
  }
  return 0;
}
