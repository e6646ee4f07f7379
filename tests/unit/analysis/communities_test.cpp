#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include "fdaqc/analysis/communities.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/core/errors.h"
#include "graphs.h"

using namespace fdaqc;
using namespace fdaqc::analysis;
using Catch::Matchers::Contains;
using fdaqc::test::clique_graph;
using fdaqc::test::clique_labels;

TEST_CASE("generalized Erdős numbers on a path have the closed form", "[analysis]") {
  // Path 0-1-2, unit weights, root 0. ε_0 = 0. Node 2 has the single neighbour 1:
  // ε_2 = 1/(1/(ε_1+1)) = ε_1 + 1. Node 1: W_1 = 2, ε_1 = 2/(1/(0+1) + 1/(ε_2+1))
  // = 2/(1 + 1/(ε_1+2)) → ε_1² + 2ε_1 - 2·... solve: ε_1(1 + 1/(ε_1+2)) = 2
  // ⇔ ε_1² + 3ε_1 = 2ε_1 + 4 ⇔ ε_1² + ε_1 - 4 = 0 ⇔ ε_1 = (-1 + sqrt 17)/2 = 1.5616.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 3);
  a(0, 1) = a(1, 0) = a(1, 2) = a(2, 1) = 1;
  GenOptions tight;
  tight.tolerance = 1e-10;
  int sweeps = 0;
  const Eigen::VectorXd e = generalized_erdos_numbers(a, 0, tight, &sweeps);
  CHECK(e[0] == 0.0);
  CHECK(e[1] == Approx((-1 + std::sqrt(17.0)) / 2).epsilon(1e-8));
  CHECK(e[2] == Approx(e[1] + 1).epsilon(1e-8));
  CHECK(sweeps > 1);
  // Scaling every weight by c scales ε by 1/c (weights are doubles, never truncated).
  const Eigen::VectorXd h = generalized_erdos_numbers(0.5 * a, 0, tight);
  CHECK(h[1] == Approx(2 * e[1]).epsilon(1e-8));
  // Unreachable nodes get +inf, not a number that grew until the sweep cap.
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(4, 4);
  b.topLeftCorner(3, 3) = a;
  CHECK(std::isinf(generalized_erdos_numbers(b, 0, {})[3]));
}

TEST_CASE("GEN finds two cliques joined by a weak edge", "[analysis]") {
  const auto a = clique_graph({5, 5}, 1.0, 0.1, false);
  const auto r = gen_communities(a);
  CHECK(r.n_communities == 2);
  CHECK(adjusted_rand_index(clique_labels({5, 5}), r.labels) == 1.0);
  CHECK(r.labels[0] == 0);
  CHECK(r.isolated.empty());
  CHECK(r.unconverged_roots == 0);
}

TEST_CASE("GEN on weighted and unweighted rings of cliques", "[analysis]") {
  for (double bridge : {1.0, 0.2}) {
    const std::vector<int> sizes{5, 4, 6, 5};
    const auto a = clique_graph(sizes, 1.0, bridge, true);
    const auto r = gen_communities(a);
    INFO("bridge " << bridge << ": before repair " << r.communities_before_repair << ", merges "
                   << r.repair_merges);
    CHECK(r.n_communities == 4);
    CHECK(adjusted_rand_index(clique_labels(sizes), r.labels) == 1.0);
  }
  // Heterogeneous intra weights (weighted cliques of 3 and 2 weight levels).
  auto a = clique_graph({6, 6, 6}, 1.0, 0.3, true);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      if (i != j) a(i, j) = 0.6 + 0.05 * ((i + j) % 3);
  const auto r = gen_communities(a);
  CHECK(r.n_communities == 3);
  CHECK(adjusted_rand_index(clique_labels({6, 6, 6}), r.labels) == 1.0);
}

TEST_CASE("GEN reports isolated nodes as singletons instead of dropping them", "[analysis]") {
  // Two isolated nodes placed first and in the middle (by permuting a clique graph).
  const auto base = clique_graph({4, 5}, 1.0, 0.1, false, 2);  // nodes 9, 10 isolated
  const int n = int(base.rows());
  std::vector<int> perm{9, 0, 1, 2, 3, 10, 4, 5, 6, 7, 8};  // new i ← old perm[i]
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = base(perm[i], perm[j]);
  a(0, 0) = 1.0;  // a self-loop on an isolated node is ignored, weights stay aligned
  a(2, 2) = 1.0;
  const auto r = gen_communities(a);
  CHECK(r.isolated == std::vector<int>{0, 5});
  CHECK(r.n_communities == 4);
  CHECK(r.labels == std::vector<int>{0, 1, 1, 1, 1, 2, 3, 3, 3, 3, 3});
}

