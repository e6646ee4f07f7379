#include "fdaqc/analysis/communities.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/core/errors.h"

namespace fdaqc::analysis {
namespace {

struct Edge {
  int to;
  double w;
};

// Adjacency lists with double weights; self-loops are dropped by skipping j == i while
// reading the row, so each weight stays aligned with its neighbour (the authors' code
// mis-aligned weights after deleting self-loops).
std::vector<std::vector<Edge>> adjacency(const Eigen::MatrixXd& w) {
  if (w.rows() != w.cols() || w.rows() < 1)
    throw InputError("gen_communities: need a non-empty square weight matrix, got " +
                     std::to_string(w.rows()) + " by " + std::to_string(w.cols()));
  require_finite(w, "gen_communities");
  const Eigen::Index n = w.rows();
  std::vector<std::vector<Edge>> adj(n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      if (w(i, j) < 0)
        throw InputError("gen_communities: weight (" + std::to_string(i) + "," + std::to_string(j) +
                         ") is negative");
      if (std::abs(w(i, j) - w(j, i)) > 1e-12 * std::max(1.0, std::abs(w(i, j))))
        throw InputError("gen_communities: weight matrix is not symmetric at (" +
                         std::to_string(i) + "," + std::to_string(j) + ")");
      if (i != j && w(i, j) > 0) adj[i].push_back({int(j), w(i, j)});
    }
  return adj;
}

std::vector<int> components(const std::vector<std::vector<Edge>>& adj) {
  std::vector<int> comp(adj.size(), -1);
  int c = 0;
  std::vector<int> stack;
  for (std::size_t s = 0; s < adj.size(); ++s) {
    if (comp[s] >= 0) continue;
    comp[s] = c;
    stack.assign(1, int(s));
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      for (const auto& e : adj[u])
        if (comp[e.to] < 0) {
          comp[e.to] = c;
          stack.push_back(e.to);
        }
    }
    ++c;
  }
  return comp;
}

Eigen::VectorXd erdos(const std::vector<std::vector<Edge>>& adj, const std::vector<int>& comp,
                      int root, const GenOptions& o, int* sweeps_out, bool* converged) {
  const int n = int(adj.size());
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd eps(n), next(n);
  for (int j = 0; j < n; ++j) eps[j] = j == root ? 0.0 : (comp[j] == comp[root] ? 1.0 : inf);
  std::vector<double> strength(n, 0.0);
  for (int j = 0; j < n; ++j)
    for (const auto& e : adj[j]) strength[j] += e.w;
  next = eps;
  int sweeps = 0;
  bool done = false;
  while (sweeps < o.max_sweeps) {
    ++sweeps;
    double change = 0.0;
    for (int j = 0; j < n; ++j) {
      if (j == root || comp[j] != comp[root]) continue;
      double denom = 0.0;
      for (const auto& e : adj[j]) denom += e.w / (eps[e.to] + 1.0 / e.w);
      next[j] = strength[j] / denom;
      change = std::max(change, std::abs(next[j] - eps[j]));
    }
    eps.swap(next);
    if (change < o.tolerance) {
      done = true;
      break;
    }
  }
  if (sweeps_out) *sweeps_out = sweeps;
  if (converged) *converged = done;
  return eps;
}

// Fracture repair of the communities `label` (0-based, numbered by first member) of the graph
// `adj`; returns canonical labels and counts the merges.
std::vector<int> repair(const std::vector<std::vector<Edge>>& adj, std::vector<int> label,
                        int* merges) {
  const int n = int(adj.size());
  int m = 0;
  for (int x : label) m = std::max(m, x + 1);
  // Fracture repair on K (double precision throughout): k_gh = total weight of the edges
  // between g and h, k_gg = total weight of the edges inside g, each edge counted once (as the
  // authors' code does; CᵀWC would count an inside edge twice).
  std::vector<std::vector<int>> members(m);
  for (int v = 0; v < n; ++v) members[label[v]].push_back(v);
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m, m);
  for (int v = 0; v < n; ++v)
    for (const auto& e : adj[v])
      if (e.to > v) {
        const int g = label[v], h = label[e.to];
        k(g, h) += e.w;
        if (g != h) k(h, g) += e.w;
      }
  std::vector<bool> alive(m, true);
  for (;;) {
    int bg = -1, bh = -1;
    double best = -1.0;
    // Pairs in the authors' order (h ascending, then g < h ascending); the first maximum wins.
    for (int h = 1; h < m; ++h) {
      if (!alive[h]) continue;
      for (int g = 0; g < h; ++g) {
        if (!alive[g]) continue;
        if (!(k(g, h) > std::min(k(g, g), k(h, h)))) continue;
        const double size = double(std::max(members[g].size(), members[h].size()));
        const double score = k(g, h) / (size * size);
        if (score > best) {
          best = score;
          bg = g;
          bh = h;
        }
      }
    }
    if (bg < 0) break;
    // Merge bh into bg: the edges between them become inside edges (counted once).
    const double inside = k(bg, bg) + k(bh, bh) + k(bg, bh);
    k.row(bg) += k.row(bh);
    k.col(bg) += k.col(bh);
    k(bg, bg) = inside;
    k.row(bh).setZero();
    k.col(bh).setZero();
    members[bg].insert(members[bg].end(), members[bh].begin(), members[bh].end());
    members[bh].clear();
    alive[bh] = false;
    ++*merges;
  }
  for (int g = 0; g < m; ++g)
    for (int v : members[g]) label[v] = g;
  return canonical_labels(label);
}

}  // namespace

