// The command line's names for what the library calls fields, in one place: the flag of each
// PlanRequest field and of every option a library message names (core/error.hpp: "pass
// `resume`" is "pass --resume" here), and the canonical command line that makes a plan again
// (recorded in its manifest and shards).
#pragma once

#include <string>
#include <string_view>

#include "smplsynth/dataset/plan.hpp"

namespace smplsynth::cli {

// "shard_size" → "--shard-size", "ranges[1]" → "--ranges", "splits[0].triplets" → "--triplets"; a
// field without a flag as it is.
std::string flag_of(std::string_view field);

// `message` with every backquoted field that has a flag written as the flag: "`out` data: pass
// `resume` to finish it" → "--out data: pass --resume to finish it". Other backquoted text
// (`smplsynth verify`, a file name) stays as it is.
std::string with_flags(std::string_view message);

// dataset::make_plan, its RequestErrors as usage errors naming flags ("--shard-size: must be a
// positive ..."; exit 2),
// with the --model as given (empty: the built-in body) and plan.command set to plan_command.
dataset::Plan make_plan_from_flags(const dataset::PlanRequest& request,
                                   const std::string& model_name);

// "smplsynth generate --seed 0 ...": what makes this plan's dataset, leaving out what does not
// change the data (--threads, --resume, ...).
std::string plan_command(const dataset::Plan& plan);

}  // namespace smplsynth::cli
