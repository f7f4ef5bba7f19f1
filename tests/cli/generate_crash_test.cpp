// Crash safety of smplsynth generate, with the real executable in a child process: SIGKILL in
// the middle then --resume, SIGINT, and a full disk (simulated with RLIMIT_FSIZE).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "smplsynth/core/error.hpp"
#include "smplsynth/core/sha256.hpp"
#include "smplsynth/dataset/manifest.hpp"
#include "smplsynth/dataset/shard_reader.hpp"
#include "support/test_data.hpp"

namespace smplsynth {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

// 12 shards of 40 triplets: long enough (~1 s) to be interrupted in the middle.
std::vector<std::string> plan_args(const fs::path& out) {
  return {SMPLSYNTH_BINARY, "generate", "--out",     out.string(), "--triplets", "480",
          "--shard-size",   "40",       "--threads", "1",          "--quiet"};
}

struct Child {
  pid_t pid;
  fs::path log;
};

// What the child does on SIGXFSZ before the binary starts: ignore it (writes past the limit then
// fail with EFBIG), or leave the default (the signal kills the process, unless it is ignored).
enum class FileSizeSignal { kIgnored, kDefault };

// Starts the binary with `args`, its stderr in `log`; `file_limit` > 0 caps the bytes any file
// it writes may have (a full disk).
Child spawn(std::vector<std::string> args, const fs::path& log, rlim_t file_limit = 0,
            FileSizeSignal xfsz = FileSizeSignal::kIgnored) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* err = std::freopen(log.c_str(), "w", stderr);
    (void)err;
    if (file_limit > 0) {
      signal(SIGXFSZ, xfsz == FileSizeSignal::kIgnored ? SIG_IGN : SIG_DFL);
      const rlimit limit{file_limit, file_limit};
      setrlimit(RLIMIT_FSIZE, &limit);
    }
    std::vector<char*> argv;
    for (std::string& arg : args)
      argv.push_back(arg.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return {pid, log};
}

int wait_for(const Child& child) {
  int status = 0;
  waitpid(child.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits until the manifest lists at least `count` shards (the child is busy writing the next).
void wait_for_shards(const fs::path& dir, std::size_t count) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    try {
      if (dataset::read_manifest(dir / "manifest.json").shards.size() >= count) return;
    } catch (const Error&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  FAIL() << "the child never wrote " << count << " shards";
}

// Every file with a final shard name is a whole shard: it opens and holds its samples.
void expect_no_incomplete_shards(const fs::path& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".h5") continue;
    const dataset::ShardReader shard(entry.path());
    EXPECT_EQ(shard.num_samples(), shard.root().integer_attribute("num_samples")) << entry.path();
  }
}

std::vector<std::string> shard_digests(const fs::path& dir) {
  std::vector<std::string> digests;
  for (const dataset::ShardRecord& shard : dataset::read_manifest(dir / "manifest.json").shards)
    digests.push_back(shard.sha256 + " " + sha256_file(dir / shard.file));
  return digests;
}

TEST(GenerateCrash, KilledRunResumesToTheSameBytes) {
  ScratchDir dir;
  ASSERT_EQ(wait_for(spawn(plan_args(dir / "whole"), dir / "whole.log")), 0);

  const Child child = spawn(plan_args(dir / "killed"), dir / "killed.log");
  wait_for_shards(dir / "killed", 3);
  kill(child.pid, SIGKILL);
  EXPECT_EQ(wait_for(child), 128 + SIGKILL);
  EXPECT_FALSE(dataset::read_manifest(dir / "killed/manifest.json").complete);
  EXPECT_FALSE(fs::exists(dir / "killed/dataset.h5"));
  expect_no_incomplete_shards(dir / "killed");

  std::vector<std::string> resume = plan_args(dir / "killed");
  resume.push_back("--resume");
  ASSERT_EQ(wait_for(spawn(resume, dir / "resume.log")), 0)
      << testing::read_text(dir / "resume.log");
  EXPECT_TRUE(dataset::read_manifest(dir / "killed/manifest.json").complete);
  EXPECT_EQ(shard_digests(dir / "killed"), shard_digests(dir / "whole"));
  for (const auto& entry : fs::recursive_directory_iterator(dir / "killed"))
    EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
}

TEST(GenerateCrash, InterruptStopsAfterTheCurrentShard) {
  ScratchDir dir;
  const Child child = spawn(plan_args(dir / "d"), dir / "d.log");
  wait_for_shards(dir / "d", 2);
  kill(child.pid, SIGINT);
  EXPECT_EQ(wait_for(child), 130);  // 128 + SIGINT, as a shell reports an interrupted command
  const std::string log = testing::read_text(dir / "d.log");
  EXPECT_NE(log.find("interrupted with"), std::string::npos) << log;
  EXPECT_NE(log.find("--resume to finish"), std::string::npos) << log;
  const dataset::Manifest manifest = dataset::read_manifest(dir / "d/manifest.json");
  EXPECT_FALSE(manifest.complete);
  expect_no_incomplete_shards(dir / "d");
  for (const dataset::ShardRecord& shard : manifest.shards)
    EXPECT_EQ(shard.sha256, sha256_file(dir / "d" / shard.file));
}

TEST(GenerateCrash, FullDiskGivesAClearErrorAndNoCompleteLookingFile) {
  ScratchDir dir;
  // No file may grow past 4 MB: the first 40-triplet shard (~10 MB) fails midway, as on a full
  // disk (EFBIG instead of ENOSPC, the same path through the code).
  const Child child = spawn(plan_args(dir / "d"), dir / "d.log", 4'000'000);
  EXPECT_EQ(wait_for(child), 1);
  const std::string log = testing::read_text(dir / "d.log");
  EXPECT_NE(log.find("smplsynth: error: "), std::string::npos) << log;
  EXPECT_NE(log.find("train/shard-00000.h5.partial"), std::string::npos) << log;
  EXPECT_FALSE(dataset::read_manifest(dir / "d/manifest.json").complete);
  EXPECT_FALSE(fs::exists(dir / "d/dataset.h5"));
  expect_no_incomplete_shards(dir / "d");
  for (const auto& entry : fs::recursive_directory_iterator(dir / "d"))
    EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
}

}  // namespace
// `ulimit -f` as a shell sets it, SIGXFSZ at its default: the binary ignores the signal, so the
// write fails, the error names the file and nothing is left (it was killed by the signal, with
// no message and a partial file left).
TEST(GenerateCrash, AFileSizeLimitIsAnErrorNotASignal) {
  ScratchDir dir;
  fs::create_directories(dir / "out");
  const Child child = spawn(
      {SMPLSYNTH_BINARY, "forward", "--params", testing::data_path("tiny_forward_ref.npz").string(),
       "--out", (dir / "out/o.npz").string()},
      dir / "forward.log", 65'536, FileSizeSignal::kDefault);
  EXPECT_EQ(wait_for(child), 1);
  const std::string log = testing::read_text(dir / "forward.log");
  EXPECT_NE(log.find("smplsynth: error: "), std::string::npos) << log;
  EXPECT_NE(log.find("File too large"), std::string::npos) << log;
  EXPECT_TRUE(fs::is_empty(dir / "out"));
}

}  // namespace smplsynth
