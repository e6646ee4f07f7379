#pragma once
// Similarity graph of a dissimilarity matrix (docs/method.md §7, paper §3.3.2): Gaussian kernel
// with median bandwidth, then the adaptive iterative thresholding of Choi et al. 2018.
#include <Eigen/Core>

#include "fdaqc/interfaces/clusterer.h"

namespace fdaqc::analysis {

/// Median of the off-diagonal entries of `d` (#n by n, n ≥ 2), each unordered pair once.
/// InputError if n < 2 or an entry is non-finite.
double median_off_diagonal(const Eigen::MatrixXd& d);

/// W_ij = exp(-D_ij² / (2σ²)), σ = median of the off-diagonal D, W_ii = 1 (paper §3.3.2).
/// `d` must satisfy require_dissimilarity() and n ≥ 2; InputError otherwise, and also if
/// σ = 0 (more than half of the pairs have dissimilarity 0: no bandwidth). Returns #n by n.
Eigen::MatrixXd gaussian_kernel(const Eigen::MatrixXd& d);

struct ThresholdResult {
  Eigen::MatrixXd graph;   ///< #n by n W̃ with entries in {0, 0.5, 1}, symmetric
  int iterations = 0;      ///< thresholding passes performed (≥ 1)
  bool converged = false;  ///< W̃ stopped changing within the cap
};

/// Adaptive thresholding (paper eqs. thresholding–sparseS_sym): θ_i = mean(W_i,:) +
/// λ·std(W_i,:), S_ij = [W_ij ≥ θ_i], W̃ = (S + Sᵀ)/2, repeated on W̃ until it no longer changes
/// or `max_iterations` passes. Convention (docs/analysis.md): by default mean and std are
/// taken over the WHOLE row, diagonal included (W_ii = 1 on the first pass), and std is the
/// sample std (divisor n-1), as MATLAB's mean/std in Choi et al.'s code; with
/// `include_diagonal` false they are taken over the n-1 off-diagonal entries (sample std,
/// divisor n-2; n ≥ 3) and S_ii = 1 is kept. `w` is #n by n, n ≥ 2, finite and symmetric
/// (InputError otherwise); λ finite; max_iterations ≥ 1.
ThresholdResult adaptive_threshold(const Eigen::MatrixXd& w, double lambda = 1.0,
                                   int max_iterations = 100, bool include_diagonal = true);

/// Edges, isolated nodes and connected components of the graph `w` (#n by n, symmetric; an
/// edge is an off-diagonal entry > 0, each unordered pair once). threshold_passes is left 0.
/// InputError if `w` is not square.
GraphDiagnostics graph_diagnostics(const Eigen::MatrixXd& w);

}  // namespace fdaqc::analysis
