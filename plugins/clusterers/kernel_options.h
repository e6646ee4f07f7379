#pragma once
// Graph construction options shared by the clusterer plugins (docs/method.md §7: Gaussian kernel,
// then optional adaptive thresholding), and the helper that applies them.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/clusterer.h"

namespace fdaqc {

struct GraphOptions {
  /// Apply the adaptive thresholding of Choi et al. 2018 to the Gaussian kernel W.
  bool adaptive_threshold = true;
  /// λ of θ_i = mean(W_i,:) + λ·std(W_i,:) (paper eq. thresholding).
  double lambda = 1.0;
  /// Cap on thresholding passes (it converges in finitely many; the cap is a safeguard).
  int max_threshold_iterations = 100;
  /// Row statistics (mean, std) of the thresholding over the whole row, the diagonal
  /// (self-similarity 1) included, as Choi et al.'s MATLAB code; false = off-diagonal only.
  bool row_stats_include_diagonal = true;

  template <class V>
  void visit(V& v) {
    v.field("adaptive_threshold", adaptive_threshold,
            "sparsify the Gaussian kernel by adaptive thresholding (paper §3.3.2)");
    v.field("lambda", lambda, "thresholding parameter λ", config::Range{-10.0, 10.0});
    v.field("max_threshold_iterations", max_threshold_iterations, "cap on thresholding passes",
            config::Range{1, 10000});
    v.field("row_stats_include_diagonal", row_stats_include_diagonal,
            "thresholding row mean/std include the diagonal W_ii = 1 (as the authors' code)");
  }
};

/// The graph a clusterer works on: validated dissimilarity → kernel (→ thresholding).
struct Graph {
  Eigen::MatrixXd weights;  ///< #n by n
  int threshold_iterations = 0;
  bool threshold_converged = true;
  GraphDiagnostics diagnostics;  ///< edges, isolated nodes, components, passes of `weights`
};

/// Validates `d` (require_dissimilarity, naming `who`), builds W and thresholds it if asked.
Graph build_graph(const Eigen::MatrixXd& d, const GraphOptions& options, const std::string& who);

/// Indices of the clusters with exactly one member, and the singleton specimens.
std::vector<int> singleton_specimens(const std::vector<int>& labels);

}  // namespace fdaqc
