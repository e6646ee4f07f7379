#pragma once
// β sweep of the fused dissimilarity (paper §4.3, docs/analysis.md): for β = 0, 1/s, ..., 1
// cluster D(β) = β D̃_FDA + (1-β) D̃_QC, score against labels, pick β* (the paper's in-sample
// rule), the label-free β of the largest silhouette, and the nested leave-one-out estimate of
// how well the paper's rule does on a specimen it did not see.
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/analysis/scores.h"
#include "fdaqc/interfaces/clusterer.h"

namespace fdaqc::analysis {

struct BetaSweepOptions {
  int steps = 100;               ///< β_k = k/steps, k = 0..steps (101 values by default)
  double tie_tolerance = 1e-12;  ///< scores within this are ties (then NMI, purity, smaller β)
  NmiNormalisation nmi = NmiNormalisation::kGeometric;  ///< NMI of the rows and tie-breaks
};

struct BetaSweepRow {
  double beta = 0.0;
  int n_clusters = 0;
  int n_singletons = 0;
  double ari = 0.0;
  double nmi = 0.0;
  double purity = 0.0;
  double loo_1nn = 0.0;     ///< leave-one-out 1-NN accuracy of D(β) (label-free of the clusterer)
  double silhouette = 0.0;  ///< mean silhouette of the clustering on D(β) (label-free)
  GraphDiagnostics graph;   ///< the clusterer's graph at this β
};

struct BetaSweepResult {
  std::vector<BetaSweepRow> rows;  ///< one per β, ascending
  int best = 0;                    ///< index of β* in rows (the paper's rule: largest ARI)
  double best_beta = 0.0;
  int best_silhouette = 0;              ///< index of the row with the largest silhouette
  Clustering best_clustering;           ///< clustering of D(β*)
  Eigen::MatrixXd best_dissimilarity;   ///< D(β*), #n by n
  std::vector<Clustering> clusterings;  ///< clustering of every row
};

/// Runs the sweep. `fda_normalised`, `qc_normalised`: symmetric, normalised #n by n matrices
/// (robust_normalise(symmetrise(...))); `labels`: #n, 0-based, used only for scoring.
/// β* maximises ARI; ties (within tie_tolerance) by NMI, then purity, then the smallest β. The
/// silhouette row maximises the mean silhouette (ties: smallest β).
/// One matrix: an empty `qc_normalised` (0 by 0) gives a single row β = 1 with D = fda.
/// Throws InputError on shape mismatch or bad matrices; whatever the clusterer throws.
BetaSweepResult beta_sweep(const Eigen::MatrixXd& fda_normalised,
                           const Eigen::MatrixXd& qc_normalised, const Clusterer& clusterer,
                           const std::vector<int>& labels, const BetaSweepOptions& options = {});

/// Nested leave-one-out estimate of the paper's β selection (docs/analysis.md "Honest β").
struct NestedLooResult {
  std::vector<double> beta;        ///< #n: β* chosen by the paper's rule without specimen i
  std::vector<int> predicted;      ///< #n: label predicted for i (codes of canonical labels)
  std::vector<bool> by_neighbour;  ///< #n: i was alone in its cluster, so its 1-NN label is used
  double accuracy = 0.0;           ///< fraction of specimens whose label is predicted right
  double ari = 0.0;                ///< ARI of the predicted labels against the labels
  /// The same prediction rule at the in-sample β* (chosen with every label, i's included): the
  /// comparison that isolates what choosing β with i's own label is worth.
  std::vector<int> in_sample_predicted;
  double in_sample_accuracy = 0.0;
  double in_sample_ari = 0.0;
};

/// For each specimen i: the sweep on the other n-1 specimens (their submatrices and labels)
/// picks β*_{-i}; the full collection is clustered at β*_{-i} (`full.clusterings`, label-free);
/// i is predicted the majority label of the other members of its cluster (ties: the label of
/// the nearest such member under D(β*_{-i})), or the label of its nearest specimen if it is
/// alone. `full` must be beta_sweep() of the same inputs and options. `threads` workers (≥ 1)
/// share the specimens; the result does not depend on their number. Requires n ≥ 3
/// (InputError otherwise); whatever the clusterer throws on the n-1 subsets.
NestedLooResult nested_loo_beta(const Eigen::MatrixXd& fda_normalised,
                                const Eigen::MatrixXd& qc_normalised, const Clusterer& clusterer,
                                const std::vector<int>& labels, const BetaSweepResult& full,
                                const BetaSweepOptions& options = {}, int threads = 1);

/// Writes the table as CSV (header beta,n_clusters,n_singletons,ari,nmi,purity,loo_1nn,best,
/// silhouette,graph_edges,graph_isolated,graph_components,threshold_passes; the graph columns
/// are empty for a clusterer without a graph), atomically. IOError on failure.
void write_beta_sweep_csv(const BetaSweepResult& result, const std::filesystem::path& path);

}  // namespace fdaqc::analysis
