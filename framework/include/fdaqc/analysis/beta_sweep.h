#pragma once
// β sweep of the fused dissimilarity (SPEC §7, paper §4.3): for β = 0, 1/s, ..., 1 cluster
// D(β) = β D̃_FDA + (1-β) D̃_QC, score against labels, pick β*.
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/interfaces/clusterer.h"

namespace fdaqc::analysis {

struct BetaSweepOptions {
  int steps = 100;               ///< β_k = k/steps, k = 0..steps (101 values by default)
  double tie_tolerance = 1e-12;  ///< scores within this are ties (then NMI, purity, smaller β)
};

struct BetaSweepRow {
  double beta = 0.0;
  int n_clusters = 0;
  int n_singletons = 0;
  double ari = 0.0;
  double nmi = 0.0;
  double purity = 0.0;
  double loo_1nn = 0.0;  ///< leave-one-out 1-NN accuracy of D(β) (label-free of the clusterer)
};

struct BetaSweepResult {
  std::vector<BetaSweepRow> rows;  ///< one per β, ascending
  int best = 0;                    ///< index of β* in rows
  double best_beta = 0.0;
  Clustering best_clustering;          ///< clustering of D(β*)
  Eigen::MatrixXd best_dissimilarity;  ///< D(β*), #n by n
};

/// Runs the sweep. `fda_normalised`, `qc_normalised`: symmetric, normalised #n by n matrices
/// (robust_normalise(symmetrise(...))); `labels`: #n, 0-based, used only for scoring.
/// β* maximises ARI; ties (within tie_tolerance) by NMI, then purity, then the smallest β.
/// Throws InputError on shape mismatch or bad matrices; whatever the clusterer throws.
BetaSweepResult beta_sweep(const Eigen::MatrixXd& fda_normalised,
                           const Eigen::MatrixXd& qc_normalised, const Clusterer& clusterer,
                           const std::vector<int>& labels, const BetaSweepOptions& options = {});

/// Writes the table as CSV (header beta,n_clusters,n_singletons,ari,nmi,purity,loo_1nn,best),
/// atomically. IOError on failure.
void write_beta_sweep_csv(const BetaSweepResult& result, const std::filesystem::path& path);

}  // namespace fdaqc::analysis
