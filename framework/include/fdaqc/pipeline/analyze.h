#pragma once
// The `analyze` task (paper §3.3, docs/method.md §7): all ordered pairs → D_FDA, D_QC (+ metric
// matrices) → symmetrise → robust-normalise → β sweep with the configured clusterer → β*,
// clusters, scores, PERMANOVA, MDS, figures. With a shard, only the shard's pairs are computed
// and `fdaqc merge` finishes the analysis.
#include <filesystem>
#include <vector>

#include "fdaqc/config/run_config.h"
#include "fdaqc/pipeline/pairwise.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"

namespace fdaqc {

struct AnalyzeRequest {
  int threads = 1;
  bool resume = false;
  Shard shard;
  /// Where the pairs are computed (e.g. the ranks of an MPI job); nullptr = this process.
  PairEngine* engine = nullptr;
};

/// Runs the analyze task into `folder` (journal: folder/pairs.journal.jsonl).
void run_analyze(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                 const AnalyzeRequest& request, RunFolder& folder);

/// Before `--resume` touches the run folder `dir`: loads the dataset and checks the journal's
/// fingerprint against this config and dataset (pipeline/fingerprint.h). Throws InputError
/// naming what changed, so a refused resume leaves the folder as it was.
void check_resumable(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                     const std::filesystem::path& dir);

/// From complete pair records to every matrix, table and figure of the analysis.
/// Throws SolverError naming a pair that failed in both directions.
void finish_analysis(const std::vector<Specimen>& specimens, const std::vector<PairRecord>& records,
                     const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                     RunFolder& folder);

/// `fdaqc merge`: reads the journals of shard run folders (same resolved config) and finishes
/// the analysis into `folder`. Throws InputError if the shards do not cover every pair.
void merge_shards(const std::vector<std::filesystem::path>& shard_folders,
                  const LoadedConfig& loaded, const ResolvedPipeline& pipeline, RunFolder& folder);

}  // namespace fdaqc