Eigen::VectorXd generalized_erdos_numbers(const Eigen::MatrixXd& w, int root,
                                          const GenOptions& options, int* sweeps) {
  const auto adj = adjacency(w);
  if (root < 0 || root >= int(adj.size()))
    throw InputError("generalized_erdos_numbers: root " + std::to_string(root) + " out of range");
  return erdos(adj, components(adj), root, options, sweeps, nullptr);
}

GenCommunities gen_communities(const Eigen::MatrixXd& w, const GenOptions& options) {
  if (!(options.tolerance > 0) || options.max_sweeps < 1)
    throw InputError("gen_communities: tolerance must be > 0 and max_sweeps >= 1");
  const auto adj = adjacency(w);
  const auto comp = components(adj);
  const int n = int(adj.size());
  GenCommunities r;
  r.cuf.assign(n, 0);
  std::vector<int> degree(n);
  for (int j = 0; j < n; ++j) degree[j] = int(adj[j].size());

  // Erdős numbers for every root: eps_to[m](n) = ε_{n→m}, node n's number with m as the root.
  std::vector<Eigen::VectorXd> eps_to(n);
  for (int m = 0; m < n; ++m) {
    if (adj[m].empty()) continue;
    int sweeps = 0;
    bool converged = false;
    eps_to[m] = erdos(adj, comp, m, options, &sweeps, &converged);
    r.max_sweeps_used = std::max(r.max_sweeps_used, sweeps);
    if (!converged) ++r.unconverged_roots;
  }

  // Closest unpopular friend of every node (docs/analysis.md "GEN"): the candidates m of n are
  // ranked by ε_{n→m} (n's own Erdős number with m as the root), as the authors' code does.
  std::vector<int> order;
  std::vector<double> key(n);
  for (int v = 0; v < n; ++v) {
    if (adj[v].empty()) {
      r.cuf[v] = v;
      r.isolated.push_back(v);
      continue;
    }
    order.clear();
    for (int j = 0; j < n; ++j)
      if (j != v && comp[j] == comp[v]) {
        key[j] = eps_to[j](v);
        order.push_back(j);
      }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
    int friend_ = order[0];
    for (std::size_t i = 1; i < order.size(); ++i)
      if (degree[order[i]] <= degree[order[i - 1]]) {
        friend_ = order[i];
        break;
      }
    r.cuf[v] = friend_;
  }

  // Friend paths n → CUF(n) → ...; paths sharing a node are one community, i.e. the
  // connected components of the CUF functional graph (union-find).
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (int v = 0; v < n; ++v) parent[find(v)] = find(r.cuf[v]);
  std::vector<int> label(n);
  for (int v = 0; v < n; ++v) label[v] = find(v);
  label = canonical_labels(label);
  int m = 0;
  for (int x : label) m = std::max(m, x + 1);
  r.communities_before_repair = m;

  r.labels = repair(adj, label, &r.repair_merges);
  for (int x : r.labels) r.n_communities = std::max(r.n_communities, x + 1);
  return r;
}

std::vector<int> fracture_repair(const Eigen::MatrixXd& w, const std::vector<int>& communities,
                                 int* merges) {
  const auto adj = adjacency(w);
  if (communities.size() != adj.size())
    throw InputError("fracture_repair: " + std::to_string(communities.size()) +
                     " community labels for " + std::to_string(adj.size()) + " nodes");
  int count = 0;
  auto out = repair(adj, canonical_labels(communities), &count);
  if (merges) *merges = count;
  return out;
}

}  // namespace fdaqc::analysis
