#include "fdaqc/analysis/spectral.h"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/core/errors.h"

namespace fdaqc::analysis {
namespace {

// Uniform double in [0,1) from the raw 64-bit stream (portable, unlike
// std::uniform_real_distribution, whose algorithm is implementation-defined).
double uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

int nearest(const Eigen::MatrixXd& centres, const Eigen::RowVectorXd& x, double* dist2) {
  int best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (Eigen::Index c = 0; c < centres.rows(); ++c) {
    const double d = (centres.row(c) - x).squaredNorm();
    if (d < bd) {
      bd = d;
      best = int(c);
    }
  }
  if (dist2) *dist2 = bd;
  return best;
}

}  // namespace

SpectralResult kmeans(const Eigen::MatrixXd& x, int k, std::uint64_t seed, int restarts,
                      int max_iterations) {
  const Eigen::Index n = x.rows();
  if (k < 1 || k > n)
    throw InputError("kmeans: k = " + std::to_string(k) + " must lie in [1, " + std::to_string(n) +
                     "]");
  if (restarts < 1 || max_iterations < 1)
    throw InputError("kmeans: restarts and max_iterations must be >= 1");
  require_finite(x, "kmeans");
  std::mt19937_64 rng(seed);
  SpectralResult best;
  best.inertia = std::numeric_limits<double>::infinity();
  std::vector<int> assign(n);
  Eigen::VectorXd d2(n);
  for (int r = 0; r < restarts; ++r) {
    // k-means++ seeding.
    Eigen::MatrixXd centres(k, x.cols());
    centres.row(0) = x.row(Eigen::Index(uniform01(rng) * double(n)) % n);
    for (Eigen::Index i = 0; i < n; ++i) d2[i] = (x.row(i) - centres.row(0)).squaredNorm();
    for (int c = 1; c < k; ++c) {
      const double total = d2.sum();
      Eigen::Index pick = n - 1;
      if (total > 0) {
        double u = uniform01(rng) * total;
        for (Eigen::Index i = 0; i < n; ++i) {
          u -= d2[i];
          if (u < 0 && d2[i] > 0) {
            pick = i;
            break;
          }
        }
      } else {
        pick = Eigen::Index(uniform01(rng) * double(n)) % n;
      }
      centres.row(c) = x.row(pick);
      for (Eigen::Index i = 0; i < n; ++i)
        d2[i] = std::min(d2[i], (x.row(i) - centres.row(c)).squaredNorm());
    }
    // Lloyd iterations; an emptied cluster keeps its centre.
    std::fill(assign.begin(), assign.end(), -1);
    for (int it = 0; it < max_iterations; ++it) {
      bool changed = false;
      for (Eigen::Index i = 0; i < n; ++i) {
        const int a = nearest(centres, x.row(i), nullptr);
        if (a != assign[i]) {
          assign[i] = a;
          changed = true;
        }
      }
      if (!changed) break;
      Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, x.cols());
      Eigen::VectorXd count = Eigen::VectorXd::Zero(k);
      for (Eigen::Index i = 0; i < n; ++i) {
        sum.row(assign[i]) += x.row(i);
        count[assign[i]] += 1;
      }
      for (int c = 0; c < k; ++c)
        if (count[c] > 0) centres.row(c) = sum.row(c) / count[c];
    }
    double inertia = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
      inertia += (x.row(i) - centres.row(assign[i])).squaredNorm();
    if (inertia < best.inertia - 1e-12 * std::max(1.0, inertia)) {
      best.inertia = inertia;
      best.labels = assign;
    }
  }
  best.labels = canonical_labels(best.labels);
  best.n_clusters = 0;
  for (int l : best.labels) best.n_clusters = std::max(best.n_clusters, l + 1);
  return best;
}

SpectralResult spectral_clustering(const Eigen::MatrixXd& w, const SpectralOptions& o) {
  if (w.rows() != w.cols() || w.rows() < 1)
    throw InputError("spectral_clustering: need a non-empty square affinity matrix");
  require_finite(w, "spectral_clustering");
  const Eigen::Index n = w.rows();
  if (o.k < 1 || o.k > n)
    throw InputError("spectral_clustering: k = " + std::to_string(o.k) + " must lie in [1, " +
                     std::to_string(n) + "]");
  if ((w.array() < 0).any()) throw InputError("spectral_clustering: negative affinity");
  Eigen::MatrixXd a = w;
  a.diagonal().setZero();  // NJW: A_ii = 0
  Eigen::VectorXd inv_sqrt = a.rowwise().sum();
  for (Eigen::Index i = 0; i < n; ++i)
    inv_sqrt[i] = inv_sqrt[i] > 0 ? 1.0 / std::sqrt(inv_sqrt[i]) : 0.0;
  Eigen::MatrixXd l = inv_sqrt.asDiagonal() * a * inv_sqrt.asDiagonal();
  l = 0.5 * (l + l.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(l);
  if (eig.info() != Eigen::Success) throw SolverError("spectral_clustering: eigensolver failed");
  Eigen::MatrixXd x = eig.eigenvectors().rightCols(o.k);  // largest k eigenvalues
  for (Eigen::Index i = 0; i < n; ++i) {
    const double norm = x.row(i).norm();
    if (norm > 0) x.row(i) /= norm;
  }
  return kmeans(x, o.k, o.seed, o.restarts, o.max_iterations);
}

}  // namespace fdaqc::analysis
