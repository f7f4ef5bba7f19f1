// The one seam between dataset generation and MPI (docs/scale-out.md): the ranks of a job and
// the single collective they need. The MPI implementation lives in the command (src/cli/mpi_job),
// compiled only with -DSMPLSYNTH_MPI=ON, so the library itself never depends on MPI.
#pragma once
#include <string>
#include <vector>

namespace smplsynth::dataset {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const = 0;  // 0 ≤ rank < size
  virtual int size() const = 0;
  // Every rank's `mine`, in rank order, on every rank. Collective: each rank must call it the
  // same number of times, which is why generation reports failures through it instead of
  // throwing past it (a rank that left early would leave the others waiting for ever).
  virtual std::vector<std::string> all_gather(const std::string& mine) = 0;
};

}  // namespace smplsynth::dataset
