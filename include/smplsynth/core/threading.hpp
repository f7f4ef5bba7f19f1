// How many threads parallel work uses. All parallel loops in smplsynth are OpenMP loops whose
// results do not depend on the thread count (see docs/design.md §3, determinism).
#pragma once

namespace smplsynth {

// The most threads a caller may ask for: far above any machine's cores, far below what makes the
// OpenMP runtime fail to create its team.
inline constexpr int kMaxThreads = 1024;

// `requested` threads, or all processors when requested is 0; Error naming "threads" for a count
// outside [0, kMaxThreads].
int resolve_thread_count(int requested);

// Sets the thread count for the parallel loops that follow (OpenMP's default team size).
void set_thread_count(int requested);

// The team size the next parallel loop will use.
int thread_count();

// Ends the OpenMP threads that wait between the calling thread's parallel loops; its next loop
// starts new ones. fork() copies only the calling thread, and a child that kept their pool would
// hand its next loop to threads it does not have and wait for them for ever: call this just
// before a fork (the Python module does, for every os.fork).
void end_waiting_threads();

// Sets the calling thread's team size for the scope and restores the earlier one after.
class ScopedThreadCount {
 public:
  explicit ScopedThreadCount(int count) : earlier_(thread_count()) { set_thread_count(count); }
  ~ScopedThreadCount() { set_thread_count(earlier_); }
  ScopedThreadCount(const ScopedThreadCount&) = delete;
  ScopedThreadCount& operator=(const ScopedThreadCount&) = delete;

 private:
  int earlier_;
};

}  // namespace smplsynth
