#include "fdaqc/analysis/beta_sweep.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <sstream>
#include <thread>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"

namespace fdaqc::analysis {
namespace {

// True if row a is strictly better than row b: ARI, then NMI, then purity (each compared with
// a tolerance); the smaller β wins the remaining ties because rows are visited ascending.
bool better(const BetaSweepRow& a, const BetaSweepRow& b, double tol) {
  if (a.ari > b.ari + tol) return true;
  if (a.ari < b.ari - tol) return false;
  if (a.nmi > b.nmi + tol) return true;
  if (a.nmi < b.nmi - tol) return false;
  return a.purity > b.purity + tol;
}

Eigen::MatrixXd without(const Eigen::MatrixXd& m, Eigen::Index skip) {
  const Eigen::Index n = m.rows();
  Eigen::MatrixXd out(n - 1, n - 1);
  for (Eigen::Index i = 0, r = 0; i < n; ++i) {
    if (i == skip) continue;
    for (Eigen::Index j = 0, c = 0; j < n; ++j) {
      if (j == skip) continue;
      out(r, c++) = m(i, j);
    }
    ++r;
  }
  return out;
}

}  // namespace

BetaSweepResult beta_sweep(const Eigen::MatrixXd& fda_normalised,
                           const Eigen::MatrixXd& qc_normalised, const Clusterer& clusterer,
                           const std::vector<int>& labels, const BetaSweepOptions& options) {
  if (options.steps < 1) throw InputError("beta_sweep: steps must be >= 1");
  if (!(options.tie_tolerance >= 0.0)) throw InputError("beta_sweep: tie_tolerance must be >= 0");
  const bool single = qc_normalised.size() == 0;
  require_dissimilarity(fda_normalised, "beta_sweep (D_FDA)");
  if (!single) {
    require_dissimilarity(qc_normalised, "beta_sweep (D_QC)");
    if (fda_normalised.rows() != qc_normalised.rows())
      throw InputError("beta_sweep: D_FDA and D_QC have different sizes");
  }
  if (static_cast<Eigen::Index>(labels.size()) != fda_normalised.rows())
    throw InputError("beta_sweep: " + std::to_string(labels.size()) + " labels for " +
                     std::to_string(fda_normalised.rows()) + " specimens");
  const std::vector<int> truth = canonical_labels(labels);
  BetaSweepResult result;
  const int first = single ? options.steps : 0;
  result.rows.reserve(options.steps + 1 - first);
  for (int k = first; k <= options.steps; ++k) {
    BetaSweepRow row;
    row.beta = double(k) / double(options.steps);  // exact grid, no accumulated step error
    const Eigen::MatrixXd d =
        single ? fda_normalised : fuse(fda_normalised, qc_normalised, row.beta);
    Clustering c = clusterer.cluster(d);
    row.n_clusters = c.n_clusters;
    row.n_singletons = int(c.singletons.size());
    row.ari = adjusted_rand_index(truth, c.labels);
    row.nmi = normalized_mutual_information(truth, c.labels, options.nmi);
    row.purity = purity(truth, c.labels);
    row.loo_1nn = d.rows() >= 2 ? loo_1nn_accuracy(d, truth) : 0.0;
    row.silhouette = mean_silhouette(d, c.labels);
    row.graph = c.graph;
    const int index = int(result.rows.size());
    result.rows.push_back(row);
    if (index == 0 || better(row, result.rows[result.best], options.tie_tolerance)) {
      result.best = index;
      result.best_clustering = c;
      result.best_dissimilarity = d;
    }
    if (row.silhouette > result.rows[result.best_silhouette].silhouette + options.tie_tolerance)
      result.best_silhouette = index;
    result.clusterings.push_back(std::move(c));
  }
  result.best_beta = result.rows[result.best].beta;
  return result;
}

NestedLooResult nested_loo_beta(const Eigen::MatrixXd& fda_normalised,
                                const Eigen::MatrixXd& qc_normalised, const Clusterer& clusterer,
                                const std::vector<int>& labels, const BetaSweepResult& full,
                                const BetaSweepOptions& options, int threads) {
  const Eigen::Index n = fda_normalised.rows();
  if (n < 3) throw InputError("nested_loo_beta: needs at least 3 specimens");
  const bool single = qc_normalised.size() == 0;
  if (full.rows.size() != full.clusterings.size() ||
      full.rows.size() != size_t(single ? 1 : options.steps + 1))
    throw InputError("nested_loo_beta: `full` is not the sweep of these options");
  const std::vector<int> truth = canonical_labels(labels);
  NestedLooResult r;
  r.beta.resize(n);
  r.predicted.resize(n);
  std::vector<char> alone(static_cast<size_t>(n), 0);
  // Label of i from the clustering of row `row` of the full sweep: the majority label of the
  // other members of its cluster (all specimens if i is alone); the nearest specimen carrying
  // one of the candidate labels decides.
  auto predict = [&](Eigen::Index i, int row, bool* is_alone) {
    const Eigen::MatrixXd d =
        single ? fda_normalised : fuse(fda_normalised, qc_normalised, full.rows[row].beta);
    const std::vector<int>& c = full.clusterings[row].labels;
    std::map<int, int> votes;
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i && c[j] == c[i]) ++votes[truth[j]];
    int top = 0;
    for (const auto& [label, count] : votes) top = std::max(top, count);
    Eigen::Index nearest = -1;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j == i) continue;
      if (!votes.empty() && (c[j] != c[i] || votes[truth[j]] != top)) continue;
      if (nearest < 0 || d(i, j) < d(i, nearest)) nearest = j;
    }
    if (is_alone) *is_alone = votes.empty();
    return truth[nearest];
  };
  r.in_sample_predicted.resize(n);
  auto one = [&](Eigen::Index i) {
    std::vector<int> sub_labels;
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i) sub_labels.push_back(truth[j]);
    const BetaSweepResult sub =
        beta_sweep(without(fda_normalised, i), single ? qc_normalised : without(qc_normalised, i),
                   clusterer, sub_labels, options);
    const int row = sub.best;  // same grid as `full`
    r.beta[i] = full.rows[row].beta;
    bool is_alone = false;
    r.predicted[i] = predict(i, row, &is_alone);
    alone[i] = is_alone ? 1 : 0;
    r.in_sample_predicted[i] = predict(i, full.best, nullptr);
  };
  // Each specimen is independent (the clusterer is const and thread-safe): specimens are dealt
  // to the workers round-robin, so the result does not depend on the thread count.
  const int workers = std::max(1, std::min(threads, int(n)));
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  auto work = [&](int w) {
    for (Eigen::Index i = w; i < n; i += workers) {
      try {
        one(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  int correct = 0, in_sample = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    correct += r.predicted[i] == truth[i] ? 1 : 0;
    in_sample += r.in_sample_predicted[i] == truth[i] ? 1 : 0;
  }
  r.in_sample_accuracy = double(in_sample) / double(n);
  r.in_sample_ari = adjusted_rand_index(truth, r.in_sample_predicted);
  r.by_neighbour.assign(alone.begin(), alone.end());
  r.accuracy = double(correct) / double(n);
  r.ari = adjusted_rand_index(truth, r.predicted);
  return r;
}

void write_beta_sweep_csv(const BetaSweepResult& result, const std::filesystem::path& path) {
  std::ostringstream s;
  s << "beta,n_clusters,n_singletons,ari,nmi,purity,loo_1nn,best,silhouette,graph_edges,"
       "graph_isolated,graph_components,threshold_passes\n";
  char buf[512];
  for (std::size_t k = 0; k < result.rows.size(); ++k) {
    const auto& r = result.rows[k];
    std::snprintf(buf, sizeof buf, "%.10g,%d,%d,%.17g,%.17g,%.17g,%.17g,%d,%.17g", r.beta,
                  r.n_clusters, r.n_singletons, r.ari, r.nmi, r.purity, r.loo_1nn,
                  int(k) == result.best ? 1 : 0, r.silhouette);
    s << buf;
    if (r.graph.available)
      s << "," << r.graph.edges << "," << r.graph.isolated << "," << r.graph.components << ","
        << r.graph.threshold_passes << "\n";
    else
      s << ",,,,\n";
  }
  write_file_atomic(path, s.str());
}

}  // namespace fdaqc::analysis
