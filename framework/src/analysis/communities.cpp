#include "fdaqc/analysis/communities.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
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

// Erdős numbers for many roots at once: the same Jacobi iteration as erdos(), run for kLanes
// roots side by side so that one pass over a node's edges serves kLanes roots (the divisions
// of different roots are independent and go to SIMD lanes). Every lane does exactly the
// scalar arithmetic of erdos() in the same order (w / (ε_k + 1/w), summed over the edges in
// adjacency order; 1/w is computed once per edge, the same value erdos() computes each
// time), and a lane stops when its own root converges, so each root's numbers and sweep count
// are bit-identical to erdos() for that root (tested).
//
// Two things keep the lanes busy without changing that arithmetic. The iteration runs over one
// connected component at a time, on that component's nodes only: a root's numbers outside its
// component are +∞ and never enter a denominator inside it, and the maximum |Δε| of a sweep is
// the same over fewer nodes that were all masked out. And a lane whose root has stopped takes
// the component's next root at once (its ε reset to erdos()'s start), instead of idling until
// the slowest root of a fixed group of kLanes has converged: sweep counts of one graph differ by
// 10× and more between roots.
constexpr int kLanes = 8;

// One connected component as a CSR graph in local node numbers; `nodes` maps them back.
struct ComponentGraph {
  std::vector<int> nodes;      // global node of local node k, ascending
  std::vector<int> start, to;  // edges of local node k are [start[k], start[k + 1])
  std::vector<double> w, inv_w;
  std::vector<double> strength;
};

// The components of `adj` with at least one edge, in the order of their first node; every edge
// keeps its place in its node's adjacency list (the summation order of erdos()).
std::vector<ComponentGraph> component_graphs(const std::vector<std::vector<Edge>>& adj,
                                             const std::vector<int>& comp) {
  const int n = int(adj.size());
  int n_comp = 0;
  for (int c : comp) n_comp = std::max(n_comp, c + 1);
  std::vector<ComponentGraph> graphs(static_cast<size_t>(n_comp));
  std::vector<int> local(static_cast<size_t>(n), -1);
  for (int j = 0; j < n; ++j) {
    if (adj[j].empty()) continue;  // isolated: no root, no numbers
    ComponentGraph& g = graphs[static_cast<size_t>(comp[j])];
    local[j] = int(g.nodes.size());
    g.nodes.push_back(j);
  }
  for (ComponentGraph& g : graphs) {
    g.start.assign(1, 0);
    g.strength.assign(g.nodes.size(), 0.0);
    for (size_t k = 0; k < g.nodes.size(); ++k) {
      for (const auto& e : adj[g.nodes[k]]) {
        g.to.push_back(local[e.to]);
        g.w.push_back(e.w);
        g.inv_w.push_back(1.0 / e.w);
        g.strength[k] += e.w;  // the order of erdos()
      }
      g.start.push_back(int(g.to.size()));
    }
  }
  graphs.erase(std::remove_if(graphs.begin(), graphs.end(),
                              [](const ComponentGraph& g) { return g.nodes.empty(); }),
               graphs.end());
  return graphs;
}

