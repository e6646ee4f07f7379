#pragma once
// What `fdaqc` does differently when mpirun or srun starts it as the ranks of an MPI job
// (docs/scaling.md): only the pairwise analysis runs across ranks; rank 0 writes the run folder
// and the others compute pairs for it.
#include "fdaqc/config/run_config.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"

namespace fdaqc {
class PairEngine;
}

namespace fdaqc::cli {

struct RunRequest;

/// Refuses a run that cannot go across ranks (a task other than analyze, fdaqc merge, a build
/// without MPI started as several ranks) with a ConfigError; on a rank other than 0, serves
/// rank 0's pairs and returns true: that rank has nothing else to do.
bool serve_as_mpi_rank(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                       const RunRequest& request, int threads);

/// On rank 0 of an MPI job: records the ranks in `provenance` and returns the engine that
/// spreads the pairs over them; nullptr in a plain process.
PairEngine* mpi_pair_engine(Provenance& provenance);

}  // namespace fdaqc::cli
