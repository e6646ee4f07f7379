// Boundary landmarks as registration constraints (fdaqc/curve/boundary_landmarks.h).
#include "fdaqc/curve/boundary_landmarks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/dp_registration.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/curve/warp.h"

namespace fdaqc {

double arc_parameter_of_point(const ClosedCurve& outline, const Vec2& p, double tolerance,
                              const std::string& what) {
  const Eigen::Index m = outline.size();
  if (m < 2) throw InputError(what + ": the outline has fewer than 2 points");
  if (!p.allFinite()) throw InputError(what + ": the landmark has non-finite coordinates");
  double best = std::numeric_limits<double>::infinity(), best_len = 0.0, run = 0.0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const Vec2 a = outline.points.row(k).transpose();
    const Vec2 b = outline.points.row((k + 1) % m).transpose();
    const Vec2 d = b - a;
    const double len = d.norm();
    const double f = len > 0.0 ? std::clamp((p - a).dot(d) / (len * len), 0.0, 1.0) : 0.0;
    const double dist = (a + f * d - p).norm();
    if (dist < best) {
      best = dist;
      best_len = run + f * len;
    }
    run += len;
  }
  if (!(run > 0.0)) throw InputError(what + ": the outline has zero length");
  if (best > tolerance) {
    std::ostringstream msg;
    msg << what << ": the landmark (" << p.x() << ", " << p.y() << ") is " << best
        << " from the outline, more than the tolerance " << tolerance;
    throw InputError(msg.str());
  }
  const double t = best_len / run;
  return t >= 1.0 ? 0.0 : t;
}

