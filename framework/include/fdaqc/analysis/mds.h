#pragma once
// Classical (Torgerson) multidimensional scaling for the 2-D embedding plot (docs/method.md §7).
#include <Eigen/Core>

namespace fdaqc::analysis {

struct MdsResult {
  Eigen::MatrixXd coordinates;  ///< #n by dims: eigvec_k · sqrt(max(λ_k, 0))
  Eigen::VectorXd eigenvalues;  ///< #n eigenvalues of B, descending (may be negative)
  /// Σ_{k<dims} max(λ_k,0) / Σ_k max(λ_k,0) (0 if every eigenvalue ≤ 0).
  double explained = 0.0;
};

/// B = -½ J D^(2) J (J = I - 11ᵀ/n, D^(2) the entry-wise squares), top-`dims` eigenpairs.
/// Deterministic sign convention: each coordinate column is flipped so that its entry of
/// largest absolute value (first such index on ties, up to 1e-12 relative) is positive.
/// Requires `d` to pass require_dissimilarity() and 1 ≤ dims ≤ n (InputError otherwise).
MdsResult classical_mds(const Eigen::MatrixXd& d, int dims = 2);

}  // namespace fdaqc::analysis