TEST_CASE("GEN fracture repair runs with 0.5 weights (the int-sum bug)", "[analysis]") {
  // Two planted groups {0..5}, {6..11} (a random graph, within-group edge probability 0.7,
  // between 0.05). Friend paths fracture it into 3 communities; fracture repair must merge
  // one pair to recover the 2 groups. With every weight halved (as the 0.5 entries of a
  // thresholded graph) ε scales by 2 and the repair ratios are unchanged, so the result must be
  // identical; the authors' int weight sums would see k = 0 everywhere and never repair.
  const char* rows[] = {"001111100000", "000111000000", "100111000000", "111000000000",
                        "111001000010", "111010000000", "100000011011", "000000100100",
                        "000000100011", "000000010011", "000010101100", "000000101100"};
  Eigen::MatrixXd a(12, 12);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) a(i, j) = rows[i][j] == '1' ? 1.0 : 0.0;
  REQUIRE((a - a.transpose()).isZero());
  const std::vector<int> truth{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1};
  const auto full = gen_communities(a);
  CHECK(full.communities_before_repair == 3);
  CHECK(full.repair_merges == 1);
  CHECK(full.labels == truth);
  const auto half = gen_communities(0.5 * a);
  CHECK(half.communities_before_repair == 3);
  CHECK(half.repair_merges == 1);
  CHECK(half.labels == truth);
}

TEST_CASE("GEN rejects bad weight matrices", "[analysis]") {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 3);
  a(0, 1) = 1;
  CHECK_THROWS_WITH(gen_communities(a), Contains("not symmetric") && Contains("(0,1)"));
  a(1, 0) = 1;
  a(1, 2) = a(2, 1) = -1;
  CHECK_THROWS_WITH(gen_communities(a), Contains("negative"));
  a(1, 2) = a(2, 1) = std::nan("");
  CHECK_THROWS_WITH(gen_communities(a), Contains("NaN"));
}

namespace {

// CUF of every node by the rule of docs/analysis.md with the ranking key key(n, m).
template <class Key>
std::vector<int> cuf_by(const Eigen::MatrixXd& w, Key key) {
  const int n = int(w.rows());
  std::vector<int> degree(n, 0), out(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) degree[i] += (i != j && w(i, j) > 0) ? 1 : 0;
  for (int v = 0; v < n; ++v) {
    std::vector<int> order;
    for (int m = 0; m < n; ++m)
      if (m != v) order.push_back(m);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return key(v, a) < key(v, b); });
    out[v] = order[0];
    for (std::size_t i = 1; i < order.size(); ++i)
      if (degree[order[i]] <= degree[order[i - 1]]) {
        out[v] = order[i];
        break;
      }
  }
  return out;
}

}  // namespace

// The authors' code ranks the candidates m of node n by ε_{n→m} (n's own Erdős number with m
// as the root), not by the transpose ε_{m→n}. On weighted graphs the two differ; the test
// takes the first of a fixed sequence of connected random graphs where they give different
// closest unpopular friends, so it can tell the two rules apart.
TEST_CASE("GEN ranks friends by the node's own Erdős number (the authors' direction)",
          "[analysis]") {
  const int n = 9;
  bool found = false;
  for (unsigned seed = 1; seed <= 500 && !found; ++seed) {
    unsigned state = seed;
    auto next = [&] {
      state = state * 1103515245u + 12345u;
      return double((state >> 8) & 0xffff) / 65536.0;
    };
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (next() < 0.45) w(i, j) = w(j, i) = 0.1 + next();
    for (int i = 0; i + 1 < n; ++i)  // a path keeps it connected
      if (w(i, i + 1) == 0) w(i, i + 1) = w(i + 1, i) = 0.05;
    std::vector<Eigen::VectorXd> eps(n);  // eps[m](v) = ε_{v→m}
    for (int m = 0; m < n; ++m) eps[m] = generalized_erdos_numbers(w, m, GenOptions{});
    const auto own = cuf_by(w, [&](int v, int m) { return eps[m](v); });
    const auto transposed = cuf_by(w, [&](int v, int m) { return eps[v](m); });
    if (own == transposed) continue;
    found = true;
    INFO("seed " << seed);
    CHECK(gen_communities(w).cuf == own);
  }
  REQUIRE(found);
}

