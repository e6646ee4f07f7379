// shift_sparse_dp registrar (docs/method.md §3.5.2).
#include "plugins/registrars/shift_sparse_dp.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fdaqc/curve/boundary_landmarks.h"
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
  auto by_score = [](const SeedCandidate& a, const SeedCandidate& b) {
    return a.score > b.score || (a.score == b.score && a.seed < b.seed);
  };

  // (a) best rigid seed + DP (the baseline).
  const int s0 = rigid.best();
  pool.push_back(solver.solve_seed(s0, rigid.theta[s0], options_.rounds));
  visited[s0] = 1;

  // (b) coarse-to-fine ranking: one DP at N/coarse_factor for every coarse seed (docs/method.md
  // §3.4: the rigid score does not predict the elastic optimum, so seeds are ranked by a DP), then
  // the best coarse seeds, apart by more than one coarse step, get a fine strip DP around
  // their coarse warp.
  const int nc = options_.coarse_factor > 1 ? n / options_.coarse_factor : 0;
  std::vector<SeedCandidate> coarse;  // every coarse seed, best first (kept for stage (d))
  if (nc >= kMinCoarseSize && options_.coarse_candidates > 0) {
    solver.set_coarse(nc);
    coarse.reserve(nc);
    // The coarse seeds are anchored at the rigid seed s0, so that rolling the target's start
    // point by k moves every seed tried by k: the search is then the same problem exactly
    // (the conformance suite checks that invariance).
    for (int c = 0; c < nc; ++c) {
      const int s = (s0 + static_cast<int>((static_cast<long>(c) * n + nc / 2) / nc)) % n;
      coarse.push_back(solver.solve_coarse(s, rigid.theta[s]));
    }
    std::sort(coarse.begin(), coarse.end(), by_score);
    const int spacing = (n + nc - 1) / nc;
    std::vector<int> chosen;
    for (const SeedCandidate& c : coarse) {
      if (static_cast<int>(chosen.size()) >= options_.coarse_candidates) break;
      bool near = false;
      for (int s : chosen) {
        const int d = std::abs(c.seed - s);
        near = near || std::min(d, n - d) <= spacing;
      }
      if (near) continue;
      chosen.push_back(c.seed);
      if (visited[c.seed]) continue;
      visited[c.seed] = 1;
      const DpBand band = band_around(c.gamma, 0, options_.coarse_strip_half_width);
      pool.push_back(solver.solve_seed(c.seed, c.theta, 1, &band));
    }
  }
  // (b') one full DP (+ refit) at each of a sparse, evenly spaced set of seeds (optional).
  const int m = std::min(options_.sparse_seeds, n);
  for (int k = 0; k < m; ++k) {
    const int s = (s0 + static_cast<int>(std::llround(static_cast<double>(k) * n / m))) % n;
    if (visited[s]) continue;
    visited[s] = 1;
    pool.push_back(solver.solve_seed(s, rigid.theta[s], 1));
  }
  std::sort(pool.begin(), pool.end(), by_score);
  SeedCandidate best = pool.front();

  // (c) hill-climb over seeds from the best candidates, strip DPs around the current warp
  // moved by the seed change (target index j ↦ j - δ).
  const int n_climb = std::min<int>(options_.climb_candidates, static_cast<int>(pool.size()));
  std::vector<SeedCandidate> finalists = pool;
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
    finalists.push_back(cur);
  }
  // Winner: full-grid DPs from its θ until the score stops improving (the strip may have cut
  // the path short, and the rotation rounds converge slowly; dp_registration.cpp).
  if (options_.final_rounds > 0) {
    SeedCandidate c = solver.solve_seed(best.seed, best.theta, options_.final_rounds);
    if (c.score > best.score) best = std::move(c);
  }
  if (!options_.polish_offsets.empty())
    best = solver.polish_rotation(best, options_.polish_offsets, options_.final_rounds,
                                  options_.polish_strip_half_width);
  // (d) continuous start point (docs/registration.md). Not only the winner: on a
  // near-symmetric shape the integer seeds can rank a lobe swap first, the true match having
  // lost to the fractional offset. So the distinct local optima — the finalists, and the best
  // coarse seeds of other regions, given a fine strip DP — are screened by the offset search
  // at their fixed warp (cheap, no DP), and the `offset_candidates` best of that screen are
  // refined with DPs.
  if (options_.offset_candidates > 0) {
    const int separation = std::max(options_.climb_reach, n / kOffsetSeparationDivisor);
    finalists.push_back(best);
    std::vector<SeedCandidate> screen =
        distinct_candidates(finalists, n, options_.offset_screen, separation);
    for (const SeedCandidate& c : coarse) {
      if (static_cast<int>(screen.size()) >= options_.offset_screen) break;
      bool near = false;
      for (const SeedCandidate& o : screen) {
        const int d = std::abs(c.seed - o.seed) % n;
        near = near || std::min(d, n - d) <= separation;
      }
      if (near) continue;
      const DpBand band = band_around(c.gamma, 0, options_.coarse_strip_half_width);
      screen.push_back(solver.solve_seed(c.seed, c.theta, 1, &band));
    }
    for (SeedCandidate& c : screen) {
      if (c.seed == best.seed) c = best;
      SeedCandidate line =
          solver.best_offset(c.seed + c.fraction, c.gamma, kOffsetScreenEvaluations);
      if (line.score > c.score) c = std::move(line);
    }
    double screened_best = 0.0;
    for (const SeedCandidate& c : screen) screened_best = std::max(screened_best, c.score);
    for (const SeedCandidate& c :
         distinct_candidates(screen, n, options_.offset_candidates, separation)) {
      if (c.score < screened_best - kOffsetRefineMargin) break;  // best first
      SeedCandidate r = solver.refine_offset(c, options_.offset_rounds, options_.strip_half_width);
      if (r.score > best.score) best = std::move(r);
    }
  }
  RegistrationResult result = solver.make_result(best);
  result.message = "shift_sparse_dp: " + std::to_string(solver.dp_calls()) + " DPs";
  return result;
}

RegistrationResult ShiftSparseDpRegistrar::register_constrained(const SrvfCurve& source,
                                                                const SrvfCurve& target,
                                                                const BoundaryLandmarks& landmarks,
                                                                const std::string& who) const {
  if (landmarks.empty() && landmarks.target.empty()) return register_pair(source, target);
  RegistrationResult result = register_with_boundary_landmarks(
      source, target, landmarks, kernel_, std::max(1, options_.final_rounds), who);
  result.message = "shift_sparse_dp: " + result.message;
  return result;
}

}  // namespace fdaqc
