// DP registrar building blocks (docs/method.md §3.3–3.5).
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
      rot_x_(n_),
      rot_y_(n_),
      src_x_(n_),
      src_y_(n_) {
  for (int k = 0; k < n_; ++k) {
    src_x_[k] = static_cast<float>(source.q_complex[k].real());
    src_y_[k] = static_cast<float>(source.q_complex[k].imag());
  }
}

void DpPairSolver::build_gram(int seed, double theta, const DpBand* band) {
  // G_kl = <z1_k, R_θ z2_{(l+seed) mod N}> = x1_k·xr_l + y1_k·yr_l, zr = e^{iθ} z2 shifted,
  // written straight into the kernel's padded layout. For a strip DP only the entries a path
  // in the strip can use are refreshed (DpKernel::band_gram_columns), so the cost follows the
  // strip width, not N².
  kernel_.prepare(n_, workspace_);
  const Complex rot = std::polar(1.0, theta);
  for (int l = 0; l < n_; ++l) {
    const Complex zr = rot * target_.q_complex[(l + seed) % n_];
    rot_x_[l] = static_cast<float>(zr.real());
    rot_y_[l] = static_cast<float>(zr.imag());
  }
  for (int k = 0; k < n_; ++k) {
    const float x1 = src_x_[k], y1 = src_y_[k];
    int first = 0, last = n_;
    if (band) kernel_.band_gram_columns(*band, n_, k, first, last);
    float* __restrict row = workspace_.gram_row(k);
    for (int l = first; l < last; ++l) row[l] = x1 * rot_x_[l] + y1 * rot_y_[l];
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

SeedCandidate DpPairSolver::solve_seed(int seed, double theta, int rounds, const DpBand* band,
                                       bool band_every_round) {
  seed = ((seed % n_) + n_) % n_;
  SeedCandidate best;
  // Rotation rounds: θ ↦ T(θ) = -arg C(γ_DP(θ)) (the closed-form refit of the DP path at θ)
  // is coordinate ascent, and on MPEG-7 it converges slowly (each round moves θ by a fraction
  // of the remaining distance; ~7 rounds per seed on average). The next θ is therefore the
  // secant step on the fixed-point residual f(θ) = T(θ) - θ (Aitken extrapolation) when the
  // last two residuals point the same way and shrink, else the plain refit θ. Every DP path
  // is scored exactly with its own refit θ and the best is kept, so the extrapolation can
  // only add candidates, never lose one.
  double th = theta, prev_f = 0.0;
  for (int r = 0; r < std::max(1, rounds); ++r) {
    const DpBand* b = r == 0 || band_every_round ? band : nullptr;
    build_gram(seed, th, b);
    bool ok = kernel_.solve_prepared(n_, b, workspace_, path_);
    ++dp_calls_;
    if (!ok) {
      if (!b) throw SolverError("DpPairSolver: no DP path on the full grid");
      build_gram(seed, th, nullptr);
      ok = kernel_.solve_prepared(n_, nullptr, workspace_, path_);
      ++dp_calls_;
      if (!ok) throw SolverError("DpPairSolver: no DP path on the full grid");
    }
    SeedCandidate c = score_warp(seed, path_to_gamma(path_, n_));
    const double f = std::remainder(c.theta - th, 2.0 * M_PI);
    const bool improved = c.score > best.score + kRoundTolerance;
    if (c.score > best.score) best = std::move(c);
    // Stop when θ is a fixed point or the round gained nothing.
    if (std::abs(f) <= 1e-9 || !improved) break;
    double next = th + f;
    if (r > 0 && f * prev_f > 0.0 && std::abs(f) < std::abs(prev_f)) {
      const double ratio = f / prev_f;  // in (0,1): linear convergence rate of the plain step
      next = th + std::min(f / (1.0 - ratio), kMaxExtrapolation * f);
    }
    prev_f = f;
    th = next;
  }
  return best;
}

SeedCandidate DpPairSolver::polish_rotation(const SeedCandidate& c,
                                            const std::vector<double>& offsets, int rounds,
                                            int half_width) {
  SeedCandidate best = c;
  const DpBand band = half_width > 0 ? band_around(c.gamma, 0, half_width) : DpBand{};
  for (double d : offsets) {
    SeedCandidate t = solve_seed(c.seed, c.theta + d, 1, half_width > 0 ? &band : nullptr);
    if (t.score > best.score) best = std::move(t);
  }
  if (best.score > c.score && rounds > 0) {
    SeedCandidate t = solve_seed(best.seed, best.theta, rounds);
    if (t.score > best.score) best = std::move(t);
  }
  return best;
}

void DpPairSolver::set_coarse(int coarse_n) {
  if (coarse_n < 2 || coarse_n > n_)
    throw InputError("DpPairSolver::set_coarse: coarse size must be in [2, N = " +
                     std::to_string(n_) + "], got " + std::to_string(coarse_n));
  nc_ = coarse_n;
  block_start_.resize(nc_ + 1);
  for (int c = 0; c <= nc_; ++c)
    block_start_[c] = static_cast<int>((static_cast<long>(c) * n_ + nc_ - 1) / nc_);
  src_c_.assign(nc_, Complex(0.0));
  tgt_c_.assign(nc_, Complex(0.0));
  tgt_c_cum_.assign(nc_ + 1, Complex(0.0));
  src_cx_.resize(nc_);
  src_cy_.resize(nc_);
  rot_cx_.resize(nc_);
  rot_cy_.resize(nc_);
  // L2 projection onto coarse cells: the mean of the fine cells in each block.
  for (int c = 0; c < nc_; ++c) {
    Complex sum = 0.0;
    for (int k = block_start_[c]; k < block_start_[c + 1]; ++k) sum += source_.q_complex[k];
    src_c_[c] = sum / static_cast<double>(block_start_[c + 1] - block_start_[c]);
    src_cx_[c] = static_cast<float>(src_c_[c].real());
    src_cy_[c] = static_cast<float>(src_c_[c].imag());
  }
  kernel_.prepare(nc_, workspace_c_);
}

SeedCandidate DpPairSolver::solve_coarse(int seed, double theta) {
  if (nc_ == 0) throw InputError("DpPairSolver::solve_coarse: call set_coarse() first");
  seed = ((seed % n_) + n_) % n_;
  // Coarse target of the rolled curve, rotated; its running integral for the refit.
  const Complex rot = std::polar(1.0, theta);
  for (int c = 0; c < nc_; ++c) {
    Complex sum = 0.0;
    for (int k = block_start_[c]; k < block_start_[c + 1]; ++k)
      sum += target_.q_complex[(k + seed) % n_];
    tgt_c_[c] = sum / static_cast<double>(block_start_[c + 1] - block_start_[c]);
    tgt_c_cum_[c + 1] = tgt_c_cum_[c] + tgt_c_[c];
    const Complex zr = rot * tgt_c_[c];
    rot_cx_[c] = static_cast<float>(zr.real());
    rot_cy_[c] = static_cast<float>(zr.imag());
  }
  kernel_.prepare(nc_, workspace_c_);
  for (int k = 0; k < nc_; ++k) {
    float* __restrict row = workspace_c_.gram_row(k);
    const float x1 = src_cx_[k], y1 = src_cy_[k];
    for (int l = 0; l < nc_; ++l) row[l] = x1 * rot_cx_[l] + y1 * rot_cy_[l];
  }
  if (!kernel_.solve_prepared(nc_, nullptr, workspace_c_, path_c_))
    throw SolverError("DpPairSolver: no DP path on the coarse grid");
  ++dp_calls_;
  // Refit: C = Σ_k conj(z1_k) ΔU_k / sqrt(δ_k) along the path (warp.h), U the running
  // integral of the coarse target; segment (a,b) gives each of its a source cells δ = b/a.
  Complex corr = 0.0;
  auto running = [&](double x) {
    const int cell = std::min(static_cast<int>(x), nc_ - 1);
    return tgt_c_cum_[cell] + (x - cell) * tgt_c_[cell];
  };
  for (std::size_t m = 0; m + 1 < path_c_.i.size(); ++m) {
    const int i0 = path_c_.i[m], a = path_c_.i[m + 1] - i0;
    const int j0 = path_c_.j[m], b = path_c_.j[m + 1] - j0;
    const double slope = static_cast<double>(b) / a, inv_sqrt = 1.0 / std::sqrt(slope);
    for (int k = 0; k < a; ++k) {
      const Complex du = running(j0 + slope * (k + 1)) - running(j0 + slope * k);
      corr += std::conj(src_c_[i0 + k]) * du * inv_sqrt;
    }
  }
  SeedCandidate c;
  c.seed = seed;
  c.theta = best_rotation(corr);  // corr is taken with the unrotated target cells
  c.score = std::abs(corr) / nc_;
  // Coarse warp γc(K/Nc) interpolated at the fine samples t = i/N.
  const Eigen::VectorXd gc = path_to_gamma(path_c_, nc_);
  c.gamma.resize(n_ + 1);
  for (int i = 0; i <= n_; ++i) {
    const double pos = static_cast<double>(i) * nc_ / n_;
    const int k = std::min(static_cast<int>(pos), nc_ - 1);
    c.gamma[i] = gc[k] + (pos - k) * (gc[k + 1] - gc[k]);
  }
  c.gamma[0] = 0.0;
  c.gamma[n_] = 1.0;
  return c;
}

void finish_result(RegistrationResult& r) {
  r.rotation = std::remainder(r.rotation, 2.0 * M_PI);
  const double c = std::cos(r.rotation), s = std::sin(r.rotation);
  r.rotation_matrix << c, -s, s, c;
  r.distance = std::acos(std::clamp(r.inner_product, -1.0, 1.0));
}

SeedCandidate DpPairSolver::score_at_offset(double offset, const Eigen::VectorXd& gamma) {
  if (!target_outline_) {
    const ClosedCurve& outline = target_.outline.size() >= 3 ? target_.outline : target_.original;
    target_outline_.emplace(outline);
  }
  // SRVF cells of the re-sampled target pre-shape (srvf_curve_from_samples() without the FFT):
  // z_i = N·Δp_i/sqrt(N|Δp_i|) of the polygon scaled to unit length.
  const ClosedCurve p = target_outline_->sample(n_, offset / n_);
  std::vector<Complex> z(n_);
  double length = 0.0;
  for (int i = 0; i < n_; ++i) {
    const Vec2 d = (p.points.row((i + 1) % n_) - p.points.row(i)).transpose();
    length += d.norm();
    const double speed = n_ * d.norm();
    z[i] = speed > 0.0 ? Complex(n_ * d.x(), n_ * d.y()) / std::sqrt(speed) : Complex(0.0);
  }
  const double scale = 1.0 / std::sqrt(length);
  for (Complex& v : z) v *= scale;
  const WarpEvaluator eval(source_.q_complex, z);
  const Complex corr = eval.correlation(gamma, 0.0);
  SeedCandidate c;
  const double fl = std::floor(offset);
  c.seed = ((static_cast<int>(fl) % n_) + n_) % n_;
  c.fraction = offset - fl;
  c.gamma = gamma;
  c.theta = best_rotation(corr);
  c.score = std::abs(corr) / n_;
  return c;
}

SeedCandidate DpPairSolver::best_offset(double centre, const Eigen::VectorXd& gamma,
                                        int evaluations) {
  // F is smooth in the offset between the kinks where a re-sampled point crosses an outline
  // vertex (tiny on dense outlines), and the bracket ±1 sample holds the continuous optimum
  // next to an integer seed.
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = centre - 1.0, hi = centre + 1.0;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  SeedCandidate c1 = score_at_offset(x1, gamma), c2 = score_at_offset(x2, gamma);
  for (int e = 2; e < evaluations; ++e) {
    if (c1.score >= c2.score) {
      hi = x2;
      x2 = x1;
      c2 = std::move(c1);
      x1 = hi - kInvPhi * (hi - lo);
      c1 = score_at_offset(x1, gamma);
    } else {
      lo = x1;
      x1 = x2;
      c1 = std::move(c2);
      x2 = lo + kInvPhi * (hi - lo);
      c2 = score_at_offset(x2, gamma);
    }
  }
  return c1.score >= c2.score ? c1 : c2;
}

SeedCandidate DpPairSolver::refine_offset(const SeedCandidate& c, int rounds, int strip_half_width,
                                          int iterations) {
  SeedCandidate best = c;
  for (int it = 0; it < iterations; ++it) {
    // (1) Offset at the fixed warp; the candidate's own offset competes, so it cannot lose.
    SeedCandidate line = best_offset(best.seed + best.fraction, best.gamma);
    const double before = best.score;
    if (line.score > best.score) best = std::move(line);
    // (2) DP + rotation rounds against the target re-sampled at that offset.
    const double offset = best.seed + best.fraction;
    const SrvfCurve shifted = srvf_curve_at_offset(target_, offset / n_);
    DpPairSolver sub(source_, shifted, kernel_);
    const DpBand band = band_around(best.gamma, 0, strip_half_width);
    SeedCandidate d = sub.solve_seed(0, best.theta, rounds, &band, true);
    dp_calls_ += sub.dp_calls();
    if (d.score > best.score) {
      d.seed = best.seed;
      d.fraction = best.fraction;
      best = std::move(d);
    }
    if (!(best.score > before + kRoundTolerance)) break;
  }
  return best;
}

std::vector<SeedCandidate> distinct_candidates(std::vector<SeedCandidate> candidates, int n,
                                               int count, int min_separation) {
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const SeedCandidate& a, const SeedCandidate& b) { return a.score > b.score; });
  std::vector<SeedCandidate> out;
  for (SeedCandidate& c : candidates) {
    if (static_cast<int>(out.size()) >= count) break;
    if (!c.valid()) continue;
    bool near = false;
    for (const SeedCandidate& o : out) {
      const int d = std::abs(c.seed - o.seed) % n;
      near = near || std::min(d, n - d) <= min_separation;
    }
    if (!near) out.push_back(std::move(c));
  }
  return out;
}

RegistrationResult DpPairSolver::make_result(const SeedCandidate& c) const {
  RegistrationResult r;
  r.n_samples = n_;
  double shift = (c.seed + c.fraction) / n_;
  shift -= std::floor(shift);
  if (shift >= 1.0) shift = 0.0;
  r.shift = shift;
  r.shift_samples = static_cast<int>(std::lround(shift * n_)) % n_;
  r.rotation = c.theta;
  r.gamma = c.gamma;
  r.inner_product = c.score;
  r.status = Status::kSuccess;
  r.dp_calls = dp_calls_;
  finish_result(r);
  return r;
}

}  // namespace fdaqc
