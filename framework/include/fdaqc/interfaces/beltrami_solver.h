#pragma once
// Interface of the Linear Beltrami Solvers (docs/method.md §5). Plugins: lbs_cholmod, lbs_iterative
// (plugins/beltrami/). Precompute/solve split (libigl style): prepare() once per mesh and
// constraint set, then solve() for each μ and each set of Dirichlet values.
#include <memory>
#include <vector>

#include "fdaqc/core/beltrami_field.h"
#include "fdaqc/core/status.h"
#include "fdaqc/core/tri_mesh.h"

namespace fdaqc {

/// A prepared LBS system for one mesh and one set of Dirichlet vertices. Not thread-safe (it
/// owns factorisations and warm-start state); use one per thread.
class BeltramiSystem {
 public:
  virtual ~BeltramiSystem() = default;
  /// Solves ∇·(A_μ ∇u) = 0, ∇·(A_μ ∇v) = 0 with the constrained vertices pinned to
  /// `constrained_values` (#C by 2, in the order given to prepare()). `mu` is #F with |μ| < 1
  /// (InputError otherwise). Writes `mapped` (#V by 2). Only the numeric factorisation is redone
  /// when μ differs from the previous call; a new right-hand side alone reuses it.
  virtual Status solve(const BeltramiField& mu, const Points2& constrained_values,
                       Points2& mapped) = 0;
};

class BeltramiSolver {
 public:
  virtual ~BeltramiSolver() = default;
  /// Analyses the mesh and constraint set (distinct vertex indices, at least 3). Throws
  /// InputError for bad indices. The mesh must outlive the system.
  virtual std::unique_ptr<BeltramiSystem> prepare(const TriMesh& mesh,
                                                  const std::vector<int>& constrained) const = 0;
};

}  // namespace fdaqc
