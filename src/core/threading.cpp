#include "smplsynth/core/threading.hpp"

#include <omp.h>

#include <string>

#include "smplsynth/core/error.hpp"

namespace smplsynth {

int resolve_thread_count(int requested) {
  if (requested < 0 || requested > kMaxThreads)
    fail("threads", "expected 0 (all cores) to " + std::to_string(kMaxThreads) + ", got " +
                        std::to_string(requested));
  return requested > 0 ? requested : omp_get_num_procs();
}

void set_thread_count(int requested) {
  omp_set_num_threads(resolve_thread_count(requested));
}

int thread_count() {
  return omp_get_max_threads();
}

}  // namespace smplsynth
