// DP registrar building blocks (SPEC §3.3–3.5).
#include "fdaqc/curve/dp_registration.h"

#include <algorithm>
#include <cmath>

#include "fdaqc/core/errors.h"

namespace fdaqc {

void check_registration_inputs(const SrvfCurve& source, const SrvfCurve& target,
                               const std::string& who) {
  if (source.size() != target.size())
    throw InputError(who + ": source and target must have the same number of samples (" +
                     std::to_string(source.size()) + " vs " + std::to_string(target.size()) +
                     "); prepare both with the same N");
  if (source.size() < 16)
    throw InputError(who + ": need at least 16 samples per curve, got " +
                     std::to_string(source.size()));
  if (static_cast<int>(source.q_complex.size()) != source.size() ||
      static_cast<int>(target.q_complex.size()) != target.size())
    throw InputError(who + ": shapes must be prepared with prepare_srvf_curve()");
  if (!source.q.allFinite() || !target.q.allFinite())
    throw InputError(who + ": SRVF has non-finite values");
}

DpPairSolver::DpPairSolver(const SrvfCurve& source, const SrvfCurve& target, const DpKernel& kernel)
    : source_((check_registration_inputs(source, target, "registrar"), source)),
      target_(target),
      kernel_(kernel),
      n_(source.size()),
      rigid_(rigid_shift_table(source, target)),
      evaluator_(source.q_complex, target.q_complex),
      gram_(static_cast<std::size_t>(n_) * n_),
      rot_x_(n_),
      rot_y_(n_) {}

void DpPairSolver::build_gram(int seed, double theta) {
  // G_kl = <z1_k, R_θ z2_{(l+seed) mod N}> = x1_k·xr_l + y1_k·yr_l, zr = e^{iθ} z2 shifted.
  const Complex rot = std::polar(1.0, theta);
  for (int l = 0; l < n_; ++l) {
    const Complex zr = rot * target_.q_complex[(l + seed) % n_];
    rot_x_[l] = static_cast<float>(zr.real());
    rot_y_[l] = static_cast<float>(zr.imag());
  }
  for (int k = 0; k < n_; ++k) {
    const float x1 = static_cast<float>(source_.q_complex[k].real());
    const float y1 = static_cast<float>(source_.q_complex[k].imag());
    float* row = gram_.data() + static_cast<std::size_t>(k) * n_;
    for (int l = 0; l < n_; ++l) row[l] = x1 * rot_x_[l] + y1 * rot_y_[l];
  }
}

SeedCandidate DpPairSolver::score_warp(int seed, const Eigen::VectorXd& gamma) const {
  SeedCandidate c;
  c.seed = seed;
  c.gamma = gamma;
  const Complex corr = evaluator_.correlation(gamma, static_cast<double>(seed) / n_);
  c.theta = best_rotation(corr);
  c.score = std::abs(corr) / n_;
  return c;
}

SeedCandidate DpPairSolver::solve_seed(int seed, double theta, int rounds, const DpBand* band) {
  seed = ((seed % n_) + n_) % n_;
  SeedCandidate best;
  double th = theta;
  for (int r = 0; r < std::max(1, rounds); ++r) {
    build_gram(seed, th);
    bool ok = kernel_.solve(gram_.data(), n_, n_, r == 0 ? band : nullptr, workspace_, path_);
    ++dp_calls_;
    if (!ok) {
      ok = kernel_.solve(gram_.data(), n_, n_, nullptr, workspace_, path_);
      ++dp_calls_;
      if (!ok) throw SolverError("DpPairSolver: no DP path on the full grid");
    }
    SeedCandidate c = score_warp(seed, path_to_gamma(path_, n_));
    const bool moved = std::abs(std::remainder(c.theta - th, 2.0 * M_PI)) > 1e-9;
    if (c.score > best.score) best = std::move(c);
    if (!moved) break;
    th = best.theta;
  }
  return best;
}

void finish_result(RegistrationResult& r) {
  r.rotation = std::remainder(r.rotation, 2.0 * M_PI);
  const double c = std::cos(r.rotation), s = std::sin(r.rotation);
  r.rotation_matrix << c, -s, s, c;
  r.distance = std::acos(std::clamp(r.inner_product, -1.0, 1.0));
}

RegistrationResult DpPairSolver::make_result(const SeedCandidate& c) const {
  RegistrationResult r;
  r.n_samples = n_;
  r.shift_samples = c.seed;
  r.shift = static_cast<double>(c.seed) / n_;
  r.rotation = c.theta;
  r.gamma = c.gamma;
  r.inner_product = c.score;
  r.status = Status::kSuccess;
  r.dp_calls = dp_calls_;
  finish_result(r);
  return r;
}

}  // namespace fdaqc
