#include "fdaqc/analysis/kernel.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/core/errors.h"

namespace fdaqc::analysis {

double median_off_diagonal(const Eigen::MatrixXd& d) {
  if (d.rows() != d.cols() || d.rows() < 2)
    throw InputError("median_off_diagonal: need a square matrix with n >= 2, got " +
                     std::to_string(d.rows()) + " by " + std::to_string(d.cols()));
  require_finite(d, "median_off_diagonal");
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(d.rows() * (d.rows() - 1) / 2));
  for (Eigen::Index i = 0; i < d.rows(); ++i)
    for (Eigen::Index j = i + 1; j < d.cols(); ++j) v.push_back(d(i, j));
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size();
  return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

Eigen::MatrixXd gaussian_kernel(const Eigen::MatrixXd& d) {
  require_dissimilarity(d, "gaussian_kernel");
  if (d.rows() < 2) throw InputError("gaussian_kernel: need at least 2 specimens");
  const double sigma = median_off_diagonal(d);
  if (!(sigma > 0.0))
    throw InputError(
        "gaussian_kernel: the median off-diagonal dissimilarity is 0, so the kernel width σ "
        "(paper §3.3.2) is 0; more than half of the pairs are identical");
  const Eigen::Index n = d.rows();
  Eigen::MatrixXd w(n, n);
  const double inv = 1.0 / (2.0 * sigma * sigma);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      w(i, j) = i == j ? 1.0 : std::exp(-d(i, j) * d(i, j) * inv);
  return w;
}

ThresholdResult adaptive_threshold(const Eigen::MatrixXd& w, double lambda, int max_iterations,
                                   bool include_diagonal) {
  if (w.rows() != w.cols() || w.rows() < 2)
    throw InputError("adaptive_threshold: need a square matrix with n >= 2, got " +
                     std::to_string(w.rows()) + " by " + std::to_string(w.cols()));
  require_finite(w, "adaptive_threshold");
  if (!std::isfinite(lambda)) throw InputError("adaptive_threshold: lambda must be finite");
  if (max_iterations < 1) throw InputError("adaptive_threshold: max_iterations must be >= 1");
  if (!include_diagonal && w.rows() < 3)
    throw InputError("adaptive_threshold: off-diagonal row statistics need n >= 3");
  const Eigen::Index n = w.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      if (std::abs(w(i, j) - w(j, i)) > 1e-12 * std::max(1.0, std::abs(w(i, j))))
        throw InputError("adaptive_threshold: similarity matrix is not symmetric at (" +
                         std::to_string(i) + "," + std::to_string(j) + ")");
  ThresholdResult result;
  Eigen::MatrixXd current = w;
  Eigen::MatrixXd s(n, n);
  for (int it = 1; it <= max_iterations; ++it) {
    for (Eigen::Index i = 0; i < n; ++i) {
      double theta = 0.0;
      if (include_diagonal) {
        // Whole row, diagonal included; sample std (n-1): MATLAB mean/std as in Choi et al.
        const double mean = current.row(i).mean();
        const double var = (current.row(i).array() - mean).square().sum() / double(n - 1);
        theta = mean + lambda * std::sqrt(var);
      } else {
        // The n-1 off-diagonal entries only; sample std (n-2).
        const double sum = current.row(i).sum() - current(i, i);
        const double mean = sum / double(n - 1);
        double ss = 0.0;
        for (Eigen::Index j = 0; j < n; ++j)
          if (j != i) ss += (current(i, j) - mean) * (current(i, j) - mean);
        theta = mean + lambda * std::sqrt(ss / double(n - 2));
      }
      for (Eigen::Index j = 0; j < n; ++j) s(i, j) = current(i, j) >= theta ? 1.0 : 0.0;
      if (!include_diagonal) s(i, i) = 1.0;
    }
    Eigen::MatrixXd next = 0.5 * (s + s.transpose());
    result.iterations = it;
    const bool same = (next.array() == current.array()).all();
    current = std::move(next);
    if (same) {
      result.converged = true;
      break;
    }
  }
  result.graph = std::move(current);
  return result;
}

GraphDiagnostics graph_diagnostics(const Eigen::MatrixXd& w) {
  if (w.rows() != w.cols())
    throw InputError("graph_diagnostics: need a square matrix, got " + std::to_string(w.rows()) +
                     " by " + std::to_string(w.cols()));
  const Eigen::Index n = w.rows();
  GraphDiagnostics g;
  g.available = true;
  std::vector<int> parent(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) parent[i] = int(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      if (w(i, j) > 0 || w(j, i) > 0) {
        ++g.edges;
        ++degree[i];
        ++degree[j];
        parent[find(int(i))] = find(int(j));
      }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (degree[i] == 0) ++g.isolated;
    if (find(int(i)) == int(i)) ++g.components;
  }
  return g;
}

}  // namespace fdaqc::analysis
