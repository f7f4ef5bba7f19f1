// How many threads parallel work uses. All parallel loops in smplsynth are OpenMP loops whose
// results do not depend on the thread count (see docs/design.md §3, determinism).
#pragma once

namespace smplsynth {

// `requested` threads, or all processors when requested <= 0.
int resolve_thread_count(int requested);

// Sets the thread count for the parallel loops that follow (OpenMP's default team size).
void set_thread_count(int requested);

// The team size the next parallel loop will use.
int thread_count();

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
