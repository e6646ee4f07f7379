#include "mpi_support.h"

#include "fdaqc/core/errors.h"
#include "fdaqc/mpi/engine.h"
#include "run_support.h"

namespace fdaqc::cli {

bool serve_as_mpi_rank(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                       const RunRequest& request, int threads) {
  const mpi::Session* session = mpi::Session::current();
  if (!session || session->size() <= 1) return false;
  if (!mpi::built_with_mpi())
    throw ConfigError("started as " + std::to_string(session->size()) +
                      " ranks (mpirun/srun), but this fdaqc was built without MPI: each would "
                      "run the whole analysis; run it once, or rebuild with Open MPI "
                      "(libopenmpi-dev, cmake -DFDAQC_WITH_MPI=ON)");
  if (loaded.config.task != "analyze" || !request.merge_from.empty())
    throw ConfigError(std::string("only the pairwise analysis (fdaqc analyze, task analyze) runs "
                                  "across MPI ranks; run ") +
                      (request.merge_from.empty()
                           ? "task '" + loaded.config.task + "' of " + loaded.file
                           : std::string("fdaqc merge")) +
                      " without mpirun");
  if (session->rank() == 0) return false;
  mpi::serve_analyze(loaded, pipeline, threads);
  return true;
}

PairEngine* mpi_pair_engine(Provenance& provenance) {
  mpi::Session* session = mpi::Session::current();
  if (!session || !session->active()) return nullptr;
  provenance.mpi_ranks = session->size();
  return &session->coordinator();
}

}  // namespace fdaqc::cli
