// smplsynth generate under mpirun (a build with -DSMPLSYNTH_MPI=ON; ctest label "mpi"): any number
// of ranks makes the same bytes as one process, --resume works per rank, and a failing rank fails
// the job with its rank and reason and no manifest.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>

#include "support/test_data.hpp"

namespace smplsynth {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

struct Outcome {
  int status;
  std::string log;  // stdout and stderr of every rank
};

// The NPT splits, small: 80 + 72 + 72 triplets in shards of 20, so 4 shards per split.
std::string plan_args(const fs::path& out) {
  return " generate --out " + out.string() +
         " --preset npt --triplets 80 --shard-size 20 --threads 1 --quiet";
}

// `ranks` = 0 runs the binary alone, without mpirun.
Outcome run(int ranks, const std::string& args, const fs::path& log) {
  std::string command;
  if (ranks > 0)
    command = std::string(SMPLSYNTH_MPIEXEC) +
              " --allow-run-as-root --oversubscribe --bind-to none -np " + std::to_string(ranks) +
              " ";
  command += std::string(SMPLSYNTH_BINARY) + args + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, testing::read_text(log)};
}

TEST(MpiGenerate, AnyNumberOfRanksMakesTheBytesOfOneProcess) {
  ScratchDir dir;
  ASSERT_EQ(run(0, plan_args(dir / "alone"), dir / "alone.log").status, 0);
  const auto alone = testing::file_digests(dir / "alone");
  EXPECT_EQ(alone.size(), 14u);  // 12 shards, manifest.json, dataset.h5
  for (int ranks : {1, 2, 3}) {
    const fs::path out = dir / ("np" + std::to_string(ranks));
    const Outcome r = run(ranks, plan_args(out), dir / "np.log");
    ASSERT_EQ(r.status, 0) << r.log;
    EXPECT_EQ(alone, testing::file_digests(out)) << ranks << " ranks";
  }
}

// Root ignores permission bits, so a folder stands where the last rank's last shard must go:
// renaming the finished shard into place fails on that rank only. Then, with the folder gone,
// --resume on another number of ranks makes only that shard.
TEST(MpiGenerate, AFailingRankFailsTheJobAndResumeFinishesIt) {
  ScratchDir dir;
  fs::create_directories(dir / "d/test-unseen/shard-00003.h5/in-the-way");
  const Outcome failed = run(2, plan_args(dir / "d") + " --force", dir / "failed.log");
  EXPECT_NE(failed.status, 0);
  EXPECT_NE(failed.log.find("rank 1 of 2: "), std::string::npos) << failed.log;
  EXPECT_NE(failed.log.find("test-unseen/shard-00003.h5: cannot rename"), std::string::npos)
      << failed.log;
  EXPECT_NE(failed.log.find("no manifest.json written"), std::string::npos) << failed.log;
  EXPECT_FALSE(fs::exists(dir / "d/manifest.json"));
  EXPECT_FALSE(fs::exists(dir / "d/dataset.h5"));

  fs::remove_all(dir / "d/test-unseen/shard-00003.h5");
  const Outcome resumed = run(3, plan_args(dir / "d") + " --resume --json", dir / "resumed.log");
  ASSERT_EQ(resumed.status, 0) << resumed.log;
  EXPECT_NE(resumed.log.find("\"written\":12,\"kept\":212"), std::string::npos) << resumed.log;
  ASSERT_EQ(run(0, plan_args(dir / "alone"), dir / "alone.log").status, 0);
  EXPECT_EQ(testing::file_digests(dir / "alone"), testing::file_digests(dir / "d"));
}

}  // namespace
}  // namespace smplsynth
