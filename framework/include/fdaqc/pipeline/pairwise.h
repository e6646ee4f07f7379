#pragma once
// The pairwise engine (docs/method.md §7, §9): every ordered pair i ≠ j of a collection is
// registered and mapped. Threads work over source shapes, so each thread factors the μ = 0 LBS
// system of a source once and reuses it for all its targets. Per-pair results go to a journal (JSON
// lines) as they finish: a killed run resumes from it and ends with identical results. Work can be
// split into shards (sources i with i mod n = k) and merged afterwards. Where the sources are
// computed is a PairEngine: this process's threads by default, or the ranks of an MPI job
// (fdaqc/mpi/engine.h, docs/scaling.md).
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/core/record.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/pipeline/map_pair.h"
#include "fdaqc/pipeline/resolve.h"

namespace fdaqc {

class ProgressReporter;
class RunFolder;
struct RunFingerprint;

/// One ordered pair's outcome: one journal line, one row of pairs.csv. Its fields are declared
/// once (fields() below) and every writer and reader follows that list (fdaqc/core/record.h).
struct PairRecord {
  int i = 0;              ///< source index (0-based, manifest order)
  int j = 0;              ///< target index
  std::string source;     ///< source specimen id
  std::string target;     ///< target specimen id
  MetricValues metrics;   ///< d_fda, d_qc, then the configured metric plugins (NaN = missing)
  int flipped_faces = 0;  ///< faces with |mu| >= 1 in the final map
  int iterations = 0;     ///< overlap-corrector iterations
  double landmark_residual_max = 0.0;
  std::string status;  ///< map status (success, fallback, ...) or "error"
  std::string branch;  ///< corrector branch
  double ms = 0.0;     ///< registration + map time, rounded to microseconds
  std::string error;   ///< reason when the pair failed, or the metrics that could not be evaluated

  /// The pair was mapped (its metrics may still be missing individually).
  bool ok() const { return status != "error"; }
  /// Metric `name` of this pair (NaN if missing or absent).
  double metric(const std::string& name) const { return metric_value(metrics, name); }

  template <class V>
  void visit(V& v) {
    fields(*this, v);
  }
  template <class V>
  void visit(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& r, V& v) {
    v.field("i", r.i, "source index (0-based, manifest order)");
    v.field("j", r.j, "target index (0-based)");
    v.field("source", r.source, "source specimen id");
    v.field("target", r.target, "target specimen id");
    v.metrics(r.metrics);
    v.field("flipped_faces", r.flipped_faces, "faces with |mu| >= 1 in the final map");
    v.field("iterations", r.iterations, "overlap-corrector iterations");
    v.field("landmark_residual_max", r.landmark_residual_max,
            "largest landmark residual (target units)");
    v.field("status", r.status, "map status, or error");
    v.field("branch", r.branch, "overlap-corrector branch");
    v.field("ms", r.ms, "registration + map time (ms)");
    v.field("error", r.error, "why the pair or one of its metrics failed");
  }
};

/// "k/n": this process does the sources i with i mod n == k.
struct Shard {
  int index = 0;
  int count = 1;
  /// Parses "k/n" (0 ≤ k < n); throws ConfigError otherwise.
  static Shard parse(const std::string& text);
  bool owns_source(int i) const { return i % count == index; }
};

/// The pairs of one source still to compute: the unit of work of the pairwise engine (the
/// source's μ = 0 LBS system is factored once for all its targets, docs/method.md §9).
struct SourceWork {
  int source = 0;
  std::vector<int> targets;  ///< in increasing order
};

/// How the two directions of a pair are registered (config `registration`,
/// docs/registration.md "One registration per unordered pair").
struct PairRegistrationOptions {
  /// j → i (i < j) is invert_registration() of i → j; false: both directions are registered.
  bool once_per_pair = true;
  /// With once_per_pair: a derived j → i whose map keeps flipped faces (a warp inverted from
  /// i → j can be steep where the DP's own j → i warp is not, and squeeze boundary samples) is
  /// registered directly as well; the map with fewer flipped faces is kept (the derived one on
  /// a tie), so the choice depends on the pair alone.
  bool register_folded_reverse = true;
  /// Memory for i → j results kept until their j → i is mapped. A result dropped for lack of
  /// room is registered again when needed (the same deterministic result), so only the time
  /// depends on it.
  std::size_t cache_bytes = std::size_t{256} << 20;
};

/// The options of the config's `registration` section.
inline PairRegistrationOptions pair_registration_options(const RegistrationOptions& config) {
  PairRegistrationOptions o;
  o.once_per_pair = config.once_per_pair;
  o.register_folded_reverse = config.register_folded_reverse;
  o.cache_bytes = static_cast<std::size_t>(config.pair_cache_mb) << 20;
  return o;
}

class PairRegistrationCache;

/// The prepared shapes of a collection and the per-source computation over them: what every
/// worker of a pairwise run (a thread, or an MPI rank) runs. Keeps references to `specimens`
/// and `pipeline`, which must outlive it.
class PairMapper {
 public:
  /// Prepares every shape (resampling, SRVF, meshing) on `threads` threads. Throws InputError
  /// naming the specimen if one cannot be prepared (invalid outline, landmark count).
  PairMapper(const std::vector<Specimen>& specimens, const ResolvedPipeline& pipeline,
             int n_samples, bool use_landmarks, int threads,
             const PairRegistrationOptions& registration = {});
  ~PairMapper();

