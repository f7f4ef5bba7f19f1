#include "ranges_for_model.hpp"

#include <ostream>

#include "smplsynth/ranges/table_file.hpp"

namespace smplsynth::cli {

ranges::RangeTable table_for_model(const std::string& table, const body::Model& model,
                                   Output& output) {
  ranges::ResolvedTable resolved =
      ranges::resolve_table(ranges::load_table(table), model.arrays().joint_names, model.source());
  if (!resolved.dropped.empty()) {
    output.err << "note: " << table << " bounds joints " << model.source() << " does not have:";
    for (const std::string& joint : resolved.dropped)
      output.err << " " << joint;
    output.err << " (left out)\n";
  }
  return std::move(resolved.table);
}

}  // namespace smplsynth::cli
