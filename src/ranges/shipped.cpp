#include "smplsynth/ranges/shipped.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "smplsynth/core/data_files.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/core/suggest.hpp"

namespace smplsynth::ranges {

std::filesystem::path shipped_tables_dir() {
  return find_data_path("share/smplsynth/ranges", "SMPLSYNTH_RANGES_DIR", "shipped range tables",
                        "set SMPLSYNTH_RANGES_DIR to the ranges/ folder of the source tree");
}

std::filesystem::path resolve_table_path(std::string_view argument) {
  std::error_code ignored;
  const std::filesystem::path given(argument);
  if (std::filesystem::exists(given, ignored)) return given;
  // Only a bare name can mean a shipped table; a path that does not exist is just missing.
  if (given.has_parent_path()) fail(argument, "no such file");
  const std::filesystem::path dir = shipped_tables_dir();
  std::string name(argument);
  if (given.extension() != ".toml") name += ".toml";
  if (std::filesystem::is_regular_file(dir / name, ignored)) return dir / name;

  std::vector<std::string> shipped;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ignored))
    if (entry.path().extension() == ".toml") shipped.push_back(entry.path().stem().string());
  std::sort(shipped.begin(), shipped.end());
  fail(argument, "no such file; " + unknown_name("shipped table", given.stem().string(), shipped));
}

}  // namespace smplsynth::ranges
