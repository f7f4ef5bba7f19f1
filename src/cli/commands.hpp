// One setup function per subcommand; each lives in its own file (src/cli/<name>.cpp), holds an
// options struct and a run function, and registers itself on the parent app.
#pragma once

#include <CLI/CLI.hpp>
#include <initializer_list>
#include <iosfwd>
#include <string>
#include <string_view>
#include <utility>

#include "smplsynth/core/error.hpp"

namespace smplsynth::cli {

// --threads N for the parallel loops: 0 (all cores) to kMaxThreads, checked when the command line
// is parsed, so that a wrong count is a usage error before anything is read or written.
CLI::Option* add_threads_option(CLI::App& command, int& threads);

// A count of things to make (identities, triplets, ...): an integer ≥ 1, or a usage error
// "must be a positive integer, got 0".
CLI::Validator positive_count();

// A row of a split (--index): an integer ≥ 0 that fits int64, or a usage error quoting the value as
// given ("must be an integer ≥ 0, got 99999999999999999999").
CLI::Validator row_index();

// Refuses an output path that names one of the command's input files (the same file under any
// name: a link, "./a.obj" and "a.obj"), since writing it would replace an input the user meant to
// keep: Error "OPTION: OUT is the input IN; choose another file". Inputs that do not exist (or
// are not paths, such as a shipped table's name) never match.
void refuse_output_over_input(std::string_view option, const std::string& out,
                              std::initializer_list<std::string_view> inputs);

// Bad usage found after CLI11's own checks (a combination of options, a value a library parses):
// exit 2 with "smplsynth: usage error: OPTION: MESSAGE", as CLI11's checks give.
[[noreturn]] void fail_usage(std::string_view option, std::string_view message);

// Runs `parse`, which turns option values into settings; an Error from it (an unknown name, a
// value out of range) is bad usage, as fail_usage.
template <class Parse>
decltype(auto) parsing_options(Parse&& parse) {
  try {
    return std::forward<Parse>(parse)();
  } catch (const Error& error) {
    throw CLI::ValidationError(error.what());
  }
}

// Where a subcommand prints.
struct Output {
  std::ostream& out;
  std::ostream& err;
};

void setup_model_info(CLI::App& model, Output& output);         // smplsynth model info
void setup_model_convert(CLI::App& model, Output& output);      // smplsynth model convert
void setup_model_synth(CLI::App& model, Output& output);        // smplsynth model synth
void setup_model_random(CLI::App& model, Output& output);       // smplsynth model random
void setup_forward(CLI::App& app, Output& output);              // smplsynth forward
void setup_bench_lbs(CLI::App& bench, Output& output);          // smplsynth bench lbs
void setup_bench_transfer(CLI::App& bench, Output& output);     // smplsynth bench transfer
void setup_bench_generate(CLI::App& bench, Output& output);     // smplsynth bench generate
void setup_bench_render(CLI::App& bench, Output& output);       // smplsynth bench render
void setup_bench_skeleton(CLI::App& bench, Output& output);     // smplsynth bench skeleton
void setup_generate(CLI::App& app, Output& output);             // smplsynth generate
void setup_verify(CLI::App& app, Output& output);               // smplsynth verify
void setup_manifest(CLI::App& app, Output& output);             // smplsynth manifest
void setup_ranges_validate(CLI::App& ranges, Output& output);   // smplsynth ranges validate
void setup_ranges_diff(CLI::App& ranges, Output& output);       // smplsynth ranges diff
void setup_ranges_sample(CLI::App& ranges, Output& output);     // smplsynth ranges sample
void setup_ranges_clamp(CLI::App& ranges, Output& output);      // smplsynth ranges clamp
void setup_transfer(CLI::App& app, Output& output);             // smplsynth transfer
void setup_check(CLI::App& app, Output& output);                // smplsynth check
void setup_weights_info(CLI::App& weights, Output& output);     // smplsynth weights info
void setup_weights_convert(CLI::App& weights, Output& output);  // smplsynth weights convert
void setup_render(CLI::App& app, Output& output);               // smplsynth render
void setup_export(CLI::App& app, Output& output);               // smplsynth export

}  // namespace smplsynth::cli
