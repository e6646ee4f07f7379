// full_dp registrar (SPEC §3.5.1).
#include "plugins/registrars/full_dp.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include "fdaqc/curve/dp_registration.h"

namespace fdaqc {

FullDpRegistrar::FullDpRegistrar(const Options& options)
    : options_(options), kernel_(options.max_step) {}

RegistrationResult FullDpRegistrar::register_pair(const SrvfCurve& source,
                                                  const SrvfCurve& target) const {
  check_registration_inputs(source, target, "full_dp");
  DpPairSolver solver(source, target, kernel_);
  const int n = solver.size();
  // Round one at every seed (one DP + refit each).
  std::vector<SeedCandidate> cands(n);
  for (int s = 0; s < n; ++s) cands[s] = solver.solve_seed(s, solver.rigid().theta[s], 1);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const int k = std::min(options_.top_k, n);
  std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
    return cands[a].score > cands[b].score || (cands[a].score == cands[b].score && a < b);
  });
  SeedCandidate best = cands[order[0]];
  if (options_.rounds > 1) {
    for (int r = 0; r < k; ++r) {
      const SeedCandidate& c0 = cands[order[r]];
      SeedCandidate c = solver.solve_seed(c0.seed, c0.theta, options_.rounds - 1);
      if (c.score > best.score) best = std::move(c);
    }
  }
  RegistrationResult result = solver.make_result(best);
  result.message =
      "full_dp: " + std::to_string(n) + " seeds, top " + std::to_string(k) + " refined";
  return result;
}

}  // namespace fdaqc
