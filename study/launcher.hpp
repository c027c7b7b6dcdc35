// Whether an MPI launcher started this process, and among how many ranks: read from the
// environment it sets (Open MPI's mpirun: OMPI_COMM_WORLD_SIZE; MPICH's Hydra and Slurm's srun
// through PMI: PMI_SIZE), so that it is known before, and without, MPI.
#pragma once

#include <cstdlib>

namespace bridgemc::study {

// 1 when no launcher (or a launcher of one rank) started this process.
inline long LauncherRanks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(name)) {
      char* end = nullptr;
      const long n = std::strtol(v, &end, 10);
      if (end != v && n > 1) return n;
    }
  }
  return 1;
}

}  // namespace bridgemc::study