// ε for every root of the component g (all its nodes); eps_to[root] receives the numbers of
// all n nodes (+∞ outside the component). Lane l of local node k lives at [k * kLanes + l]; the
// inner loops over the lanes vectorise.
__attribute__((target_clones("avx2", "default"))) void erdos_component(
    const ComponentGraph& g, int n, const GenOptions& o, std::vector<Eigen::VectorXd>& eps_to,
    int* max_sweeps_used, int* unconverged) {
  const int nc = int(g.nodes.size());
  const double inf = std::numeric_limits<double>::infinity();
  const size_t size = static_cast<size_t>(nc) * kLanes;
  // A lane that runs no root keeps ε = 1 and a zero mask: its values are computed and dropped.
  std::vector<double> eps(size, 1.0), next(size, 1.0);
  // mask[k * kLanes + l] = −1: local node k is updated for lane l (a running lane, not its root).
  std::vector<long long> mask(size, 0);
  std::array<int, kLanes> root{}, sweeps{};
  root.fill(-1);
  int queued = 0, running = 0;
  auto start_root = [&](int l) {  // the next root of the component into lane l, or none
    if (queued >= nc) {
      root[l] = -1;
      return;
    }
    root[l] = queued++;
    sweeps[l] = 0;
    for (int k = 0; k < nc; ++k) {
      eps[static_cast<size_t>(k) * kLanes + l] = k == root[l] ? 0.0 : 1.0;
      mask[static_cast<size_t>(k) * kLanes + l] = k == root[l] ? 0 : -1;
    }
    ++running;
  };
  for (int l = 0; l < kLanes; ++l) start_root(l);
  // GCC vector types (4 doubles; two of them per node): explicit, because the compiler does
  // not vectorise the lane loop on its own. Element-wise IEEE operations, as in erdos().
  typedef double V4 __attribute__((vector_size(32)));
  typedef long long M4 __attribute__((vector_size(32)));
  while (running > 0) {
    V4 change0 = {}, change1 = {};
    for (int k = 0; k < nc; ++k) {
      V4 denom0 = {}, denom1 = {};
      for (int e = g.start[k]; e < g.start[k + 1]; ++e) {
        const double* ek = &eps[static_cast<size_t>(g.to[e]) * kLanes];
        const double w = g.w[e], iw = g.inv_w[e];
        V4 x0, x1;
        std::memcpy(&x0, ek, sizeof x0);
        std::memcpy(&x1, ek + 4, sizeof x1);
        denom0 += w / (x0 + iw);
        denom1 += w / (x1 + iw);
      }
      const size_t at = static_cast<size_t>(k) * kLanes;
      const double sk = g.strength[k];
      M4 u0, u1;
      std::memcpy(&u0, &mask[at], sizeof u0);
      std::memcpy(&u1, &mask[at + 4], sizeof u1);
      V4 e0, e1;
      std::memcpy(&e0, &eps[at], sizeof e0);
      std::memcpy(&e1, &eps[at + 4], sizeof e1);
      const V4 value0 = sk / denom0, value1 = sk / denom1;
      const V4 n0 = u0 ? value0 : e0, n1 = u1 ? value1 : e1;
      std::memcpy(&next[at], &n0, sizeof n0);
      std::memcpy(&next[at + 4], &n1, sizeof n1);
      // |value − ε| where updated, 0 elsewhere.
      const V4 zero = {};
      V4 d0 = value0 - e0, d1 = value1 - e1;
      d0 = d0 < zero ? -d0 : d0;
      d1 = d1 < zero ? -d1 : d1;
      d0 = u0 ? d0 : zero;
      d1 = u1 ? d1 : zero;
      change0 = change0 > d0 ? change0 : d0;
      change1 = change1 > d1 ? change1 : d1;
    }
    double change[kLanes];
    std::memcpy(change, &change0, sizeof change0);
    std::memcpy(change + 4, &change1, sizeof change1);
    eps.swap(next);
    for (int l = 0; l < kLanes; ++l) {
      if (root[l] < 0) continue;
      ++sweeps[l];
      const bool stop = change[l] < o.tolerance;
      if (!stop && sweeps[l] < o.max_sweeps) continue;
      Eigen::VectorXd& out = eps_to[static_cast<size_t>(g.nodes[static_cast<size_t>(root[l])])];
      out.setConstant(n, inf);
      for (int k = 0; k < nc; ++k)
        out[g.nodes[static_cast<size_t>(k)]] = eps[static_cast<size_t>(k) * kLanes + l];
      *max_sweeps_used = std::max(*max_sweeps_used, sweeps[l]);
      if (!stop) ++*unconverged;
      --running;
      for (int k = 0; k < nc; ++k) mask[static_cast<size_t>(k) * kLanes + l] = 0;
      start_root(l);
    }
  }
}

// Erdős numbers for every root with an edge (eps_to[m] stays empty for isolated m).
std::vector<Eigen::VectorXd> erdos_all(const std::vector<std::vector<Edge>>& adj,
                                       const std::vector<int>& comp, const GenOptions& o,
                                       int* max_sweeps_used, int* unconverged) {
  const int n = int(adj.size());
  std::vector<Eigen::VectorXd> eps_to(static_cast<size_t>(n));
  for (const ComponentGraph& g : component_graphs(adj, comp))
    erdos_component(g, n, o, eps_to, max_sweeps_used, unconverged);
  return eps_to;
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

Eigen::MatrixXd generalized_erdos_numbers_all(const Eigen::MatrixXd& w, const GenOptions& options,
                                              int* max_sweeps_used) {
  const auto adj = adjacency(w);
  const auto comp = components(adj);
  const Eigen::Index n = w.rows();
  int used = 0, unconverged = 0;
  const auto eps_to = erdos_all(adj, comp, options, &used, &unconverged);
  Eigen::MatrixXd out(n, n);
  for (Eigen::Index m = 0; m < n; ++m) {
    if (eps_to[m].size() == n) {
      out.row(m) = eps_to[m].transpose();
    } else {
      out.row(m).setConstant(std::numeric_limits<double>::infinity());
      out(m, m) = 0.0;
    }
  }
  if (max_sweeps_used) *max_sweeps_used = used;
  return out;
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
  const std::vector<Eigen::VectorXd> eps_to =
      erdos_all(adj, comp, options, &r.max_sweeps_used, &r.unconverged_roots);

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
