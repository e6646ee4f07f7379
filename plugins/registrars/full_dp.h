#pragma once
// full_dp (docs/method.md §3.5.1): DPs at every one of the N integer seeds, starting from θ of the
// rigid table, each followed by the closed-form rotation refit (`seed_rounds` rounds), then the
// top-k seeds are iterated until the score stops improving. The reference ("gold") registrar the
// others are scored against: the best fixed point of the rotation/warp coordinate ascent
// over all seeds (up to the top-k cut, see docs/registration.md).
#include <string>
#include <vector>

#include "fdaqc/config/fields.h"
#include "fdaqc/curve/dp.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

class FullDpRegistrar : public CurveRegistrar {
 public:
  struct Options {
    int max_step = 7;  // DP step-set size M: steps (a,b) coprime, 1 ≤ a,b ≤ M (docs/method.md §3.3)
    int seed_rounds = 3;    // DP + rotation-refit rounds at every seed
    int top_k = 24;         // best seeds after those rounds that are iterated further
    int rounds = 30;        // further rounds on the top-k seeds (they stop once nothing improves)
    int offset_screen = 8;  // distinct seeds screened by the offset search alone
    int offset_candidates = 3;  // best screened seeds whose start point is refined (0: off)
    int offset_rounds = 2;      // DP + refit rounds per start-offset refinement step
    // Rotation offsets (rad) tried from the winner before its last rounds (polish_rotation)
    std::vector<double> polish_offsets{-0.05, -0.02, 0.02, 0.05};
    template <class V>
    void visit(V& v) {
      v.field("max_step", max_step, "DP step-set size M (coprime steps up to M)",
              config::Range{1, 20});
      v.field("seed_rounds", seed_rounds, "DP + rotation-refit rounds at every seed",
              config::Range{1, 100});
      v.field("polish_offsets", polish_offsets,
              "rotation offsets (rad) tried from the winner before its last rounds");
      v.field("top_k", top_k, "best seeds iterated further", config::Range{1, 100000});
      v.field("rounds", rounds, "further DP + rotation-refit rounds on the top-k seeds (0: none)",
              config::Range{0, 100});
      v.field("offset_screen", offset_screen,
              "distinct seeds screened by the continuous start-offset search at their warp",
              config::Range{1, 1000});
      v.field("offset_candidates", offset_candidates,
              "best screened seeds whose start point is refined continuously with DPs (0: "
              "integer start points only)",
              config::Range{0, 1000});
      v.field("offset_rounds", offset_rounds,
              "DP + rotation-refit rounds after each continuous start-point step",
              config::Range{1, 100});
    }
  };

  explicit FullDpRegistrar(const Options& options);
  RegistrationResult register_pair(const SrvfCurve& source, const SrvfCurve& target) const override;
  /// Boundary landmarks: the segment-wise DP of register_with_boundary_landmarks() (same step
  /// set, `rounds` DP + rotation-refit rounds) instead of the seed search.
  RegistrationResult register_constrained(const SrvfCurve& source, const SrvfCurve& target,
                                          const BoundaryLandmarks& landmarks,
                                          const std::string& who) const override;

 private:
  Options options_;
  DpKernel kernel_;
};

}  // namespace fdaqc
