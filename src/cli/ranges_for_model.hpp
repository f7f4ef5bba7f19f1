// A pose-range table as the ranges commands use it: read, then resolved for a model's joints.
#pragma once

#include <string>

#include "commands.hpp"
#include "smplsynth/body/model.hpp"
#include "smplsynth/ranges/table.hpp"

namespace smplsynth::cli {

// The table `table` (a path or a shipped name) for `model`'s joints (ranges::resolve_table). The
// joints it bounds that the model lacks are named in a note on `output.err`.
ranges::RangeTable table_for_model(const std::string& table, const body::Model& model,
                                   Output& output);

}  // namespace smplsynth::cli
