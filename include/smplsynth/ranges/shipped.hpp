// The range tables that ship with smplsynth (ranges/ in the source tree, installed to
// share/smplsynth/ranges), found by name.
#pragma once
#include <filesystem>
#include <string_view>

namespace smplsynth::ranges {

// The folder of the shipped tables: $SMPLSYNTH_RANGES_DIR, else share/smplsynth/ranges beside
// the executable (see core/data_files.hpp). Error naming the places looked in.
std::filesystem::path shipped_tables_dir();

// A table argument as a user writes it: an existing file is itself; otherwise a bare name such
// as "npt-code" or "npt-code.toml" is the shipped table of that name. Error naming the argument,
// the shipped tables, and the closest one, when neither exists.
std::filesystem::path resolve_table_path(std::string_view argument);

}  // namespace smplsynth::ranges
