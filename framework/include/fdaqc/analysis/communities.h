#pragma once
// Community detection by generalized Erdős numbers (GEN): Morrison & Mahadevan (2012),
// "Discovering communities through friendship", PLoS ONE 7(7):e38704; docs/method.md §7.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fdaqc::analysis {

struct GenOptions {
  double tolerance = 0.005;  ///< absolute tolerance on max |Δε| of one Jacobi sweep
  int max_sweeps = 6000;     ///< Jacobi sweep cap per root
};

struct GenCommunities {
  std::vector<int> labels;  ///< #n, 0-based, numbered by first member
  int n_communities = 0;
  std::vector<int> isolated;  ///< nodes without any edge (singleton communities)
  std::vector<int> cuf;       ///< #n closest unpopular friend of each node (itself if isolated)
  int communities_before_repair = 0;
  int repair_merges = 0;      ///< fracture-repair merges performed
  int max_sweeps_used = 0;    ///< largest Jacobi sweep count over the roots
  int unconverged_roots = 0;  ///< roots whose Jacobi iteration hit max_sweeps
};

/// Generalized Erdős numbers ε_{j→root} for one root (#n; ε_root = 0, +inf for nodes not
/// connected to the root): Jacobi iteration from ε = 1 of
///   ε_j = W_j / Σ_{k∈N(j)} w_jk / (ε_k + 1/w_jk),  W_j = Σ_{k∈N(j)} w_jk,
/// until max |Δε| < tolerance or max_sweeps. Self-loops are ignored. `sweeps` receives the
/// number of sweeps. `w` as for gen_communities().
Eigen::VectorXd generalized_erdos_numbers(const Eigen::MatrixXd& w, int root,
                                          const GenOptions& options, int* sweeps = nullptr);

/// generalized_erdos_numbers() for every root at once: row m is ε_{·→m} with m as the root
/// (#n by n; an isolated root has 0 at itself and +inf elsewhere). Several roots share each
/// pass over the edges, with each root's arithmetic unchanged, so row m equals
/// generalized_erdos_numbers(w, m, options) bit for bit. `max_sweeps_used` receives the largest
/// sweep count. `w` as for gen_communities().
Eigen::MatrixXd generalized_erdos_numbers_all(const Eigen::MatrixXd& w, const GenOptions& options,
                                              int* max_sweeps_used = nullptr);

/// GEN communities of the weighted undirected graph `w` (#n by n, symmetric, finite, ≥ 0;
/// the diagonal is ignored; weights are doubles throughout, so 0.5 edges of a thresholded
/// graph count as 0.5). Steps (docs/analysis.md "GEN", paper §3.3.2): ε for every root;
/// CUF(n): the other nodes m of n's connected component sorted by ε_{n→m} ascending (n's own
/// Erdős number with m as the root, as the authors' code does; ties by index) s_0, s_1, ...;
/// the first s_i (i ≥ 1) with deg(s_i) ≤ deg(s_{i-1}) (deg = number of neighbours), else s_0;
/// communities = connected components of the n → CUF(n) friend paths; fracture repair: while
/// some pair has k_gh > min(k_gg, k_hh), merge the pair maximising k_gh / max(n_g, n_h)²
/// (k_gh = total weight of the edges between g and h, k_gg = total weight of the edges inside
/// g, each edge counted once, as the authors' code does). Isolated nodes are singleton
/// communities, listed in `isolated`. Throws InputError on a bad matrix (names i,j).
GenCommunities gen_communities(const Eigen::MatrixXd& w, const GenOptions& options = {});

/// The fracture repair step of gen_communities() alone, on given communities (#n labels, any
/// non-negative values) of the graph `w` (as for gen_communities()): while some pair has
/// k_gh > min(k_gg, k_hh), merge the pair maximising k_gh / max(n_g, n_h)², each edge counted
/// once. Returns labels numbered by first member; `merges` receives the number of merges.
/// Throws InputError on a bad matrix or a label count other than n.
std::vector<int> fracture_repair(const Eigen::MatrixXd& w, const std::vector<int>& communities,
                                 int* merges = nullptr);

}  // namespace fdaqc::analysis
