#pragma once
// The pairwise engine (SPEC §7, §9): every ordered pair i ≠ j of a collection is registered and
// mapped. Threads work over source shapes, so each thread factors the μ = 0 LBS system of a
// source once and reuses it for all its targets. Per-pair results go to a journal (JSON lines)
// as they finish: a killed run resumes from it and ends with identical results. Work can be
// split into shards (sources i with i mod n = k) and merged afterwards.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/core/specimen.h"
#include "fdaqc/pipeline/map_pair.h"
#include "fdaqc/pipeline/resolve.h"

namespace fdaqc {

class ProgressReporter;
class RunFolder;
struct RunFingerprint;

/// One ordered pair's outcome, one journal line.
struct PairRecord {
  int i = 0;  ///< source index (0-based, manifest order)
  int j = 0;  ///< target index
  bool ok = false;
  double d_fda = 0.0;
  double d_qc = 0.0;
  std::vector<double> metrics;  ///< one per extra metric plugin, in config order
  int flipped_faces = 0;
  int iterations = 0;
  double landmark_residual_max = 0.0;
  std::string status;  ///< map status (success, fallback, ...) or "error"
  std::string branch;  ///< corrector branch
  std::string error;   ///< reason when !ok
  double ms = 0.0;     ///< registration + map time
};

/// "k/n": this process does the sources i with i mod n == k.
struct Shard {
  int index = 0;
  int count = 1;
  /// Parses "k/n" (0 ≤ k < n); throws ConfigError otherwise.
  static Shard parse(const std::string& text);
  bool owns_source(int i) const { return i % count == index; }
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
};

struct PairwiseResult {
  std::vector<std::string> ids;
  std::vector<PairRecord> records;  ///< sorted by (i, j)
  int failed = 0;
  double shape_prep_ms = 0.0;  ///< total of meshing + SRVF preparation
};

/// Runs every ordered pair owned by the shard. Errors of one pair are recorded, not thrown.
/// Throws InputError if a specimen cannot be prepared (invalid outline, landmark count).
PairwiseResult run_pairwise(const std::vector<Specimen>& specimens,
                            const ResolvedPipeline& pipeline, const PairwiseOptions& options,
                            ProgressReporter* progress, RunFolder* folder);

/// Reads a journal (a truncated last line from a killed run is ignored). Throws IOError naming
/// the file and line for any other malformed line.
std::vector<PairRecord> read_journal(const std::filesystem::path& journal);
/// One JSON line for a record (full double precision, so a resumed run is byte-identical).
std::string journal_line(const PairRecord& record);

/// Directed #n by n matrix of a record field (diagonal 0). Failed pairs take the value of the
/// reverse direction if that one succeeded (and are listed in `filled`); throws SolverError
/// naming the pair if neither direction succeeded or a pair is absent.
Eigen::MatrixXd directed_matrix(const std::vector<PairRecord>& records, int n,
                                double PairRecord::*field,
                                std::vector<std::pair<int, int>>* filled = nullptr);
Eigen::MatrixXd directed_metric_matrix(const std::vector<PairRecord>& records, int n,
                                       size_t metric_index);

}  // namespace fdaqc
