#pragma once
// The MPI mode of `taws bench` (built when MPI is found; `mpirun -np P taws
// bench ...`): rank r of P runs shard r/P of the sweep into its own database
// OUT.rank-r, then rank 0 merges every rank database into OUT. A rank's
// database is its journal: a restarted MPI sweep resumes from them and from
// OUT, whatever P is now.
#include <atomic>
#include <cstdlib>

#include "taws/bench/BenchRunner.h"

namespace taws {

// True when the environment shows an MPI launch (OpenMPI, PMI or PMIx).
inline bool mpi_launch_detected() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

// Runs the sweep over the ranks; returns this rank's exit code (0 when the
// sweep finished and was merged, 130 when interrupted, 2 on bad input).
int run_mpi_sweep(BenchConfig config, const StopToken& stop);

}  // namespace taws
