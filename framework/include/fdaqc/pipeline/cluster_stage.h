#pragma once
// The clustering stage of an analysis (paper §3.3, docs/analysis.md): everything after the
// pairwise matrices — symmetrise, normalise, β sweep with the configured clusterer, the
// paper's in-sample β*, the label-free and nested leave-one-out β selections, clusters,
// scores, PERMANOVA, MDS and figures. Used by the analyze task (`fdaqc analyze`, `fdaqc
// merge`) and by `fdaqc cluster` on matrices from anywhere, so both write the same files.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/config/run_config.h"
#include "fdaqc/interfaces/clusterer.h"
#include "fdaqc/pipeline/run_folder.h"

namespace fdaqc {

struct ClusterStageInput {
  std::vector<std::string> ids;     ///< #n specimen ids
  std::vector<std::string> labels;  ///< #n labels (strings; scoring only)
  /// The β = 1 term (boundary, e.g. d_FDA) and the β = 0 term (interior, e.g. d_QC), #n by n,
  /// directed (row = source) or already symmetric. An empty `interior` (0 by 0) clusters
  /// `boundary` as it is (one β row, β = 1, no normalisation).
  Eigen::MatrixXd boundary, interior;
  std::string boundary_name = "d_fda";  ///< file stems of the written matrices
  std::string interior_name = "d_qc";
  /// Ordered pairs (source, target) whose map kept flipped faces (not bijective).
  std::vector<std::pair<int, int>> non_bijective;
  /// False when the flags are unknown (matrices without a pairs table): scores.csv then says
  /// so instead of a count, and analysis.non_bijective is not applied.
  bool non_bijective_known = true;
};

/// Runs the clustering stage into `folder`: matrices/<boundary>.csv, <interior>.csv, their
/// _normalised versions and d_combined_best_beta.csv; beta_sweep.csv, clusters.csv,
/// scores.csv, permanova.csv (≥ 2 labels), mds.csv, warnings (warnings.txt), figures when
/// options.figures (drawn as `figures` says). `seed` seeds PERMANOVA; `threads` (≥ 1) workers run
/// the nested leave-one-out sweeps (the results do not depend on it). Warnings (nearly empty graph,
/// non-bijective maps) go to stderr, run.log and warnings.txt. Throws InputError for mismatched
/// sizes, a bad matrix or analysis.non_bijective = fail with a flagged map; whatever the clusterer
/// throws.
void run_cluster_stage(const ClusterStageInput& input, const AnalysisOptions& options,
                       const Clusterer& clusterer, const std::string& clusterer_name, int seed,
                       RunFolder& folder, int threads = 1, const FiguresConfig& figures = {});

/// A warning of a run: "fdaqc: warning: <text>" on stderr, a "warning: <text>" line in
/// run.log and a line in warnings.txt of the run folder (the run's summary of what to check).
void report_warning(RunFolder& folder, const std::string& text);

}  // namespace fdaqc
