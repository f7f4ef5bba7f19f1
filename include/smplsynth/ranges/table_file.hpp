// Reading and validating pose-range table files (TOML; the format is docs/ranges.md).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "smplsynth/ranges/table.hpp"

namespace smplsynth::ranges {

// One thing `ranges validate` reports about a file.
struct Finding {
  enum class Severity { kWarning, kError };
  Severity severity = Severity::kError;
  std::string where;  // "file:line:column" where the TOML gives a position, else "file"
  std::string message;
};
std::string_view to_string(Finding::Severity severity);  // "warning" | "error"
// "file:line:column: error: message" (the compiler convention).
std::string to_string(const Finding& finding);

// Everything found in one file. Errors make the table unusable; warnings (bounds beyond ±180° or
// beyond the anatomical limits of anatomy.hpp) do not, unless --strict.
struct Validation {
  std::optional<RangeTable> table;  // present when there is no error
  std::vector<Finding> findings;    // in file order where positions are known
  bool ok(bool strict) const;       // no error, and no warning when strict
  int count(Finding::Severity severity) const;
};

// Reads and checks `table` — a path, or the name of a shipped table such as npt-code (shipped.hpp:
// resolve_table_path), so that every command that reads a table takes both — collecting every finding rather than stopping at the first: TOML
// syntax (toml++'s message at its line:column), duplicate keys, unknown keys and joint names
// ("did you mean 'left_elbow'?"), malformed bounds, lo > hi, ties, betas, hard and anatomical
// limits. A file that cannot be read is one error naming the file.
Validation validate_table_file(const std::filesystem::path& table);

// The same on text in memory; `source_name` stands for the file in messages.
Validation validate_table_text(std::string_view toml_text, std::string_view source_name);

// The table `table` (a path or a shipped name, as above); throws Error with the first error
// ("file:line:column: message"). Warnings are ignored.
RangeTable load_table(const std::filesystem::path& table);

// The table in `toml_text` (for tests and fuzzing); throws Error like load_table.
RangeTable parse_table(std::string_view toml_text, std::string_view source_name);

}  // namespace smplsynth::ranges
