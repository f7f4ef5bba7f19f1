// The CLI's names for a plan: the library's request fields become generate's flags in errors,
// and plan_command is a command line that makes the same plan again.
#include "cli/plan_flags.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <sstream>
#include <vector>

#include "cli/run_smplsynth.hpp"
#include "support/test_data.hpp"

namespace smplsynth::cli {
namespace {

using smplsynth::testing::throws_error_with;

TEST(PlanFlags, FieldsBecomeFlags) {
  EXPECT_EQ(flag_of("shard_size"), "--shard-size");
  EXPECT_EQ(flag_of("ranges[3]"), "--ranges");
  EXPECT_EQ(flag_of("pose_noise"), "--pose-noise");
  EXPECT_EQ(flag_of("splits[0].triplets"), "--triplets");  // a split's triplets: --triplets
  EXPECT_EQ(flag_of("streams"), "streams");                // no flag: as it is
  // A request's errors are bad usage (exit 2), naming the flag.
  const auto usage_error = [](const dataset::PlanRequest& request) -> std::string {
    try {
      make_plan_from_flags(request, "");
    } catch (const CLI::ValidationError& error) {
      return error.what();
    }
    return "accepted";
  };
  dataset::PlanRequest zero;
  zero.shard_size = 0;
  EXPECT_EQ(usage_error(zero), "--shard-size: must be a positive integer, got 0");
  dataset::PlanRequest bad_count;
  bad_count.ranges = {"npt-code:zero"};
  EXPECT_EQ(usage_error(bad_count),
            "--ranges: 'npt-code:zero': COUNT must be a positive integer, got 'zero'");
  const Result r = smplsynth({"generate", "--out", "unused", "--identities", "1"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--identities: expected 2 to 2^24"), std::string::npos) << r.err;
}

// Library messages name fields in backquotes; the command line shows its flags there, and leaves
// other backquoted text alone.
TEST(PlanFlags, MessagesShowFlagsForFields) {
  EXPECT_EQ(with_flags("`out` data: pass `resume` to finish it or `force` to make it again"),
            "--out data: pass --resume to finish it or --force to make it again");
  EXPECT_EQ(with_flags("`layout` npt-obj: `shard_range` needs `layout` h5"),
            "--layout npt-obj: --shard-range needs --layout h5");
  EXPECT_EQ(with_flags("see `smplsynth verify` and `a.obj`"), "see `smplsynth verify` and `a.obj`");
  EXPECT_EQ(with_flags("an odd ` quote and `resume`"), "an odd ` quote and `resume`");
  EXPECT_EQ(with_flags("no quotes"), "no quotes");
  // End to end: a library error (generate into a folder that holds another file) names the flags.
  const smplsynth::testing::ScratchDir scratch;
  const std::string dir = scratch.path().string();
  smplsynth::testing::write_bytes(scratch / "other.txt", "not a dataset");
  const Result r = smplsynth(
      {"generate", "--out", dir, "--identities", "2", "--poses", "2", "--triplets", "1", "--quiet"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--out " + dir + ": is not empty"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("or pass --force"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('`'), std::string::npos) << r.err;
}

// The command is the plan's: parsed back into a request, it makes the same plan_json.
TEST(PlanFlags, TheCommandMakesTheSamePlanAgain) {
  dataset::PlanRequest request;
  request.ranges = {"npt-code:4"};
  request.identities = 2;
  request.triplets = 5;
  request.seed = 7;
  request.shuffle_vertices = true;
  request.pose_noise = 0.01;
  request.compression = dataset::Compression::kGzip;
  const dataset::Plan plan = make_plan_from_flags(request, "");
  EXPECT_EQ(plan.command, plan_command(plan));
  for (const char* part : {"smplsynth generate ", "--ranges npt-code:4", "--identities 2",
                           "--poses 4", "--triplets 5", "--seed 7", "--shuffle-vertices",
                           "--pose-noise 0.01", "--compression gzip", "--layout h5"})
    EXPECT_NE(plan.command.find(part), std::string::npos) << part << " in " << plan.command;

  std::istringstream words(plan.command);
  std::vector<std::string> args;
  for (std::string word; words >> word;) args.push_back(word);
  dataset::PlanRequest again;
  for (std::size_t k = 2; k < args.size(); ++k) {
    const std::string& flag = args[k];
    if (flag == "--shuffle-vertices") {
      again.shuffle_vertices = true;
      continue;
    }
    const std::string value = args.at(++k);
    if (flag == "--ranges") again.ranges.push_back(value);
    if (flag == "--identities") again.identities = std::stoll(value);
    if (flag == "--poses") again.poses = std::stoll(value);
    if (flag == "--triplets") again.triplets = std::stoll(value);
    if (flag == "--shard-size") again.shard_size = std::stoll(value);
    if (flag == "--seed") again.seed = std::stoull(value);
    if (flag == "--layout") again.layout = dataset::parse_layout(value, flag);
    if (flag == "--pose-noise") again.pose_noise = std::stod(value);
    if (flag == "--compression") again.compression = dataset::parse_compression(value, flag);
  }
  EXPECT_EQ(dataset::plan_json(make_plan_from_flags(again, "")), dataset::plan_json(plan));
}

}  // namespace
}  // namespace smplsynth::cli
