// Standard output is part of a command's result: a write to it that fails (a full disk, /dev/full)
// is an error, both for the real process and for run() in-process.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <streambuf>

#include "cli/run_smplsynth.hpp"
#include "support/test_data.hpp"

extern char** environ;

namespace smplsynth::cli {
namespace {

namespace fs = std::filesystem;
using smplsynth::testing::data_path;
using smplsynth::testing::read_text;
using smplsynth::testing::ScratchDir;

// The built `smplsynth` with `args`, its standard output opened on `stdout_path` (a device such as
// /dev/full, or a file it creates) and its stderr in `log`; its exit status.
int run_binary_to(const std::vector<std::string>& args, const fs::path& stdout_path,
                  const fs::path& log) {
  std::vector<std::string> argv_text{SMPLSYNTH_BINARY};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_text)
    argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, stdout_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (spawned != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Each command with what its standard output must hold when it can be written.
struct PrintingCommand {
  std::vector<std::string> args;
  std::string printed;
};

TEST(StandardOutput, AWriteErrorIsAFailureNamingWhy) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  const std::vector<PrintingCommand> commands{
      {{"model", "info"}, "vertices:    6890"},
      {{"ranges", "validate", data_path("../../ranges/npt-code.toml").string()}, "left_knee"},
      {{"ranges", "diff", "npt-code", "npt-code-straight"},
       "left_knee.x         [0, 100] -> [0, 10]"},
      {{"--help"}, "Usage"},
  };
  const ScratchDir dir;
  for (const PrintingCommand& command : commands) {
    const std::string name = command.args.front() + " " + command.args.back();
    EXPECT_EQ(run_binary_to(command.args, "/dev/full", dir / "full.log"), 1) << name;
    const std::string said = read_text(dir / "full.log");
    EXPECT_NE(said.find("smplsynth: error: write error: No space left on device\n"),
              std::string::npos)
        << name << ": " << said;

    EXPECT_EQ(run_binary_to(command.args, dir / "out.txt", dir / "file.log"), 0)
        << name << ": " << read_text(dir / "file.log");
    EXPECT_NE(read_text(dir / "out.txt").find(command.printed), std::string::npos) << name;
    EXPECT_EQ(read_text(dir / "file.log").find("write error"), std::string::npos) << name;
  }
}

// A stream buffer that takes nothing, as a full disk.
class RefusingBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type) override { return traits_type::eof(); }
  std::streamsize xsputn(const char*, std::streamsize) override { return 0; }
  int sync() override { return -1; }
};

TEST(StandardOutput, RunReportsAnOutputStreamThatFailed) {
  RefusingBuffer refusing;
  std::ostream out(&refusing);
  std::ostringstream err;
  EXPECT_EQ(run({"--version"}, out, err), kExitFailure);
  EXPECT_NE(err.str().find("smplsynth: error: write error: the output stream failed"),
            std::string::npos)
      << err.str();

  // A command that fails keeps its own status; the write error is said as well.
  std::ostringstream usage_err;
  EXPECT_EQ(run({"model", "info", "--no-such-flag"}, out, usage_err), kExitUsage);
  EXPECT_NE(usage_err.str().find("write error"), std::string::npos) << usage_err.str();
}

}  // namespace
}  // namespace smplsynth::cli
