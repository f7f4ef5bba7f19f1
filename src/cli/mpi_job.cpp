#include "mpi_job.hpp"

#include <cstdlib>
#include <string>

#include "smplsynth/core/error.hpp"

#if SMPLSYNTH_MPI
#include <mpi.h>

#include <numeric>
#endif

namespace smplsynth::cli {

#if SMPLSYNTH_MPI
namespace {

// mpirun (Open MPI's, or a PMI/PMIx launcher such as srun) tells its processes so. Without it,
// MPI_Init would start a singleton job, which is slow and refuses to run as root.
bool started_by_launcher() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(variable) != nullptr) return true;
  return false;
}

// One MPI_Init_thread / MPI_Finalize pair. MPI's default error handler aborts the whole job with
// its message, so MPI's own failures never leave a rank waiting. Only the thread that made the
// object calls MPI (generation's worker threads never do): MPI_THREAD_FUNNELED.
class MpiJob final : public dataset::Communicator {
 public:
  MpiJob() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiJob() override { MPI_Finalize(); }
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::vector<std::string> all_gather(const std::string& mine) override {
    // 1. Every rank's length, then 2. every rank's bytes at their offsets.
    int length = static_cast<int>(mine.size());
    std::vector<int> lengths(size_), offsets(size_);
    MPI_Allgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, MPI_COMM_WORLD);
    std::exclusive_scan(lengths.begin(), lengths.end(), offsets.begin(), 0);
    std::string all(static_cast<std::size_t>(offsets.back() + lengths.back()), '\0');
    MPI_Allgatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(),
                   MPI_CHAR, MPI_COMM_WORLD);
    std::vector<std::string> each;
    for (int rank = 0; rank < size_; ++rank)
      each.push_back(all.substr(offsets[rank], lengths[rank]));
    return each;
  }

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace

std::unique_ptr<dataset::Communicator> join_mpi_job() {
  if (!started_by_launcher()) return nullptr;
  return std::make_unique<MpiJob>();
}
#else
// Started by mpirun with several ranks, a build without MPI would have each of them write the
// whole dataset into the same folder.
std::unique_ptr<dataset::Communicator> join_mpi_job() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* size = std::getenv(variable); size != nullptr && std::string(size) != "1")
      fail(std::string(variable) + "=" + size,
           "this smplsynth was built without MPI; build it with -DSMPLSYNTH_MPI=ON (cmake "
           "--preset mpi) to run under mpirun, or use --shard-range (docs/scale-out.md)");
  return nullptr;
}
#endif

}  // namespace smplsynth::cli
