// smplsynth manifest DIR — finishes a dataset made in pieces (generate --shard-range): checks
// that every shard is on disk as its piece recorded it, then writes manifest.json and dataset.h5.
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "smplsynth/dataset/assemble.hpp"

namespace smplsynth::cli {
namespace {

struct ManifestCliOptions {
  std::string dir;
  bool quiet = false;
};

void run_manifest(const ManifestCliOptions& options, Output& output) {
  const dataset::AssembleResult result = dataset::assemble_dataset(options.dir);
  if (options.quiet) return;
  output.out << options.dir << ": manifest.json and dataset.h5 written over " << result.shards
             << " shards (" << result.samples << " triplets, " << result.bytes << " bytes)\n";
}

}  // namespace

void setup_manifest(CLI::App& app, Output& output) {
  auto options = std::make_shared<ManifestCliOptions>();
  CLI::App* command = app.add_subcommand(
      "manifest",
      "Finish a dataset made in pieces (generate --shard-range): check every shard, then write "
      "manifest.json and dataset.h5 (docs/scale-out.md)");
  command->add_option("DIR", options->dir, "the dataset folder the pieces wrote into")->required();
  command->add_flag("--quiet", options->quiet, "print nothing on success");
  command->callback([options, &output] { run_manifest(*options, output); });
}

}  // namespace smplsynth::cli
