#include <catch2/catch.hpp>

#include <fstream>
#include <numeric>

#include "../../test_support.h"
#include "fdaqc/analysis/beta_sweep.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/core/errors.h"

using namespace fdaqc;
using namespace fdaqc::analysis;

namespace {

// A transparent clusterer for testing the sweep: connected components of D < 0.6.
class ThresholdComponents : public Clusterer {
 public:
  Clustering cluster(const Eigen::MatrixXd& d) const override {
    const int n = int(d.rows());
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x];
      return x;
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j && d(i, j) < 0.6) parent[find(i)] = find(j);
    Clustering c;
    for (int i = 0; i < n; ++i) c.labels.push_back(find(i));
    c.labels = canonical_labels(c.labels);
    for (int l : c.labels) c.n_clusters = std::max(c.n_clusters, l + 1);
    return c;
  }
};

Eigen::MatrixXd blocks(const std::vector<int>& g, double within, double between) {
  const int n = int(g.size());
  Eigen::MatrixXd d(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) d(i, j) = i == j ? 0.0 : (g[i] == g[j] ? within : between);
  return d;
}

}  // namespace

// truth T = {0,1,2}{3,4,5}; D_FDA separates T (0.2 within, 1 between); D_QC separates
// P = {0,1,2,3}{4,5}. Pairs in the same T-block but different P-blocks have
// D(β) = 0.2β + (1-β) = 1 - 0.8β < 0.6 ⇔ β > 0.5; pairs in different T-blocks but the same
// P-block have D(β) = 0.2 + 0.8β < 0.6 ⇔ β < 0.5. So β < 0.5 gives P, β = 0.5 gives
// {0,1,2}{3}{4,5}, and every β > 0.5 gives T with ARI = NMI = purity = 1: the tie rule picks
// the smallest, β* = 0.51.
TEST_CASE("beta sweep picks the smallest beta among ties", "[analysis]") {
  const std::vector<int> truth{0, 0, 0, 1, 1, 1}, p{0, 0, 0, 0, 1, 1};
  const Eigen::MatrixXd fda = blocks(truth, 0.2, 1.0), qc = blocks(p, 0.2, 1.0);
  const auto r = beta_sweep(fda, qc, ThresholdComponents{}, truth);
  REQUIRE(r.rows.size() == 101);
  CHECK(r.rows[0].beta == 0.0);
  CHECK(r.rows[100].beta == 1.0);
  CHECK(r.rows[37].beta == 0.37);
  CHECK(r.best == 51);
  CHECK(r.best_beta == Approx(0.51));
  CHECK(r.best_clustering.labels == truth);
  CHECK(r.rows[0].ari == Approx(adjusted_rand_index(truth, p)));
  CHECK(r.rows[50].n_clusters == 3);
  CHECK(r.rows[51].ari == 1.0);
  CHECK(r.rows[51].loo_1nn == 1.0);
  CHECK((r.best_dissimilarity - (0.51 * fda + 0.49 * qc)).cwiseAbs().maxCoeff() < 1e-15);

  test::TempDir dir("beta_sweep");
  write_beta_sweep_csv(r, dir.path() / "sweep.csv");
  std::ifstream in(dir.path() / "sweep.csv");
  std::string line;
  std::getline(in, line);
  CHECK(line == "beta,n_clusters,n_singletons,ari,nmi,purity,loo_1nn,best");
  int lines = 0, best_lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    if (line.back() == '1') {
      ++best_lines;
      CHECK(line.rfind("0.51,2,0,1,1,1,1,", 0) == 0);
    }
  }
  CHECK(lines == 101);
  CHECK(best_lines == 1);
  CHECK_THROWS_AS(beta_sweep(fda, qc, ThresholdComponents{}, {0, 1}), InputError);
}
