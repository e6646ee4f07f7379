#pragma once
// The μ-update of an overlap corrector (paper §3.1, overlap correction; docs/qc.md "Overlap
// correction"). The shared correction loop of qc/overlap_correction.h solves, counts flipped
// faces, stops on a stall, untangles and falls back to soft landmarks; a strategy only says
// which μ to solve with next, or that it has nothing more to propose.
#include "fdaqc/core/beltrami_field.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/core/types.h"

namespace fdaqc {

/// The current map of the correction loop, as a strategy sees it before the next solve.
struct CorrectionState {
  const TriMesh& mesh;             ///< the source mesh (#V vertices, #F faces)
  const Points2& mapped;           ///< #V by 2 image of the last solve
  const BeltramiField& mu;         ///< #F measured μ of `mapped` (non-finite on degenerate faces)
  const BeltramiField& solved_mu;  ///< #F μ the last solve used (0 after the first, μ = 0 solve)
  int flipped_faces = 0;           ///< faces of `mapped` with is_flipped(μ) (qc/beltrami.h), > 0
  int iteration = 0;               ///< iteration of the last solve (0 = the μ = 0 solve)
  bool fallback = false;           ///< true: the proposal is for the boundary-only fallback solve
};

/// A corrector's μ-update. Implementations must be stateless between calls (const and
/// thread-safe: one strategy serves the maps of a pairwise run in parallel); what a step needs
/// from earlier steps is in CorrectionState (e.g. solved_mu for a damped update).
class CorrectionStrategy {
 public:
  virtual ~CorrectionStrategy() = default;
  /// Proposes the μ of the next solve. Returns true after writing #F finite coefficients with
  /// |μ| < 1 into `next` (the loop checks this and throws InputError naming the corrector
  /// otherwise), or false when the strategy is done: the loop then re-solves no more (for a
  /// proposal with state.fallback: no fallback solve, branch "cap"). Called only while faces
  /// are flipped. May throw InputError for a state it cannot handle.
  virtual bool propose(const CorrectionState& state, BeltramiField& next) const = 0;
};

}  // namespace fdaqc
