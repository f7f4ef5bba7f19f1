// The MPI job this process is a rank of (docs/scale-out.md). Only a build with -DSMPLSYNTH_MPI=ON
// knows MPI; in any other build, and in a process not started by mpirun, there is none.
#pragma once
#include <memory>

#include "smplsynth/dataset/communicator.hpp"

namespace smplsynth::cli {

// The ranks of the MPI job, initialised for the life of the returned object (MPI_Finalize when
// it goes); null when there is no job, and generate runs as one process.
std::unique_ptr<dataset::Communicator> join_mpi_job();

}  // namespace smplsynth::cli