RegistrationResult register_with_boundary_landmarks(const SrvfCurve& source,
                                                    const SrvfCurve& target,
                                                    const BoundaryLandmarks& landmarks,
                                                    const DpKernel& kernel, int rounds,
                                                    const std::string& who) {
  check_registration_inputs(source, target, who);
  const int n = source.size();
  const std::size_t count = landmarks.source.size();
  if (count == 0) throw InputError(who + ": no boundary landmarks given");
  if (landmarks.target.size() != count)
    throw InputError(who + ": " + std::to_string(count) + " source but " +
                     std::to_string(landmarks.target.size()) + " target boundary landmarks");
  // Source sample of each landmark (sample i sits at arc parameter i/N of the source outline).
  std::vector<int> sample(count);
  std::vector<double> tgt(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double a = landmarks.source[k], b = landmarks.target[k];
    if (!std::isfinite(a) || !std::isfinite(b))
      throw InputError(who + ": boundary landmark " + std::to_string(k + 1) +
                       " has a non-finite arc parameter");
    sample[k] = static_cast<int>(std::lround((a - std::floor(a)) * n)) % n;
    tgt[k] = b - std::floor(b);
  }
  // Order along the source from the first landmark; the target must follow the same order.
  const int i0 = sample[0];
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), 0);
  auto local = [&](std::size_t k) { return ((sample[k] - i0) % n + n) % n; };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return local(x) < local(y); });
  std::vector<int> p(count + 1);     // constraint rows of the rolled source, p[count] = N
  std::vector<double> b(count + 1);  // target arc parameters, unwrapped, b[count] = b[0] + 1
  for (std::size_t k = 0; k < count; ++k) {
    p[k] = local(order[k]);
    double t = tgt[order[k]];
    if (k > 0) {
      while (t <= b[k - 1]) t += 1.0;
      if (k > 0 && p[k] == p[k - 1])
        throw InputError(who + ": boundary landmarks " + std::to_string(order[k - 1] + 1) +
                         " and " + std::to_string(order[k] + 1) +
                         " fall on the same source sample at N = " + std::to_string(n) +
                         "; use more dataset.n_samples");
    }
    b[k] = t;
  }
  p[count] = n;
  b[count] = b[0] + 1.0;
  if (b[count - 1] >= b[count])
    throw InputError(who +
                     ": the boundary landmarks are not in the same order along the two "
                     "outlines (or two target landmarks coincide)");
  // Target samples: segment k has p[k+1] - p[k] samples equally spaced in arc length from
  // b[k] to b[k+1], so target sample p[k] is target landmark k.
  const ClosedCurve& outline = target.outline.size() >= 3 ? target.outline : target.original;
  const ArcLengthSampler sampler(outline);
  std::vector<double> phi(n + 1);  // arc parameter of target sample j (unwrapped), phi[N]
  ClosedCurve samples;
  samples.points.resize(n, 2);
  for (std::size_t k = 0; k < count; ++k)
    for (int j = p[k]; j < p[k + 1]; ++j) {
      phi[j] = b[k] + (b[k + 1] - b[k]) * (j - p[k]) / static_cast<double>(p[k + 1] - p[k]);
      samples.points.row(j) = sampler.sample(3, phi[j]).points.row(0);
    }
  phi[n] = b[count];
  const SrvfCurve tz = srvf_curve_from_samples(samples);
  if (tz.original.points.row(0) != samples.points.row(0) ||
      tz.original.points.row(1) != samples.points.row(1))
    throw InputError(who + ": the target outline is not counter-clockwise");  // cannot happen
  // Rolled source cells: row l of the DP is source sample (l + i0) mod N.
  std::vector<Complex> z1(n);
  for (int l = 0; l < n; ++l) z1[l] = source.q_complex[(l + i0) % n];
  const WarpEvaluator eval(z1, tz.q_complex);
  // Rotation rounds: segment-wise DPs at θ, then the closed-form refit over the whole path.
  Eigen::VectorXd gamma = Eigen::VectorXd::LinSpaced(n + 1, 0.0, 1.0);
  Complex corr = eval.correlation(gamma, 0.0);
  double theta = best_rotation(corr), score = std::abs(corr) / n;
  Eigen::VectorXd best_gamma = gamma;
  double best_theta = theta, best_score = score;
  std::vector<float> gram(static_cast<std::size_t>(n) * n);
  DpWorkspace ws;
  DpPath seg;
  int dp_calls = 0;
  for (int r = 0; r < std::max(1, rounds); ++r) {
    const Complex rot = std::polar(1.0, theta);
    for (int k = 0; k < n; ++k)
      for (int l = 0; l < n; ++l) {
        const Complex zr = rot * tz.q_complex[l];
        gram[static_cast<std::size_t>(k) * n + l] =
            static_cast<float>(z1[k].real() * zr.real() + z1[k].imag() * zr.imag());
      }
    DpPath path;
    path.i = {0};
    path.j = {0};
    for (std::size_t k = 0; k < count; ++k) {
      const int len = p[k + 1] - p[k];
      if (len >= 2) {
        const float* block = gram.data() + static_cast<std::size_t>(p[k]) * n + p[k];
        if (!kernel.solve(block, len, n, nullptr, ws, seg))
          throw SolverError(who + ": no DP path in a boundary-landmark segment");
        ++dp_calls;
        for (std::size_t v = 1; v < seg.i.size(); ++v) {
          path.i.push_back(p[k] + seg.i[v]);
          path.j.push_back(p[k] + seg.j[v]);
        }
      } else {
        path.i.push_back(p[k + 1]);
        path.j.push_back(p[k + 1]);
      }
    }
    gamma = path_to_gamma(path, n);
    corr = eval.correlation(gamma, 0.0);
    const double s = std::abs(corr) / n;
    const double next = best_rotation(corr);
    const bool improved = s > best_score + DpPairSolver::kRoundTolerance;
    if (s > best_score) {
      best_score = s;
      best_gamma = gamma;
      best_theta = next;
    }
    if (!improved && r > 0) break;
    if (std::abs(std::remainder(next - theta, 2.0 * M_PI)) <= 1e-9 && r > 0) break;
    theta = next;
  }
  // Back to the source grid: U_l = φ(N γ(l/N)) is the target arc parameter of rolled row l.
  auto phi_at = [&](double x) {
    const int j = std::clamp(static_cast<int>(std::floor(x)), 0, n - 1);
    return phi[j] + (x - j) * (phi[j + 1] - phi[j]);
  };
  Eigen::VectorXd u(n + 1);
  for (int i = 0; i <= n; ++i) {
    const int l = i >= i0 ? i - i0 : i - i0 + n;
    double v = phi_at(n * best_gamma[l]);
    if (i < i0) v -= 1.0;
    if (i == n) v = phi_at(n * best_gamma[n - i0]);
    u[i] = v;
  }
  RegistrationResult result;
  result.n_samples = n;
  double shift = u[0] - std::floor(u[0]);
  if (shift >= 1.0) shift = 0.0;
  result.shift = shift;
  result.shift_samples = static_cast<int>(std::lround(shift * n)) % n;
  result.gamma.resize(n + 1);
  for (int i = 0; i <= n; ++i) result.gamma[i] = std::clamp(u[i] - u[0], 0.0, 1.0);
  result.gamma[0] = 0.0;
  result.gamma[n] = 1.0;
  for (int i = 1; i <= n; ++i) result.gamma[i] = std::max(result.gamma[i], result.gamma[i - 1]);
  result.rotation = best_theta;
  result.inner_product = best_score;
  result.dp_calls = dp_calls;
  result.status = Status::kSuccess;
  result.message = who + ": " + std::to_string(count) + " boundary landmark(s), " +
                   std::to_string(dp_calls) + " segment DPs";
  finish_result(result);
  return result;
}

}  // namespace fdaqc
