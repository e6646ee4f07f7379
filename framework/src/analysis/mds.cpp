#include "fdaqc/analysis/mds.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/core/errors.h"

namespace fdaqc::analysis {

MdsResult classical_mds(const Eigen::MatrixXd& d, int dims) {
  require_dissimilarity(d, "classical_mds");
  const Eigen::Index n = d.rows();
  if (dims < 1 || dims > n)
    throw InputError("classical_mds: dims = " + std::to_string(dims) + " must lie in [1, " +
                     std::to_string(n) + "]");
  // B = -½ J D² J, computed by double centring (row, column and grand means of D²).
  const Eigen::MatrixXd d2 = d.array().square().matrix();
  const Eigen::VectorXd row_mean = d2.rowwise().mean();
  const double grand = row_mean.mean();
  Eigen::MatrixXd b(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      b(i, j) = -0.5 * (d2(i, j) - row_mean[i] - row_mean[j] + grand);
  b = 0.5 * (b + b.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(b);
  if (eig.info() != Eigen::Success) throw SolverError("classical_mds: eigensolver failed");
  MdsResult r;
  r.eigenvalues = eig.eigenvalues().reverse();  // descending
  const Eigen::MatrixXd vectors = eig.eigenvectors().rowwise().reverse();
  r.coordinates.resize(n, dims);
  for (int k = 0; k < dims; ++k) {
    Eigen::VectorXd v = vectors.col(k);
    // Sign convention: the entry of largest |v| (first on ties) is positive.
    const double vmax = v.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < n; ++i)
      if (std::abs(v[i]) >= vmax * (1.0 - 1e-12)) {
        if (v[i] < 0) v = -v;
        break;
      }
    r.coordinates.col(k) = v * std::sqrt(std::max(r.eigenvalues[k], 0.0));
  }
  double pos = 0.0, top = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double l = std::max(r.eigenvalues[k], 0.0);
    pos += l;
    if (k < dims) top += l;
  }
  r.explained = pos > 0 ? top / pos : 0.0;
  return r;
}

}  // namespace fdaqc::analysis