// Fracture repair counts each edge once. Two triangles {0,1,2}, {3,4,5} of weight-1 edges
// (k_gg = k_hh = 3 inside edges) joined by the four edges 0-3, 1-4, 2-5, 0-4 (k_gh = 4):
// 4 > min(3, 3), so they merge; with inside edges counted twice (k_gg = 6, as CᵀWC) they would
// not. After the merge, k = 3 + 3 + 4 = 10 for the union, which does not merge with the
// triangle {6,7,8} joined by one edge.
TEST_CASE("GEN fracture repair counts each inside edge once", "[analysis]") {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(9, 9);
  auto edge = [&](int a, int b) { w(a, b) = w(b, a) = 1.0; };
  for (int base : {0, 3, 6}) {
    edge(base, base + 1);
    edge(base + 1, base + 2);
    edge(base, base + 2);
  }
  edge(0, 3);
  edge(1, 4);
  edge(2, 5);
  edge(0, 4);
  edge(5, 6);
  int merges = -1;
  const auto labels = fracture_repair(w, {0, 0, 0, 1, 1, 1, 2, 2, 2}, &merges);
  CHECK(merges == 1);
  CHECK(labels == std::vector<int>{0, 0, 0, 0, 0, 0, 1, 1, 1});
  // Three between-edges (k_gh = 3, not > 3): no merge.
  w(0, 4) = w(4, 0) = 0.0;
  CHECK(fracture_repair(w, {0, 0, 0, 1, 1, 1, 2, 2, 2}, &merges) ==
        std::vector<int>{0, 0, 0, 1, 1, 1, 2, 2, 2});
  CHECK(merges == 0);
  CHECK_THROWS_WITH(fracture_repair(w, {0, 1}), Contains("2 community labels for 9"));
}

TEST_CASE("Erdős numbers for all roots at once equal the one-root iteration bit for bit",
          "[analysis]") {
  // Random weighted graphs: 19 nodes (more than two lanes' worth of roots, the last lane group
  // partial) with two components and an isolated node, and 45 nodes in three components, so
  // lanes stop at different sweeps and take the next root of their component at once; with a
  // tight tolerance and a small sweep cap some roots stop at the cap.
  struct Case {
    int n;
    std::vector<int> cuts;  // component boundaries: nodes [cuts[k], cuts[k+1])
  };
  for (const Case& g : {Case{19, {0, 12, 19}}, Case{45, {0, 9, 30, 45}}}) {
    auto component = [&](int i) {
      int k = 0;
      while (i >= g.cuts[k + 1]) ++k;
      return k;
    };
    for (unsigned seed : {1u, 7u, 42u}) {
      std::srand(seed);
      const int n = g.n;
      Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
          if (i == 5 || j == 5) continue;              // node 5 isolated
          if (component(i) != component(j)) continue;  // the components
          if (std::rand() % 3 == 0) continue;          // sparse
          w(i, j) = w(j, i) = 0.05 + double(std::rand() % 1000) / 250.0;
        }
      for (auto [tol, cap] : {std::pair{0.005, 6000}, std::pair{1e-9, 6000}, std::pair{1e-12, 9}}) {
        GenOptions o;
        o.tolerance = tol;
        o.max_sweeps = cap;
        int max_used = 0;
        const Eigen::MatrixXd all = generalized_erdos_numbers_all(w, o, &max_used);
        int max_single = 0;
        for (int m = 0; m < n; ++m) {
          int sweeps = 0;
          const Eigen::VectorXd one = generalized_erdos_numbers(w, m, o, &sweeps);
          if (m != 5) max_single = std::max(max_single, sweeps);
          for (int j = 0; j < n; ++j) {
            INFO("n " << n << " seed " << seed << " tol " << tol << " root " << m << " node " << j);
            if (std::isinf(one[j]))
              CHECK(std::isinf(all(m, j)));
            else
              CHECK(all(m, j) == one[j]);  // exact: the same arithmetic in the same order
          }
        }
        CHECK(max_used == max_single);
      }
    }
  }
}
