#pragma once
// shift_sparse_dp (docs/method.md §3.5.2): the paper's simplified seed search done right:
// (a) best rigid seed + DP, (b) full DPs on a sparse subset of seeds, (c) seed hill-climbing
// (s±1, s±2, ...) around the best candidates with strip DPs; the best of all is returned.
#include <string>
#include <vector>

#include "fdaqc/config/fields.h"
#include "fdaqc/curve/dp.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

class ShiftSparseDpRegistrar : public CurveRegistrar {
 public:
  struct Options {
    int max_step = 7;           // DP step-set size M (docs/method.md §3.3)
    int rounds = 2;             // DP + rotation-refit rounds for the rigid seed
    int final_rounds = 30;      // full-grid rounds for the winner (stop once nothing improves)
    int coarse_factor = 4;      // stage (b): rank every seed on a grid N/coarse_factor (1: off)
    int coarse_candidates = 4;  // best coarse seeds given a fine strip DP
    int coarse_strip_half_width = 8;  // half-width (fine samples) around the coarse warp
    int sparse_seeds = 0;             // stage (b'): full DPs at evenly spaced seeds (0: none)
    int climb_candidates = 3;         // best distinct candidates hill-climbed in stage (c)
    int climb_reach = 2;              // neighbours s±1..s±reach tried at each climbing step
    int strip_half_width = 10;        // half-width (samples) of the strip DPs while climbing
    int offset_screen = 8;            // distinct candidates screened by the offset search alone
    int offset_candidates = 3;  // best screened candidates whose start point is refined (0: off)
    int offset_rounds = 2;      // DP + refit rounds per start-offset refinement step
    // Rotation offsets (rad) tried from the winner before its last rounds (polish_rotation)
    std::vector<double> polish_offsets{-0.05, -0.02, 0.02, 0.05};
    int polish_strip_half_width = 20;  // strip of the polish DPs around the winner (0: full grid)
    template <class V>
    void visit(V& v) {
      v.field("max_step", max_step, "DP step-set size M (coprime steps up to M)",
              config::Range{1, 20});
      v.field("rounds", rounds, "DP + rotation-refit rounds for the rigid seed",
              config::Range{1, 100});
      v.field("final_rounds", final_rounds,
              "full-grid DP + refit rounds for the winner, until no improvement (0: none)",
              config::Range{0, 100});
      v.field("polish_offsets", polish_offsets,
              "rotation offsets (rad) tried from the winner before its last rounds");
      v.field("polish_strip_half_width", polish_strip_half_width,
              "half-width (samples) of the strip DPs of the rotation polish (0: full grid)",
              config::Range{0, 100000});
      v.field("coarse_factor", coarse_factor,
              "seeds ranked by a DP at N/coarse_factor (1: no coarse stage)", config::Range{1, 64});
      v.field("coarse_candidates", coarse_candidates,
              "best coarse seeds refined by a fine strip DP", config::Range{0, 100000});
      v.field("coarse_strip_half_width", coarse_strip_half_width,
              "half-width (fine samples) of the strip around a coarse warp",
              config::Range{1, 100000});
      v.field("sparse_seeds", sparse_seeds, "number of evenly spaced seeds given a full DP",
              config::Range{0, 100000});
      v.field("climb_candidates", climb_candidates, "candidates hill-climbed over seeds",
              config::Range{0, 1000});
      v.field("climb_reach", climb_reach, "neighbours s±1..s±reach tried per climbing step",
              config::Range{1, 100});
      v.field("strip_half_width", strip_half_width, "half-width of strip DPs (samples)",
              config::Range{1, 100000});
      v.field("offset_screen", offset_screen,
              "distinct candidates (finalists, then coarse seeds of other regions) screened by "
              "the continuous start-offset search at their warp",
              config::Range{1, 1000});
      v.field("offset_candidates", offset_candidates,
              "best screened candidates whose start point is refined continuously with DPs (0: "
              "integer start points only)",
              config::Range{0, 1000});
      v.field("offset_rounds", offset_rounds,
              "DP + rotation-refit rounds after each continuous start-point step",
              config::Range{1, 100});
    }
  };

  /// The coarse stage is skipped when N/coarse_factor is below this.
  static constexpr int kMinCoarseSize = 8;
  /// Candidates of the continuous start-point stage are distinct when their seeds are more than
  /// N/kOffsetSeparationDivisor samples apart (one local optimum each).
  static constexpr int kOffsetSeparationDivisor = 32;

  explicit ShiftSparseDpRegistrar(const Options& options);
  RegistrationResult register_pair(const SrvfCurve& source, const SrvfCurve& target) const override;
  /// Boundary landmarks: the segment-wise DP of register_with_boundary_landmarks() (same step
  /// set, `final_rounds` DP + rotation-refit rounds) instead of the seed search.
  RegistrationResult register_constrained(const SrvfCurve& source, const SrvfCurve& target,
                                          const BoundaryLandmarks& landmarks,
                                          const std::string& who) const override;

 private:
  Options options_;
  DpKernel kernel_;
};

}  // namespace fdaqc
