#pragma once
// Options shared by the truncation correctors (`truncate_smooth`, `laplacian_smooth`,
// `truncate_only`, `damped_truncation`; paper §3.1, docs/qc.md "Overlap correction"): the
// truncation level of their μ-update and the settings of the shared loop. Each plugin's
// Options derives from these and adds its own.
#include <string>

#include "fdaqc/config/fields.h"
#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

struct TruncationOptions {
  // Truncation level δ of paper eq. (truncation); the paper uses 0.9.
  double delta = 0.9;
  // Hard-constraint re-solves after the first μ = 0 solve (the paper: 100).
  int max_iterations = 100;
  // If overlaps remain after max_iterations, solve once more with the boundary only (soft
  // landmarks) and report the landmark residuals (status "fallback").
  bool soft_fallback = true;
  // Stop the re-solves early when the flipped count has not fallen for this many (0 = never,
  // the paper).
  int stall_iterations = 0;
  // Local untangling sweeps if overlaps remain (untangle_flipped_faces; 0 = off, the paper).
  int untangle_rounds = 0;
  // Early infeasibility test (qc/feasibility.h): report a folded map whose constraints admit no
  // bijective map as `infeasible` at once instead of iterating to the cap (false = the paper).
  bool infeasibility_test = true;

  template <class V>
  void visit(V& v) {
    v.field("delta", delta, "truncation level delta", config::Range{0.0, 1.0, true, true});
    v.field("max_iterations", max_iterations, "iteration cap", config::Range{0, 100000});
    v.field("soft_fallback", soft_fallback, "boundary-only solve if overlaps remain");
    v.field("stall_iterations", stall_iterations,
            "stop after this many iterations without fewer flips (0 = never)",
            config::Range{0, 100000});
    v.field("untangle_rounds", untangle_rounds,
            "local untangling sweeps if overlaps remain (0 = off)", config::Range{0, 100000});
    v.field("infeasibility_test", infeasibility_test,
            "report a map with no bijective solution for its mesh as infeasible at once "
            "(false = the paper)");
  }

  /// The settings of the shared loop (correct_overlaps) for the corrector `name`.
  CorrectionLoop loop(const std::string& name) const {
    CorrectionLoop l;
    l.max_iterations = max_iterations;
    l.soft_fallback = soft_fallback;
    l.stall_iterations = stall_iterations;
    l.untangle_rounds = untangle_rounds;
    l.infeasibility_test = infeasibility_test;
    l.name = name;
    return l;
  }
};

}  // namespace fdaqc
