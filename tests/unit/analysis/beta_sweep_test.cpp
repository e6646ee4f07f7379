#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <sstream>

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
  CHECK(line ==
        "beta,n_clusters,n_singletons,ari,nmi,purity,loo_1nn,best,silhouette,graph_edges,"
        "graph_isolated,graph_components,threshold_passes");
  int lines = 0, best_lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (line.back() == ',') f.push_back("");
    REQUIRE(f.size() == 13);
    CHECK(f[12].empty());  // this clusterer has no graph
    if (f[7] == "1") {
      ++best_lines;
      CHECK(line.rfind("0.51,2,0,1,1,1,1,1,", 0) == 0);
    }
  }
  CHECK(lines == 101);
  CHECK(best_lines == 1);
  CHECK_THROWS_AS(beta_sweep(fda, qc, ThresholdComponents{}, {0, 1}), InputError);
}

// The label-free and the nested leave-one-out selections on the sweep above (worked by hand).
// Silhouette: at β = 0 the clusters are P and D = D_QC (0.2 within, 1 between), at β = 1 they
// are T and D = D_FDA: every s_i = (1 - 0.2)/1 = 0.8 in both, less in between, so the tie rule
// picks β = 0, whose clusters P have ARI 0.3243 against T: a label-free criterion can pick the
// wrong term. Nested LOO: without specimen 3, P and T agree on the other five, so β*_{-3} = 0,
// and at β = 0 specimen 3 sits with 0, 1, 2 and is predicted label 0 (wrong); without any other
// specimen β*_{-i} = 0.51 and i is predicted right. Accuracy 5/6; the predicted labels
// {0,0,0,0,1,1} have ARI (4 - 2.8)/(6.5 - 2.8) = 0.324324 against T (in-sample ARI: 1).
TEST_CASE("label-free and nested leave-one-out beta selections", "[analysis]") {
  const std::vector<int> truth{0, 0, 0, 1, 1, 1}, p{0, 0, 0, 0, 1, 1};
  const Eigen::MatrixXd fda = blocks(truth, 0.2, 1.0), qc = blocks(p, 0.2, 1.0);
  const ThresholdComponents clusterer;
  const auto r = beta_sweep(fda, qc, clusterer, truth);
  REQUIRE(r.clusterings.size() == 101);
  CHECK(r.rows[0].silhouette == Approx(0.8));
  CHECK(r.rows[100].silhouette == Approx(0.8));
  CHECK(r.rows[75].silhouette < 0.8 - 1e-3);
  CHECK(r.best_silhouette == 0);
  CHECK(r.rows[0].ari == Approx(1.2 / 3.7));
  const auto nested = nested_loo_beta(fda, qc, clusterer, truth, r);
  CHECK(nested.beta == std::vector<double>{0.51, 0.51, 0.51, 0.0, 0.51, 0.51});
  CHECK(nested.predicted == std::vector<int>{0, 0, 0, 0, 1, 1});
  CHECK(nested.accuracy == Approx(5.0 / 6.0));
  CHECK(nested.ari == Approx(1.2 / 3.7));
  // At the in-sample β* = 0.51 (chosen with every label) the clusters are T: every vote right.
  CHECK(nested.in_sample_predicted == truth);
  CHECK(nested.in_sample_accuracy == 1.0);
  CHECK(nested.in_sample_ari == 1.0);
  CHECK(std::none_of(nested.by_neighbour.begin(), nested.by_neighbour.end(),
                     [](bool b) { return b; }));
  // Workers share the specimens; the answer does not depend on how many.
  const auto threaded = nested_loo_beta(fda, qc, clusterer, truth, r, {}, 4);
  CHECK(threaded.beta == nested.beta);
  CHECK(threaded.predicted == nested.predicted);
  BetaSweepOptions coarse;
  coarse.steps = 4;
  CHECK_THROWS_AS(nested_loo_beta(fda, qc, clusterer, truth, r, coarse), InputError);
}

TEST_CASE("beta sweep of one matrix has a single row", "[analysis]") {
  const std::vector<int> truth{0, 0, 0, 1, 1, 1};
  const Eigen::MatrixXd fda = blocks(truth, 0.2, 1.0);
  const auto r = beta_sweep(fda, Eigen::MatrixXd(), ThresholdComponents{}, truth);
  REQUIRE(r.rows.size() == 1);
  CHECK(r.rows[0].beta == 1.0);
  CHECK(r.rows[0].ari == 1.0);
  CHECK(r.best_dissimilarity == fda);
}
