#pragma once
// The shared overlap-correction loop (paper §3.1, overlap correction; docs/qc.md "Overlap
// correction"): μ = 0 solve with all hard constraints, then re-solves with the μ a corrector's
// strategy proposes (interfaces/correction_strategy.h) until no face is flipped, with the stall
// test, local untangling and the soft-landmark fallback. Every overlap-corrector plugin is a
// StrategyCorrector over its own μ-update (docs/extending.md).
#include <string>

#include "fdaqc/core/map_result.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/interfaces/correction_strategy.h"
#include "fdaqc/interfaces/overlap_corrector.h"
#include "fdaqc/qc/beltrami_updates.h"
#include "fdaqc/qc/untangle.h"

namespace fdaqc {

/// Settings of the shared correction loop; the μ-update is the strategy's.
struct CorrectionLoop {
  int max_iterations = 100;  ///< hard re-solves after the first μ = 0 solve (0 = none)
  int stall_iterations = 0;  ///< > 0: stop when the flipped count has not fallen for this many
  /// Early infeasibility test (qc/feasibility.h): a folded μ = 0 map whose constraints admit no
  /// bijective map is reported at once (branch and status "infeasible"; false = the paper).
  bool infeasibility_test = false;
  int untangle_rounds = 0;    ///< > 0: local untangling if overlaps remain (untangle_flipped_faces)
  bool soft_fallback = true;  ///< boundary-only solve if overlaps remain at the end
  std::string name = "corrector";  ///< corrector name for messages
};

/// The map of paper §3.1: μ = 0 solve with all hard constraints, then up to max_iterations
/// re-solves with the μ `strategy` proposes, until no face is flipped, the strategy is done, or
/// (stall_iterations > 0) the flipped count has not fallen for stall_iterations re-solves.
/// If overlaps remain: with untangle_rounds > 0 they are first untangled locally with every
/// constraint kept (branch "untangled" when that removes them); then, if landmarks exist and
/// soft_fallback, one boundary-only solve with the strategy's fallback proposal. When the map
/// folds but max_iterations ≤ 0 and !soft_fallback, nothing is tried (branch "none").
/// With infeasibility_test, a folded μ = 0 map is first checked with find_infeasible_faces():
/// if no bijective map keeps every hard constraint, no hard re-solve or untangling is made;
/// the soft-landmark fallback is still tried when landmarks exist, soft_fallback is set and the
/// boundary alone admits a bijective map; otherwise branch "infeasible", status kInfeasible,
/// 0 iterations.
/// Fills every field of MapResult: branch ∈ {"no_overlap", "corrected", "untangled",
/// "fallback_soft_landmarks", "cap", "none", "infeasible"}, status (kSuccess; kFallback for the
/// soft branch; kInfeasible for "infeasible"; kNoConvergence when overlaps remain otherwise or
/// an iterative solve did not converge), the
/// per-iteration log (iteration 0 = μ = 0 solve; an untangled map or the fallback solve is
/// logged last), landmark residuals and boundary_in_order. Throws InputError if `constraints`
/// do not match the systems' vertex sets or sizes, or if the strategy proposes a μ that is not
/// #F finite coefficients with |μ| < 1.
MapResult correct_overlaps(const MapConstraints& constraints, LbsSystems& systems,
                           const CorrectionStrategy& strategy, const CorrectionLoop& loop);

/// An overlap-corrector plugin made of a μ-update and the shared loop. `Strategy` derives from
/// CorrectionStrategy and has a nested `Options` (a visit() field list: the plugin's YAML
/// params and `fdaqc plugins` help), a constructor `Strategy(const Options&)` that validates
/// them, and `CorrectionLoop loop() const`. Register it with
/// `r.overlap_correctors.add<StrategyCorrector<Strategy>>("name", "summary")`.
template <class Strategy>
class StrategyCorrector final : public OverlapCorrector {
 public:
  using Options = typename Strategy::Options;
  /// Throws what Strategy's constructor throws (ConfigError for options out of range).
  explicit StrategyCorrector(const Options& options)
      : strategy_(options), loop_(strategy_.loop()) {}
  /// correct_overlaps() with the strategy and its loop settings.
  MapResult correct(const MapConstraints& constraints, LbsSystems& systems) const override {
    return correct_overlaps(constraints, systems, strategy_, loop_);
  }
  const CorrectionStrategy* strategy() const override { return &strategy_; }

 private:
  Strategy strategy_;
  CorrectionLoop loop_;
};

/// Stacks boundary then landmark targets (#B+#L by 2), the value order of LbsSystems::hard().
/// Throws InputError if the sizes disagree or values are non-finite.
Points2 stacked_targets(const MapConstraints& constraints);

/// Fills mu, flipped_faces, max/mean |μ|, landmark residuals and (if check_boundary)
/// boundary_in_order of `result` from result.mapped (#V by 2). The boundary test is O(#B²);
/// the loop makes it once per map, since every solve keeps the boundary where the first put it.
void summarize_map(const MapConstraints& constraints, LbsSystems& systems, MapResult& result,
                   bool check_boundary = true);

}  // namespace fdaqc
