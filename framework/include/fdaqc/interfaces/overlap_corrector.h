#pragma once
// Interface of the overlap correctors (paper §3.1, overlap correction; docs/qc.md). Plugins in
// plugins/overlap/: truncate_smooth (the paper), truncate_only, laplacian_smooth,
// damped_truncation, none. Each is a μ-update (interfaces/correction_strategy.h) run by the
// shared loop of qc/overlap_correction.h (StrategyCorrector); docs/extending.md shows a new one.
#include <memory>
#include <vector>

#include "fdaqc/core/map_result.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/interfaces/beltrami_solver.h"
#include "fdaqc/interfaces/correction_strategy.h"
#include "fdaqc/mesh/geometry.h"

namespace fdaqc {

/// Dirichlet data of one map: boundary vertices → target boundary points, interior landmark
/// vertices → target landmarks (hard constraints). Targets are in the target shape's own units
/// (no normalisation). boundary_vertices is normally source mesh.boundary_loop (in order) and
/// boundary_targets[i] the registered target point g(t_i) of sample i; landmark_vertices is
/// mesh.landmark_vertices and landmark_targets the target landmarks in the same order.
struct MapConstraints {
  std::vector<int> boundary_vertices;  ///< #B source vertex indices
  Points2 boundary_targets;            ///< #B by 2
  std::vector<int> landmark_vertices;  ///< #L source vertex indices (may be empty)
  Points2 landmark_targets;            ///< #L by 2
};

/// The two prepared systems a corrector may need for one source mesh: hard (boundary +
/// landmarks) and boundary-only (soft-landmark fallback). Created on first use and kept, so a
/// pairwise run reuses them for every target of the same source.
class LbsSystems {
 public:
  /// The mesh and the solver must outlive this object. Index checks happen in the solver's
  /// prepare() (InputError) on first use of each system.
  LbsSystems(const TriMesh& mesh, const BeltramiSolver& solver, std::vector<int> boundary_vertices,
             std::vector<int> landmark_vertices);
  LbsSystems(const TriMesh&& mesh, const BeltramiSolver& solver, std::vector<int>,
             std::vector<int>) = delete;
  LbsSystems(const TriMesh& mesh, const BeltramiSolver&& solver, std::vector<int>,
             std::vector<int>) = delete;
  /// Constraints = boundary vertices then landmark vertices (values in that order, #B+#L by 2).
  BeltramiSystem& hard();
  /// Constraints = boundary vertices only (#B by 2); = hard() when there are no landmarks.
  BeltramiSystem& boundary_only();
  const TriMesh& mesh() const { return mesh_; }
  const std::vector<int>& boundary_vertices() const { return boundary_; }
  const std::vector<int>& landmark_vertices() const { return landmarks_; }
  /// P1 gradients of the source mesh (#F by 6), computed on first use and kept.
  const FaceGradients& gradients();

 private:
  FaceGradients gradients_;
  bool have_gradients_ = false;
  const TriMesh& mesh_;
  const BeltramiSolver& solver_;
  std::vector<int> boundary_;
  std::vector<int> landmarks_;
  std::unique_ptr<BeltramiSystem> hard_;
  std::unique_ptr<BeltramiSystem> boundary_only_;
};

class OverlapCorrector {
 public:
  virtual ~OverlapCorrector() = default;
  /// Computes the map: first the μ = 0 solve with all constraints, then the corrector's
  /// iterations. The systems must belong to `constraints`' vertex sets. const, thread-safe.
  /// Correctors built on StrategyCorrector (qc/overlap_correction.h) implement it once, with
  /// the shared loop correct_overlaps(). Throws InputError on mismatched constraints.
  virtual MapResult correct(const MapConstraints& constraints, LbsSystems& systems) const = 0;
  /// The μ-update correct() runs, or nullptr for a corrector with a loop of its own. The
  /// conformance suite checks the contract of CorrectionStrategy on every one it gets.
  virtual const CorrectionStrategy* strategy() const { return nullptr; }
};

}  // namespace fdaqc
