#pragma once
// The pairwise analysis across the ranks of an MPI job (docs/scaling.md):
//   mpirun -n P fdaqc analyze CONFIG [--threads T]
// Every rank loads the dataset and prepares every shape (each source needs every target).
// Rank 0 hands the sources out one at a time to whichever rank asks (sources differ in cost),
// computes sources itself on its own threads, journals every record as it arrives and writes
// the run folder exactly as a single process does. Ranks ≠ 0 compute on T threads and send
// their records to rank 0; they write nothing. This header does not include <mpi.h>: a build
// without MPI (FDAQC_WITH_MPI=OFF) has the same interface and refuses to run as several ranks.
#include <vector>

#include "fdaqc/config/run_config.h"
#include "fdaqc/pipeline/pairwise.h"
#include "fdaqc/pipeline/resolve.h"

namespace fdaqc::mpi {

/// True if this build can run as an MPI job.
bool built_with_mpi();

/// The MPI job of this process: one object, made first in main(). MPI is initialised only when
/// a launcher started the process, so a plain `fdaqc` stays a plain process.
class Session {
 public:
  Session(int* argc, char*** argv);
  /// Ranks that never reached the pairs (bad config, --help, an error) tell the others so, so
  /// no rank waits forever; then MPI is finalised.
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// The session made in main(); nullptr in a process without one (tests, benchmarks).
  static Session* current();
  /// MPI is initialised (launched by mpirun/srun, and built with MPI).
  bool active() const { return active_; }
  int rank() const { return rank_; }
  /// Ranks of the job; in a build without MPI, the ranks the launcher started as far as the
  /// environment says (OMPI_COMM_WORLD_SIZE, PMI_SIZE), so the CLI can refuse to run them.
  int size() const { return size_; }

  /// Rank 0's engine: hands sources to the other ranks and gathers their records.
  /// Requires active().
  PairEngine& coordinator();

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

/// What a rank ≠ 0 does for `fdaqc analyze`: loads the dataset of `loaded`, prepares every
/// shape on `threads` threads, then computes the sources rank 0 hands out until rank 0 has none
/// left. Throws the error that stopped it (its own, or Error saying that rank 0 stopped the
/// job); rank 0 writes the run folder and its status.
void serve_analyze(const LoadedConfig& loaded, const ResolvedPipeline& pipeline, int threads);

}  // namespace fdaqc::mpi
