// Conformance suite: every registered clusterer goes through the same checks (docs/method.md §7,
// interfaces/clusterer.h), as OMPL's planner harness. A new clusterer gets them for free.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>

#include "../unit/analysis/graphs.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/core/errors.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;
using Catch::Matchers::Contains;

namespace {

// Default options, except a fixed-k clusterer (an option named "k") gets the planted count.
std::unique_ptr<Clusterer> make(const std::string& name, int planted_k) {
  const auto& reg = builtin_registries().clusterers;
  YAML::Node params(YAML::NodeType::Map);
  for (const auto& f : reg.entry(name).options)
    if (f.name == "k") params["k"] = planted_k;
  return reg.create(name, params);
}

// Sizes 7, 6, 5, interleaved so that blocks are not contiguous.
std::vector<int> planted_labels() {
  std::vector<int> l;
  int left[3] = {7, 6, 5};
  for (int i = 0; l.size() < 18; ++i)
    if (left[i % 3]-- > 0) l.push_back(i % 3);
  return l;
}

void check_labels_shape(const Clustering& c, std::size_t n) {
  REQUIRE(c.labels.size() == n);
  int next = 0;
  for (int l : c.labels) {
    REQUIRE(l >= 0);
    REQUIRE(l <= next);  // numbered by first member
    if (l == next) ++next;
  }
  CHECK(c.n_clusters == next);
  for (int s : c.singletons) CHECK(std::count(c.labels.begin(), c.labels.end(), c.labels[s]) == 1);
}

}  // namespace

TEST_CASE("every clusterer passes the conformance suite", "[clusterer]") {
  const auto names = builtin_registries().clusterers.names();
  REQUIRE(std::find(names.begin(), names.end(), "gen_communities") != names.end());
  REQUIRE(std::find(names.begin(), names.end(), "spectral") != names.end());
  const std::vector<int> truth = planted_labels();
  const Eigen::MatrixXd d = test::planted_dissimilarity(truth);
  const int n = int(truth.size());
  for (const auto& name : names) {
    SECTION(name) {
      const auto c = make(name, 3);
      const Clustering r = c->cluster(d);
      INFO(name << ": " << r.log);
      check_labels_shape(r, truth.size());
      CHECK(analysis::adjusted_rand_index(truth, r.labels) == Approx(1.0));
      CHECK(r.labels[0] == 0);

      // Deterministic.
      CHECK(c->cluster(d).labels == r.labels);

      // Invariant to a permutation of the specimens (up to relabelling).
      std::vector<int> perm(n);
      for (int i = 0; i < n; ++i) perm[i] = (i * 5 + 3) % n;  // 5 is coprime with 18
      Eigen::MatrixXd dp(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) dp(i, j) = d(perm[i], perm[j]);
      const Clustering rp = c->cluster(dp);
      check_labels_shape(rp, truth.size());
      std::vector<int> back(n);
      for (int i = 0; i < n; ++i) back[perm[i]] = rp.labels[i];
      CHECK(analysis::adjusted_rand_index(r.labels, back) == Approx(1.0));

      // Bad input: a clear InputError naming the problem.
      Eigen::MatrixXd bad = d;
      bad(1, 2) += 0.5;
      CHECK_THROWS_WITH(c->cluster(bad), Contains("not symmetric") && Contains("(1,2)"));
      bad = d;
      bad(3, 4) = bad(4, 3) = std::numeric_limits<double>::quiet_NaN();
      CHECK_THROWS_WITH(c->cluster(bad), Contains("NaN") && Contains("(3,4)"));
      bad = d;
      bad(0, 5) = bad(5, 0) = -0.2;
      CHECK_THROWS_WITH(c->cluster(bad), Contains("negative") && Contains("(0,5)"));
      bad = d;
      bad(2, 2) = 0.3;
      CHECK_THROWS_WITH(c->cluster(bad), Contains("diagonal") && Contains("(2,2)"));
      CHECK_THROWS_AS(c->cluster(Eigen::MatrixXd::Zero(3, 4)), InputError);
    }
  }
}

TEST_CASE("clusterer options are strict and documented", "[clusterer]") {
  const auto& reg = builtin_registries().clusterers;
  for (const auto& name : reg.names()) {
    const auto& e = reg.entry(name);
    CHECK_FALSE(e.summary.empty());
    for (const auto& f : e.options) CHECK_FALSE(f.doc.empty());
    YAML::Node bad(YAML::NodeType::Map);
    bad["no_such_option"] = 1;
    CHECK_THROWS_AS(reg.create(name, bad), ConfigError);
  }
  YAML::Node k0(YAML::NodeType::Map);
  k0["k"] = 0;
  CHECK_THROWS_WITH(reg.create("spectral", k0), Contains("k"));
}

// Four separated groups of 12 (the paper's 4 × 12 layout): every clusterer recovers them, and a
// clusterer that reports its graph reports a consistent one.
TEST_CASE("every clusterer recovers 4 x 12 separated groups and reports its graph", "[clusterer]") {
  std::vector<int> truth;
  for (int g = 0; g < 4; ++g)
    for (int k = 0; k < 12; ++k) truth.push_back(g);
  const Eigen::MatrixXd d = test::planted_dissimilarity(truth);
  const int n = int(truth.size());
  for (const auto& name : builtin_registries().clusterers.names()) {
    SECTION(name) {
      const Clustering r = make(name, 4)->cluster(d);
      INFO(name << ": " << r.log);
      CHECK(analysis::adjusted_rand_index(truth, r.labels) == Approx(1.0));
      if (r.graph.available) {
        CHECK(r.graph.edges >= 0);
        CHECK(r.graph.edges <= n * (n - 1) / 2);
        CHECK(r.graph.isolated >= 0);
        CHECK(r.graph.components >= 1);
        CHECK(r.graph.isolated <= r.graph.components);
        CHECK(r.graph.components <= n);
        // A graph with c components has at least n - c edges.
        CHECK(r.graph.edges >= n - r.graph.components);
      }
    }
  }
}
