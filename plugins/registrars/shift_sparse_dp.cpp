// shift_sparse_dp registrar (SPEC §3.5.2).
#include "plugins/registrars/shift_sparse_dp.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fdaqc/curve/dp_registration.h"

namespace fdaqc {

ShiftSparseDpRegistrar::ShiftSparseDpRegistrar(const Options& options)
    : options_(options), kernel_(options.max_step) {}

RegistrationResult ShiftSparseDpRegistrar::register_pair(const SrvfCurve& source,
                                                         const SrvfCurve& target) const {
  check_registration_inputs(source, target, "shift_sparse_dp");
  DpPairSolver solver(source, target, kernel_);
  const int n = solver.size();
  const RigidShiftTable& rigid = solver.rigid();
  std::vector<char> visited(n, 0);
  std::vector<SeedCandidate> pool;

  // (a) best rigid seed + DP (the baseline).
  const int s0 = rigid.best();
  pool.push_back(solver.solve_seed(s0, rigid.theta[s0], options_.rounds));
  visited[s0] = 1;
  // (b) one DP (+ refit) at each of a sparse, evenly spaced set of seeds.
  const int m = std::min(options_.sparse_seeds, n);
  for (int k = 0; k < m; ++k) {
    const int s = static_cast<int>(std::llround(static_cast<double>(k) * n / m)) % n;
    if (visited[s]) continue;
    visited[s] = 1;
    pool.push_back(solver.solve_seed(s, rigid.theta[s], 1));
  }
  std::sort(pool.begin(), pool.end(), [](const SeedCandidate& a, const SeedCandidate& b) {
    return a.score > b.score || (a.score == b.score && a.seed < b.seed);
  });
  SeedCandidate best = pool.front();

  // (c) hill-climb over seeds from the best candidates, strip DPs around the current warp
  // moved by the seed change (target index j ↦ j - δ).
  const int n_climb = std::min<int>(options_.climb_candidates, static_cast<int>(pool.size()));
  for (int c = 0; c < n_climb; ++c) {
    SeedCandidate cur = pool[c];
    for (;;) {
      SeedCandidate step_best;
      for (int d = 1; d <= options_.climb_reach; ++d) {
        for (int sign : {+1, -1}) {
          const int delta = sign * d;
          const int s = ((cur.seed + delta) % n + n) % n;
          if (visited[s]) continue;
          visited[s] = 1;
          const DpBand band =
              band_around(cur.gamma, delta, options_.strip_half_width + std::abs(delta));
          SeedCandidate cand = solver.solve_seed(s, cur.theta, 1, &band);
          if (cand.score > step_best.score) step_best = std::move(cand);
        }
      }
      if (!step_best.valid() || step_best.score <= cur.score) break;
      cur = std::move(step_best);
    }
    if (cur.score > best.score) best = cur;
  }
  // Winner: full-grid DP with the further refit rounds (the strip may have cut it short).
  if (options_.rounds > 1 || best.seed != s0) {
    SeedCandidate c = solver.solve_seed(best.seed, best.theta, std::max(1, options_.rounds - 1));
    if (c.score > best.score) best = std::move(c);
  }
  RegistrationResult result = solver.make_result(best);
  result.message = "shift_sparse_dp: " + std::to_string(solver.dp_calls()) + " DPs";
  return result;
}

}  // namespace fdaqc
