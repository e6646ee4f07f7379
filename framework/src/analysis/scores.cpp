#include "fdaqc/analysis/scores.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/core/errors.h"

namespace fdaqc::analysis {
namespace {

// Contingency table of two labelings (rows: truth classes, cols: predicted clusters).
struct Contingency {
  Eigen::MatrixXd table;
  Eigen::VectorXd rows, cols;
  double n = 0.0;
};

Contingency contingency(const std::vector<int>& truth, const std::vector<int>& predicted,
                        const char* what) {
  if (truth.size() != predicted.size() || truth.empty())
    throw InputError(std::string(what) + ": label vectors must have the same non-zero length (" +
                     std::to_string(truth.size()) + " vs " + std::to_string(predicted.size()) +
                     ")");
  const auto a = canonical_labels(truth);
  const auto b = canonical_labels(predicted);
  int na = 0, nb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    na = std::max(na, a[i] + 1);
    nb = std::max(nb, b[i] + 1);
  }
  Contingency c;
  c.table = Eigen::MatrixXd::Zero(na, nb);
  for (std::size_t i = 0; i < a.size(); ++i) c.table(a[i], b[i]) += 1.0;
  c.rows = c.table.rowwise().sum();
  c.cols = c.table.colwise().sum().transpose();
  c.n = double(a.size());
  return c;
}

double choose2(double x) { return 0.5 * x * (x - 1.0); }

double entropy(const Eigen::VectorXd& counts, double n) {
  double h = 0.0;
  for (Eigen::Index i = 0; i < counts.size(); ++i)
    if (counts[i] > 0) h -= counts[i] / n * std::log(counts[i] / n);
  return h;
}

}  // namespace

std::vector<int> encode_labels(const std::vector<std::string>& labels) {
  std::map<std::string, int> code;
  std::vector<int> out;
  out.reserve(labels.size());
  for (const auto& l : labels) {
    auto it = code.emplace(l, int(code.size())).first;
    out.push_back(it->second);
  }
  return out;
}

std::vector<int> canonical_labels(const std::vector<int>& labels) {
  std::map<int, int> code;
  std::vector<int> out;
  out.reserve(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0)
      throw InputError("label of specimen " + std::to_string(i) + " is negative (" +
                       std::to_string(labels[i]) + ")");
    auto it = code.emplace(labels[i], int(code.size())).first;
    out.push_back(it->second);
  }
  return out;
}

double adjusted_rand_index(const std::vector<int>& truth, const std::vector<int>& predicted) {
  const auto c = contingency(truth, predicted, "adjusted_rand_index");
  double sum_ij = 0.0, sum_a = 0.0, sum_b = 0.0;
  for (Eigen::Index i = 0; i < c.table.size(); ++i) sum_ij += choose2(c.table.data()[i]);
  for (Eigen::Index i = 0; i < c.rows.size(); ++i) sum_a += choose2(c.rows[i]);
  for (Eigen::Index i = 0; i < c.cols.size(); ++i) sum_b += choose2(c.cols[i]);
  const double total = choose2(c.n);
  const double expected = total > 0 ? sum_a * sum_b / total : 0.0;
  const double max_index = 0.5 * (sum_a + sum_b);
  const double denom = max_index - expected;
  if (denom == 0.0) return 1.0;  // both all-singletons or both one cluster: identical
  return (sum_ij - expected) / denom;
}

NmiNormalisation parse_nmi_normalisation(const std::string& name) {
  if (name == "geometric") return NmiNormalisation::kGeometric;
  if (name == "arithmetic") return NmiNormalisation::kArithmetic;
  throw InputError("analysis.nmi: '" + name + "' is not a normalisation (geometric, arithmetic)");
}

const char* nmi_normalisation_name(NmiNormalisation method) {
  return method == NmiNormalisation::kGeometric ? "geometric" : "arithmetic";
}

double normalized_mutual_information(const std::vector<int>& truth,
                                     const std::vector<int>& predicted, NmiNormalisation method) {
  const auto c = contingency(truth, predicted, "normalized_mutual_information");
  const double hu = entropy(c.rows, c.n), hv = entropy(c.cols, c.n);
  if (c.rows.size() == 1 && c.cols.size() == 1) return 1.0;
  if (hu == 0.0 || hv == 0.0) return 0.0;
  double mi = 0.0;
  for (Eigen::Index i = 0; i < c.table.rows(); ++i)
    for (Eigen::Index j = 0; j < c.table.cols(); ++j) {
      const double nij = c.table(i, j);
      if (nij > 0) mi += nij / c.n * std::log(c.n * nij / (c.rows[i] * c.cols[j]));
    }
  const double norm = method == NmiNormalisation::kGeometric ? std::sqrt(hu * hv) : 0.5 * (hu + hv);
  const double nmi = mi / norm;
  return std::clamp(nmi, 0.0, 1.0);
}

double purity(const std::vector<int>& truth, const std::vector<int>& predicted) {
  const auto c = contingency(truth, predicted, "purity");
  return c.table.colwise().maxCoeff().sum() / c.n;
}

double loo_1nn_accuracy(const Eigen::MatrixXd& d, const std::vector<int>& labels) {
  if (d.rows() != d.cols() || d.rows() < 2)
    throw InputError("loo_1nn_accuracy: need a square matrix with n >= 2");
  if (static_cast<Eigen::Index>(labels.size()) != d.rows())
    throw InputError("loo_1nn_accuracy: " + std::to_string(labels.size()) + " labels for " +
                     std::to_string(d.rows()) + " specimens");
  require_finite(d, "loo_1nn_accuracy");
  int correct = 0;
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < d.cols(); ++j)
      if (j != i && (best < 0 || d(i, j) < d(i, best))) best = j;
    if (labels[best] == labels[i]) ++correct;
  }
  return double(correct) / double(d.rows());
}

double mean_silhouette(const Eigen::MatrixXd& d, const std::vector<int>& clusters) {
  if (d.rows() != d.cols() || d.rows() < 1)
    throw InputError("mean_silhouette: need a non-empty square matrix");
  if (static_cast<Eigen::Index>(clusters.size()) != d.rows())
    throw InputError("mean_silhouette: " + std::to_string(clusters.size()) +
                     " cluster labels for " + std::to_string(d.rows()) + " specimens");
  require_finite(d, "mean_silhouette");
  const std::vector<int> c = canonical_labels(clusters);
  int k = 0;
  for (int x : c) k = std::max(k, x + 1);
  const Eigen::Index n = d.rows();
  if (k <= 1 || k >= n) return 0.0;
  std::vector<int> size(k, 0);
  for (int x : c) ++size[x];
  double total = 0.0;
  std::vector<double> sum(k);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (size[c[i]] == 1) continue;  // s_i = 0
    std::fill(sum.begin(), sum.end(), 0.0);
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i) sum[c[j]] += d(i, j);
    const double a = sum[c[i]] / double(size[c[i]] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (int g = 0; g < k; ++g)
      if (g != c[i]) b = std::min(b, sum[g] / double(size[g]));
    const double m = std::max(a, b);
    if (m > 0) total += (b - a) / m;
  }
  return total / double(n);
}

}  // namespace fdaqc::analysis
