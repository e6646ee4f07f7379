#pragma once
// shift_sparse_dp (SPEC §3.5.2): the paper's simplified seed search done right:
// (a) best rigid seed + DP, (b) full DPs on a sparse subset of seeds, (c) seed hill-climbing
// (s±1, s±2, ...) around the best candidates with strip DPs; the best of all is returned.
#include "fdaqc/config/fields.h"
#include "fdaqc/curve/dp.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

class ShiftSparseDpRegistrar : public CurveRegistrar {
 public:
  struct Options {
    int max_step = 7;           // DP step-set size M (SPEC §3.3)
    int rounds = 2;             // DP + rotation-refit rounds for the rigid seed and the winner
    int sparse_seeds = 16;      // seeds of stage (b), evenly spaced (every N/sparse_seeds)
    int climb_candidates = 3;   // best distinct candidates hill-climbed in stage (c)
    int climb_reach = 2;        // neighbours s±1..s±reach tried at each climbing step
    int strip_half_width = 10;  // half-width (samples) of the strip DPs while climbing
    template <class V>
    void visit(V& v) {
      v.field("max_step", max_step, "DP step-set size M (coprime steps up to M)",
              config::Range{1, 20});
      v.field("rounds", rounds, "DP + rotation-refit rounds for the rigid seed and the winner",
              config::Range{1, 10});
      v.field("sparse_seeds", sparse_seeds, "number of evenly spaced seeds given a full DP",
              config::Range{1, 100000});
      v.field("climb_candidates", climb_candidates, "candidates hill-climbed over seeds",
              config::Range{0, 1000});
      v.field("climb_reach", climb_reach, "neighbours s±1..s±reach tried per climbing step",
              config::Range{1, 100});
      v.field("strip_half_width", strip_half_width, "half-width of strip DPs (samples)",
              config::Range{1, 100000});
    }
  };

  explicit ShiftSparseDpRegistrar(const Options& options);
  RegistrationResult register_pair(const SrvfCurve& source, const SrvfCurve& target) const override;

 private:
  Options options_;
  DpKernel kernel_;
};

}  // namespace fdaqc
