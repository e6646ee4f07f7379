#include "fdaqc/analysis/beta_sweep.h"

#include "fdaqc/core/atomic_file.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/scores.h"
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

}  // namespace

BetaSweepResult beta_sweep(const Eigen::MatrixXd& fda_normalised,
                           const Eigen::MatrixXd& qc_normalised, const Clusterer& clusterer,
                           const std::vector<int>& labels, const BetaSweepOptions& options) {
  if (options.steps < 1) throw InputError("beta_sweep: steps must be >= 1");
  if (!(options.tie_tolerance >= 0.0)) throw InputError("beta_sweep: tie_tolerance must be >= 0");
  require_dissimilarity(fda_normalised, "beta_sweep (D_FDA)");
  require_dissimilarity(qc_normalised, "beta_sweep (D_QC)");
  if (fda_normalised.rows() != qc_normalised.rows())
    throw InputError("beta_sweep: D_FDA and D_QC have different sizes");
  if (static_cast<Eigen::Index>(labels.size()) != fda_normalised.rows())
    throw InputError("beta_sweep: " + std::to_string(labels.size()) + " labels for " +
                     std::to_string(fda_normalised.rows()) + " specimens");
  const std::vector<int> truth = canonical_labels(labels);
  BetaSweepResult result;
  result.rows.reserve(options.steps + 1);
  for (int k = 0; k <= options.steps; ++k) {
    BetaSweepRow row;
    row.beta = double(k) / double(options.steps);  // exact grid, no accumulated step error
    const Eigen::MatrixXd d = fuse(fda_normalised, qc_normalised, row.beta);
    Clustering c = clusterer.cluster(d);
    row.n_clusters = c.n_clusters;
    row.n_singletons = int(c.singletons.size());
    row.ari = adjusted_rand_index(truth, c.labels);
    row.nmi = normalized_mutual_information(truth, c.labels);
    row.purity = purity(truth, c.labels);
    row.loo_1nn = loo_1nn_accuracy(d, truth);
    result.rows.push_back(row);
    if (k == 0 || better(row, result.rows[result.best], options.tie_tolerance)) {
      result.best = k;
      result.best_clustering = std::move(c);
      result.best_dissimilarity = d;
    }
  }
  result.best_beta = result.rows[result.best].beta;
  return result;
}

void write_beta_sweep_csv(const BetaSweepResult& result, const std::filesystem::path& path) {
  std::ostringstream s;
  s << "beta,n_clusters,n_singletons,ari,nmi,purity,loo_1nn,best\n";
  char buf[256];
  for (std::size_t k = 0; k < result.rows.size(); ++k) {
    const auto& r = result.rows[k];
    std::snprintf(buf, sizeof buf, "%.10g,%d,%d,%.17g,%.17g,%.17g,%.17g,%d\n", r.beta, r.n_clusters,
                  r.n_singletons, r.ari, r.nmi, r.purity, r.loo_1nn, int(k) == result.best ? 1 : 0);
    s << buf;
  }
  write_file_atomic(path, s.str());
}

}  // namespace fdaqc::analysis
