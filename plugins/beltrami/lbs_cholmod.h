#pragma once
// `lbs_cholmod`: direct Linear Beltrami Solver on CHOLMOD (docs/method.md §5). prepare() builds the
// reduced pattern and runs the symbolic analysis once per mesh + constraint set; solve() redoes
// only the numeric factorisation when μ changed, and solves both coordinates with one
// factorisation (two right-hand sides). CHOLMOD stays in the .cpp (PIMPL): no public header
// includes SuiteSparse.
#include <string>

#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/beltrami_solver.h"

namespace fdaqc {

class LbsCholmod final : public BeltramiSolver {
 public:
  struct Options {
    // Factorisation kind. simplicial = LDLᵀ (fastest for 2D meshes up to ~1e5 vertices,
    // docs/method.md §5 measurements); supernodal = LLᵀ with dense supernodes; auto picks
    // simplicial below `supernodal_above` free vertices.
    std::string mode = "auto";
    // Free-vertex count from which `auto` switches to supernodal.
    int supernodal_above = 100000;
    // Fill-reducing ordering: amd (fast analysis) or best (CHOLMOD default: AMD, then METIS
    // or NESDIS if AMD fill is poor).
    std::string ordering = "amd";
    template <class V>
    void visit(V& v) {
      v.choice("mode", mode, "factorisation: auto, simplicial (LDL^T) or supernodal (LL^T)",
               {"auto", "simplicial", "supernodal"});
      v.field("supernodal_above", supernodal_above,
              "free vertices from which mode=auto uses supernodal", config::Range{1, 1e9});
      v.choice("ordering", ordering, "fill-reducing ordering", {"amd", "metis", "nesdis", "best"});
    }
  };

  explicit LbsCholmod(const Options& options);
  /// CHOLMOD's version ("major.minor.patch"), for provenance.json.
  static std::string library_version();
  /// See BeltramiSolver::prepare. Throws InputError for bad indices, SolverError if CHOLMOD
  /// fails in the analysis.
  std::unique_ptr<BeltramiSystem> prepare(const TriMesh& mesh,
                                          const std::vector<int>& constrained) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
