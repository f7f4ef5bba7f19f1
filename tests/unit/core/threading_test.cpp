// Tests for smplsynth/core/threading.hpp: thread counts the system cannot run are an Error, not
// libgomp's bare "Thread creation failed" and the end of the process.
#include "smplsynth/core/threading.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "smplsynth/core/error.hpp"

namespace smplsynth {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;  // its shadow memory does not fit a small address space
#else
constexpr bool kAddressSanitizer = false;
#endif

// In a child process whose address space is limited to 2 GiB, 1024 threads of the default 8 MiB
// stacks cannot all start: set_thread_count must say so. Exit 0 when it does.
int child_asking_for_too_many_threads() {
  rlimit limit{};
  limit.rlim_cur = limit.rlim_max = rlim_t{2} << 30;
  if (setrlimit(RLIMIT_AS, &limit) != 0) return 2;
  try {
    set_thread_count(kMaxThreads);
  } catch (const Error& error) {
    const std::string text = error.what();
    return text.find("threads: cannot run 1024 threads here") != std::string::npos ? 0 : 3;
  }
  return 4;  // accepted
}

TEST(Threading, CountsTheSystemCannotRunAreAnError) {
  if (kAddressSanitizer) GTEST_SKIP() << "a 2 GiB address space is too small for ASan";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(child_asking_for_too_many_threads());
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "2: setrlimit failed, 3: another message, 4: accepted";
}

TEST(Threading, CountsTheSystemCanRunAreKept) {
  set_thread_count(3);
  EXPECT_EQ(thread_count(), 3);
  set_thread_count(0);
  EXPECT_GE(thread_count(), 1);
}

}  // namespace
}  // namespace smplsynth
