// full_dp registrar (docs/method.md §3.5.1).
#include "plugins/registrars/full_dp.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include "fdaqc/curve/boundary_landmarks.h"
#include "fdaqc/curve/dp_registration.h"

namespace fdaqc {

namespace {
// Half-width (samples) of the strip of the first DP after a start-offset step: the offset moves
// by at most a sample, so the warp stays near the previous one.
constexpr int kOffsetStripHalfWidth = 10;
// Candidates are distinct when their seeds are more than N/32 samples apart.
constexpr int kOffsetSeparationDivisor = 32;
}  // namespace

FullDpRegistrar::FullDpRegistrar(const Options& options)
    : options_(options), kernel_(options.max_step) {}

RegistrationResult FullDpRegistrar::register_pair(const SrvfCurve& source,
                                                  const SrvfCurve& target) const {
  check_registration_inputs(source, target, "full_dp");
  DpPairSolver solver(source, target, kernel_);
  const int n = solver.size();
  // Every seed: `seed_rounds` DP + rotation-refit rounds from the rigid θ_s, ranked by the
  // exact refitted score. One round is not enough to rank seeds: on MPEG-7 at N = 200 the seed
  // that wins after convergence was up to 90th after one round (rigid θ_s can be far from the
  // elastic optimum), 16th after three (docs/benchmarks.md).
  std::vector<SeedCandidate> cands(n);
  for (int s = 0; s < n; ++s)
    cands[s] = solver.solve_seed(s, solver.rigid().theta[s], options_.seed_rounds);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const int k = std::min(options_.top_k, n);
  std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
    return cands[a].score > cands[b].score || (cands[a].score == cands[b].score && a < b);
  });
  SeedCandidate best = cands[order[0]];
  std::vector<SeedCandidate> converged(k);
  for (int r = 0; r < k; ++r) converged[r] = cands[order[r]];
  // The top-k seeds: rounds continue from their refitted θ until the score stops improving
  // (coordinate ascent to its fixed point, docs/method.md §3.4), at most `rounds` more DPs.
  if (options_.rounds > 0) {
    for (int r = 0; r < k; ++r) {
      const SeedCandidate& c0 = cands[order[r]];
      SeedCandidate c = solver.solve_seed(c0.seed, c0.theta, options_.rounds);
      if (c.score > converged[r].score) converged[r] = c;
      if (c.score > best.score) best = std::move(c);
    }
  }
  if (!options_.polish_offsets.empty())
    best = solver.polish_rotation(best, options_.polish_offsets, options_.rounds);
  // Continuous start point of the best distinct seeds (docs/registration.md).
  // Every seed has a converged candidate, so the screen (the offset search at the fixed warp,
  // no DP) runs over the best seed of each region; the best `offset_candidates` of it are
  // refined with DPs. On a near-symmetric shape the true match can rank below the lobe swaps
  // until its fractional offset is found.
  if (options_.offset_candidates > 0) {
    const int separation = std::max(2, n / kOffsetSeparationDivisor);
    for (int s = 0; s < n; ++s)
      if (cands[s].score > 0.0 &&
          std::find(order.begin(), order.begin() + k, s) == order.begin() + k)
        converged.push_back(cands[s]);
    converged.push_back(best);
    std::vector<SeedCandidate> screen =
        distinct_candidates(converged, n, options_.offset_screen, separation);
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
      SeedCandidate r = solver.refine_offset(c, options_.offset_rounds, kOffsetStripHalfWidth);
      if (r.score > best.score) best = std::move(r);
    }
  }
  RegistrationResult result = solver.make_result(best);
  result.message = "full_dp: " + std::to_string(n) + " seeds, top " + std::to_string(k) +
                   " converged, " + std::to_string(solver.dp_calls()) + " DPs";
  return result;
}

RegistrationResult FullDpRegistrar::register_constrained(const SrvfCurve& source,
                                                         const SrvfCurve& target,
                                                         const BoundaryLandmarks& landmarks,
                                                         const std::string& who) const {
  if (landmarks.empty() && landmarks.target.empty()) return register_pair(source, target);
  RegistrationResult result = register_with_boundary_landmarks(source, target, landmarks, kernel_,
                                                               std::max(1, options_.rounds), who);
  result.message = "full_dp: " + result.message;
  return result;
}

}  // namespace fdaqc
