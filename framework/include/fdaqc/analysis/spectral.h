#pragma once
// Normalised spectral clustering with a fixed number of clusters: Ng, Jordan & Weiss (2002),
// "On spectral clustering: analysis and an algorithm", NIPS 14; docs/method.md §7.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace fdaqc::analysis {

struct SpectralOptions {
  int k = 4;                 ///< number of clusters
  std::uint64_t seed = 1;    ///< mt19937_64 seed of k-means++
  int restarts = 20;         ///< k-means++ restarts; the lowest inertia wins
  int max_iterations = 300;  ///< Lloyd iterations per restart
};

struct SpectralResult {
  std::vector<int> labels;  ///< #n, 0-based, numbered by first member
  int n_clusters = 0;       ///< non-empty clusters (≤ k)
  double inertia = 0.0;     ///< k-means objective of the winning restart
};

/// NJW on the affinity `w` (#n by n, symmetric, finite, ≥ 0; the diagonal is set to 0 as in
/// NJW): L = D^{-1/2} A D^{-1/2}, the k eigenvectors of the largest eigenvalues as columns of
/// X, rows normalised to unit length (zero rows stay zero), then k-means++ with restarts.
/// Deterministic for a given seed. Requires 1 ≤ k ≤ n (InputError otherwise).
SpectralResult spectral_clustering(const Eigen::MatrixXd& w, const SpectralOptions& options);

/// k-means++ (Arthur & Vassilvitskii 2007) + Lloyd on the rows of `x` (#n by d), restarts,
/// deterministic for a seed. Requires 1 ≤ k ≤ n. Labels numbered by first member.
SpectralResult kmeans(const Eigen::MatrixXd& x, int k, std::uint64_t seed, int restarts,
                      int max_iterations);

}  // namespace fdaqc::analysis
