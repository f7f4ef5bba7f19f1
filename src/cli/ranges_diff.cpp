// smplsynth ranges diff A B [--exit-code] — what changes from table A to table B, per joint and
// axis, ties and betas.
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "smplsynth/core/error.hpp"
#include "smplsynth/ranges/diff.hpp"
#include "smplsynth/ranges/table_file.hpp"

namespace smplsynth::cli {
namespace {

struct RangesDiffOptions {
  std::string a, b;
  bool exit_code = false;
};

void run_ranges_diff(const RangesDiffOptions& options, Output& output) {
  const ranges::RangeTable a = ranges::load_table(options.a);
  const ranges::RangeTable b = ranges::load_table(options.b);
  const ranges::TableDiff diff = ranges::diff_tables(a, b);
  output.out << ranges::format_diff(diff, a, b);
  if (options.exit_code && !diff.empty())
    fail("ranges diff", "the tables differ (" + std::to_string(diff.size()) + " differences)");
}

}  // namespace

void setup_ranges_diff(CLI::App& ranges, Output& output) {
  auto options = std::make_shared<RangesDiffOptions>();
  CLI::App* command =
      ranges.add_subcommand("diff", "Show how two pose-range tables differ (bounds in degrees)");
  command->add_option("a", options->a, "the first table: a TOML file or a shipped table's name")->required();
  command->add_option("b", options->b, "the second table, likewise")->required();
  command->add_flag("--exit-code", options->exit_code,
                    "exit 1 when the tables differ (like git diff --exit-code)");
  command->callback([options, &output] { run_ranges_diff(*options, output); });
}

}  // namespace smplsynth::cli