  /// Maps the source of `work` to each of its targets, in order, and calls `emit` with each
  /// pair's record as it finishes. The error of one pair is recorded in its record (status
  /// "error"), not thrown; what `emit` throws is passed on. Returns early, between two pairs,
  /// once `stop` is set.
  void map_source(const SourceWork& work, const std::function<void(const PairRecord&)>& emit,
                  const std::atomic<bool>* stop = nullptr) const;

  int size() const { return static_cast<int>(shapes_.size()); }
  const ResolvedPipeline& pipeline() const { return pipeline_; }
  /// Wall time of the shape preparation.
  double prep_ms() const { return prep_ms_; }

  /// Registrations run by this mapper so far: `registered` by the registrar (with
  /// once_per_pair, `repeated` of them a second time because the cache had dropped the result),
  /// `derived` by inversion.
  struct RegistrationCounts {
    long registered = 0;
    long repeated = 0;
    long derived = 0;
    long folded_reverse = 0;       ///< derived j → i maps registered again directly
    long folded_reverse_kept = 0;  ///< of those, direct maps kept (fewer flipped faces)
  };
  RegistrationCounts registration_counts() const;

 private:
  // The registration of the ordered pair (i, j): registered, or with once_per_pair the
  // registration min → max (cached or computed here) for i < j and its inverse for i > j.
  RegistrationResult registration(int i, int j) const;
  mutable std::atomic<long> folded_reverse_{0}, folded_reverse_kept_{0};

  const std::vector<Specimen>& specimens_;
  const ResolvedPipeline& pipeline_;
  std::vector<PreparedShape> shapes_;
  double prep_ms_ = 0.0;
  PairRegistrationOptions registration_options_;
  std::unique_ptr<PairRegistrationCache> cache_;  ///< shared by the threads of map_source()
};

/// Where the sources of a pairwise run are computed.
class PairEngine {
 public:
  virtual ~PairEngine() = default;
  /// Computes every pair of `work` (with `mapper` here, and its copies elsewhere) on `threads`
  /// threads per process, and calls `accept` with each record, one call at a time, as results
  /// arrive. If `accept` throws, the engine stops its workers and rethrows; a worker that
  /// cannot go on makes run() throw an Error naming it.
  virtual void run(const std::vector<SourceWork>& work, const PairMapper& mapper, int threads,
                   const std::function<void(const PairRecord&)>& accept) = 0;
  /// Pairs computed by each process of the last run (index = MPI rank); empty when all ran in
  /// this process.
  virtual std::vector<long> pairs_per_process() const { return {}; }
};

struct PairwiseOptions {
  int n_samples = 200;
  bool use_landmarks = true;
  int threads = 1;
  Shard shard;
  std::filesystem::path journal;  ///< JSON-lines journal; empty = none
  bool resume = false;            ///< skip pairs already in the journal
  /// Written as the journal's first line; on resume the journal's header must match it, else
  /// InputError names what changed. Required for resume.
  const RunFingerprint* fingerprint = nullptr;
  /// Where the pairs are computed; nullptr = on `threads` threads of this process.
  PairEngine* engine = nullptr;
  PairRegistrationOptions registration;  ///< one registration per unordered pair, or two
};

struct PairwiseResult {
  std::vector<std::string> ids;
  std::vector<PairRecord> records;  ///< sorted by (i, j)
  int failed = 0;
  double shape_prep_ms = 0.0;  ///< total of meshing + SRVF preparation
  /// Pairs computed by each process (index = MPI rank), from PairEngine::pairs_per_process();
  /// empty for a run in one process. Pairs taken from the journal are not counted.
  std::vector<long> pairs_per_process;
};

/// Runs every ordered pair owned by the shard. Errors of one pair are recorded, not thrown.
/// Once SIGINT/SIGTERM arrives (pipeline/interrupt.h) the pairs in progress are finished and
/// journalled, and Interrupted is thrown.
/// Throws InputError if a specimen cannot be prepared (invalid outline, landmark count).
PairwiseResult run_pairwise(const std::vector<Specimen>& specimens,
                            const ResolvedPipeline& pipeline, const PairwiseOptions& options,
                            ProgressReporter* progress, RunFolder* folder);

/// Reads a journal written with the metrics `metric_names` (a truncated last line from a killed
/// run is ignored). Throws IOError naming the file and line for any other malformed line,
/// including a line that lacks one of the metrics (a journal of another configuration).
std::vector<PairRecord> read_journal(const std::filesystem::path& journal,
                                     const std::vector<std::string>& metric_names);
/// One JSON line for a record (full double precision, so a resumed run is byte-identical).
std::string journal_line(const PairRecord& record);

/// Directed #n by n matrix of metric `name` (diagonal 0). Pairs that failed or whose value is
/// missing take the value of the reverse direction if that one has it (and are listed in
/// `filled`); throws SolverError naming the metric and the pair if neither direction has it.
Eigen::MatrixXd directed_matrix(const std::vector<PairRecord>& records, int n,
                                const std::string& name,
                                std::vector<std::pair<int, int>>* filled = nullptr);

}  // namespace fdaqc
