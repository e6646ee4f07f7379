#pragma once
// full_dp (SPEC §3.5.1): DP at every one of the N integer seeds with θ from the rigid table,
// closed-form rotation refit, then further refit rounds on the top-k seeds. The reference
// ("gold") registrar the others are scored against.
#include "fdaqc/config/fields.h"
#include "fdaqc/curve/dp.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

class FullDpRegistrar : public CurveRegistrar {
 public:
  struct Options {
    int max_step = 7;  // DP step-set size M: steps (a,b) coprime, 1 ≤ a,b ≤ M (SPEC §3.3)
    int rounds = 2;    // DPs per seed in the refit loop (DP, refit θ, DP again if θ moved)
    int top_k = 32;    // seeds (best after round one) that get the further rounds
    template <class V>
    void visit(V& v) {
      v.field("max_step", max_step, "DP step-set size M (coprime steps up to M)",
              config::Range{1, 20});
      v.field("rounds", rounds, "DP + rotation-refit rounds on the top-k seeds",
              config::Range{1, 10});
      v.field("top_k", top_k, "seeds that get rounds beyond the first", config::Range{1, 100000});
    }
  };

  explicit FullDpRegistrar(const Options& options);
  RegistrationResult register_pair(const SrvfCurve& source, const SrvfCurve& target) const override;

 private:
  Options options_;
  DpKernel kernel_;
};

}  // namespace fdaqc
