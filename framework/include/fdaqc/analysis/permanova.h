#pragma once
// Permutation test of group differences on a dissimilarity matrix (docs/method.md §7 "beyond the
// paper"): PERMANOVA, Anderson (2001), Austral Ecology 26:32–46.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace fdaqc::analysis {

struct PermanovaOptions {
  int permutations = 999;         ///< label permutations (≥ 0; 0 = no test, p = 1)
  std::uint64_t seed = 20010101;  ///< mt19937_64 seed: the same seed gives the same p-value
};

struct PermanovaResult {
  double pseudo_f = 0.0;   ///< F = (SS_A/(a-1)) / (SS_W/(N-a))
  double p_value = 1.0;    ///< (1 + #{F_perm ≥ F}) / (1 + permutations)
  double r_squared = 0.0;  ///< SS_A / SS_T
  double ss_total = 0.0;   ///< SS_T = (1/N) Σ_{i<j} d_ij²
  double ss_within = 0.0;  ///< SS_W = Σ_g (1/n_g) Σ_{i<j ∈ g} d_ij²
  double ss_among = 0.0;   ///< SS_A = SS_T - SS_W
  int n_groups = 0;
  int permutations = 0;
};

/// PERMANOVA of `labels` (#n, ≥ 2 distinct groups, n > #groups) on `d` (must pass
/// require_dissimilarity()). Throws InputError on bad shapes/labels, or if SS_W = 0 (every
/// within-group dissimilarity zero: pseudo-F undefined). Deterministic for a given seed.
PermanovaResult permanova(const Eigen::MatrixXd& d, const std::vector<int>& labels,
                          const PermanovaOptions& options = {});

}  // namespace fdaqc::analysis
