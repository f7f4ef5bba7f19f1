// One setup function per subcommand; each lives in its own file (src/cli/<name>.cpp), holds an
// options struct and a run function, and registers itself on the parent app.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>

namespace smplsynth::cli {

// Where a subcommand prints.
struct Output {
  std::ostream& out;
  std::ostream& err;
};

void setup_model_info(CLI::App& model, Output& output);     // smplsynth model info
void setup_model_convert(CLI::App& model, Output& output);  // smplsynth model convert
void setup_model_synth(CLI::App& model, Output& output);    // smplsynth model synth
void setup_forward(CLI::App& app, Output& output);          // smplsynth forward
void setup_bench_lbs(CLI::App& bench, Output& output);      // smplsynth bench lbs

}  // namespace smplsynth::cli
