#include "smplsynth/core/threading.hpp"

#include <omp.h>
#include <pthread.h>

#include <string>
#include <vector>

#include "smplsynth/core/error.hpp"

namespace smplsynth {

int resolve_thread_count(int requested) {
  if (requested < 0 || requested > kMaxThreads)
    fail("threads", "expected 0 (all cores) to " + std::to_string(kMaxThreads) + ", got " +
                        std::to_string(requested));
  return requested > 0 ? requested : omp_get_num_procs();
}

namespace {

// How many of `count` threads the system lets this process run at once (the caller's included),
// started as libgomp starts a team (default attributes, so the same stack size) and all alive
// together: libgomp ends the process with a bare "libgomp: Thread creation failed" instead.
int startable_threads(int count) {
  std::vector<pthread_t> started;
  started.reserve(static_cast<std::size_t>(count));
  for (int i = 1; i < count; ++i) {
    pthread_t thread;
    if (pthread_create(
            &thread, nullptr, +[](void*) -> void* { return nullptr; }, nullptr) != 0)
      break;
    started.push_back(thread);
  }
  for (const pthread_t thread : started)
    pthread_join(thread, nullptr);
  return static_cast<int>(started.size()) + 1;
}

}  // namespace

void set_thread_count(int requested) {
  const int count = resolve_thread_count(requested);
  // More threads than cores is where a memory or process limit can refuse them; fewer always fit.
  if (count > omp_get_num_procs()) {
    const int possible = startable_threads(count);
    if (possible < count)
      fail("threads", "cannot run " + std::to_string(count) + " threads here (the system started " +
                          std::to_string(possible) +
                          "; a memory or process limit?); ask for fewer");
  }
  omp_set_num_threads(count);
}

int thread_count() {
  return omp_get_max_threads();
}

void end_waiting_threads() {
  // Only the calling thread's pool is ended (its threads are joined); inside a parallel loop,
  // where no fork is made, the call refuses and changes nothing.
  omp_pause_resource_all(omp_pause_soft);
}

}  // namespace smplsynth
