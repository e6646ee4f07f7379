#pragma once
// Small graphs with planted communities for the analysis tests.
#include <vector>

#include <Eigen/Core>

namespace fdaqc::test {

/// Cliques of the given sizes (intra weight `w`), consecutive cliques joined by one edge of
/// weight `bridge` between their first members; a ring if `ring` (last joined to first).
inline Eigen::MatrixXd clique_graph(const std::vector<int>& sizes, double w, double bridge,
                                    bool ring, int isolated = 0) {
  int n = isolated;
  for (int s : sizes) n += s;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  std::vector<int> first;
  int at = 0;
  for (int s : sizes) {
    first.push_back(at);
    for (int i = at; i < at + s; ++i)
      for (int j = at; j < at + s; ++j)
        if (i != j) a(i, j) = w;
    at += s;
  }
  const int c = int(sizes.size());
  // Bridge from the last member of clique g to the first member of clique h.
  auto join = [&](int g, int h) {
    const int u = first[g] + sizes[g] - 1, v = first[h];
    a(u, v) = a(v, u) = bridge;
  };
  for (int g = 0; g + 1 < c; ++g) join(g, g + 1);
  if (ring && c > 2) join(c - 1, 0);
  return a;
}

/// Labels of clique_graph(sizes, ...) : clique index per node, isolated nodes get their own.
inline std::vector<int> clique_labels(const std::vector<int>& sizes, int isolated = 0) {
  std::vector<int> l;
  int g = 0;
  for (int s : sizes) {
    for (int i = 0; i < s; ++i) l.push_back(g);
    ++g;
  }
  for (int i = 0; i < isolated; ++i) l.push_back(g++);
  return l;
}

/// Dissimilarity matrix with planted blocks: within ≈ 0.1, between ≈ 1 (deterministic jitter).
inline Eigen::MatrixXd planted_dissimilarity(const std::vector<int>& labels) {
  const int n = int(labels.size());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double jitter = 0.05 * (((i * 7 + j * 13) % 11) / 10.0 - 0.5);
      d(i, j) = d(j, i) = (labels[i] == labels[j] ? 0.1 : 1.0) + jitter;
    }
  return d;
}

}  // namespace fdaqc::test
