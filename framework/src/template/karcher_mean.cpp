// Elastic Karcher mean of closed outlines (template/karcher_mean.h).
#include "fdaqc/template/karcher_mean.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include <Eigen/QR>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/pipeline/map_pair.h"

namespace fdaqc {

namespace {

Eigen::Matrix2d rotation_matrix(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

double norm(const Points2& v) { return std::sqrt(std::max(0.0, inner_product(v, v))); }

}  // namespace

void KarcherOptions::validate() const {
  if (max_iterations < 0)
    throw InputError("template.max_iterations: must be >= 0, got " +
                     std::to_string(max_iterations));
  if (!(tolerance > 0.0))
    throw InputError("template.tolerance: must be > 0, got " + std::to_string(tolerance));
  if (!(step > 0.0 && step <= 1.0))
    throw InputError("template.step: must lie in (0, 1], got " + std::to_string(step));
  if (!(noise_factor >= 0.0))
    throw InputError("Karcher mean: noise_factor must be >= 0, got " +
                     std::to_string(noise_factor));
  if (!(plateau_ratio > 0.0 && plateau_ratio <= 1.0))
    throw InputError("Karcher mean: plateau_ratio must lie in (0, 1], got " +
                     std::to_string(plateau_ratio));
}

void template_parallel_for(int count, int threads, const std::function<void(int, int)>& work) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto loop = [&](int worker) {
    for (int k = next++; k < count; k = next++) {
      try {
        work(k, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = count;  // stop taking new items
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, std::min(threads, count)); ++t) pool.emplace_back(loop, t);
  loop(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

Points2 KarcherMean::outline() const {
  Points2 p = mean.preshape.points * mean_length;
  p.rowwise() += mean_centroid.transpose();
  return p;
}

Points2 registered_srvf(const Points2& points, double rotation) {
  ClosedCurve c;
  c.points = points;
  const double length = perimeter(c);
  if (!(length > 0.0)) throw InputError("registered shape has zero length");
  const Vec2 centroid = points.colwise().mean().transpose();
  c.points = (points.rowwise() - centroid.transpose()) / length;
  return srvf(c) * rotation_matrix(rotation).transpose();
}

Points2 shooting_vector(const Points2& base, const Points2& q, double* angle) {
  const double c = std::clamp(inner_product(base, q), -1.0, 1.0);
  const double theta = std::acos(c);
  if (angle) *angle = theta;
  // θ/sin θ → 1 as θ → 0: the chord direction is then the tangent to first order.
  const double factor = theta < 1e-9 ? 1.0 : theta / std::sin(theta);
  return factor * (q - c * base);
}

Points2 exponential_map(const Points2& base, const Points2& v) {
  const double length = norm(v);
  Points2 q = length < 1e-15 ? Points2(base)
                             : Points2(std::cos(length) * base + (std::sin(length) / length) * v);
  project_to_closed(q);
  const double n = norm(q);
  if (!(n > 0.0)) throw SolverError("exponential map: the updated SRVF has zero length");
  return q / n;
}

Points2 preshape_polygon(const Points2& q) {
  ClosedCurve c = reconstruct(q);
  const double length = perimeter(c);
  const Vec2 centroid = c.points.colwise().mean().transpose();
  return (c.points.rowwise() - centroid.transpose()) / length;
}

Points2 smoothed_targets(const RegistrationResult& registration, const SrvfCurve& target,
                         int half_width) {
  if (half_width <= 0) return boundary_targets(registration, target);
  const Eigen::VectorXd u = registration.correspondence_at_samples();
  const Eigen::Index n = u.size();
  const double dn = static_cast<double>(n);
  // The periodic part d_i = U_i − i/N of the unwrapped (non-decreasing) correspondence U.
  Eigen::VectorXd d(n);
  double offset = 0.0, previous = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    while (i > 0 && u(i) + offset < previous - 0.5) offset += 1.0;
    previous = u(i) + offset;
    d(i) = previous - static_cast<double>(i) / dn;
  }
  // Triangular moving average over ±half_width samples; d is periodic (U gains 1 per turn).
  double weights = 0.0;
  for (int k = -half_width; k <= half_width; ++k) weights += half_width + 1 - std::abs(k);
  const Points2& p = target.original.points;
  const Eigen::Index m = p.rows();
  Points2 out(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    double sm = 0.0;
    for (int k = -half_width; k <= half_width; ++k)
      sm += (half_width + 1 - std::abs(k)) * d(((i + k) % n + n) % n) / weights;
    double x = sm + static_cast<double>(i) / dn;
    x = (x - std::floor(x)) * static_cast<double>(m);
    const double fl = std::floor(x);
    const double w = x - fl;
    const Eigen::Index j = static_cast<Eigen::Index>(fl) % m;
    out.row(i) = (1.0 - w) * p.row(j) + w * p.row((j + 1) % m);
  }
  return out;
}

ShootingVector shoot(const SrvfCurve& mean, const SrvfCurve& shape, const CurveRegistrar& registrar,
                     int smoothing) {
  ShootingVector s;
  s.registration = registrar.register_pair(mean, shape);
  const Points2 q =
      registered_srvf(smoothed_targets(s.registration, shape, smoothing), s.registration.rotation);
  s.velocity = shooting_vector(mean.q, q, &s.distance);
  return s;
}

Points2 karcher_gradient(const Points2& mean_q, const Points2& v, int modes) {
  const Eigen::Index n = mean_q.rows();
  const Eigen::MatrixXd orbit = orbit_directions(mean_q, modes);
  // Normals of the closed-curve manifold at q̄: of the sphere, q̄ itself; of the closure
  // constraint ∫ |q| q dt = 0, its derivative's rows |q| e_j + (q_j / |q|) q (docs/method.md
  // §3.6). A step with a normal component is undone by the closure projection that follows it.
  Eigen::MatrixXd w(2 * n, orbit.cols() + 3);
  w.leftCols(orbit.cols()) = orbit;
  for (int j = 0; j < 2; ++j)
    for (Eigen::Index i = 0; i < n; ++i) {
      const double len = mean_q.row(i).norm();
      const double r = len > 1e-300 ? mean_q(i, j) / len : 0.0;
      w(i, orbit.cols() + j) = (j == 0 ? len : 0.0) + r * mean_q(i, 0);
      w(n + i, orbit.cols() + j) = (j == 1 ? len : 0.0) + r * mean_q(i, 1);
    }
  w.col(orbit.cols() + 2).head(n) = mean_q.col(0);
  w.col(orbit.cols() + 2).tail(n) = mean_q.col(1);
  Eigen::VectorXd flat(2 * n);
  flat.head(n) = v.col(0);
  flat.tail(n) = v.col(1);
  // Least squares on an orthonormal basis of the span (the columns are not orthogonal and the
  // closure normals may be nearly dependent on the orbit directions for symmetric shapes).
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(w);
  flat -= w * qr.solve(flat);
  Points2 g(n, 2);
  g.col(0) = flat.head(n);
  g.col(1) = flat.tail(n);
  return g;
}

KarcherMean karcher_mean(const std::vector<SrvfCurve>& shapes, const CurveRegistrar& registrar,
                         const KarcherOptions& options) {
  options.validate();
  const int n = static_cast<int>(shapes.size());
  if (n == 0) throw InputError("Karcher mean: no shapes");
  const int samples = shapes[0].size();
  for (int i = 0; i < n; ++i)
    if (shapes[i].size() != samples)
      throw InputError("Karcher mean: shape " + std::to_string(i) + " has " +
                       std::to_string(shapes[i].size()) + " samples, shape 0 has " +
                       std::to_string(samples));
  if (options.initial < 0 || options.initial >= n)
    throw InputError("template.initial: index " + std::to_string(options.initial) +
                     " outside the collection of " + std::to_string(n));

  KarcherMean result;
  for (const SrvfCurve& s : shapes) {
    result.mean_length += s.length / n;
    result.mean_centroid += s.centroid / n;
  }

  // One registration round at `mean`: the shooting vectors, the horizontal part of their
  // average (the gradient of the Karcher cost in the quotient space, see karcher_mean.h), the
  // norm of the vertical part removed and the cost.
  struct Round {
    std::vector<ShootingVector> shots;
    Points2 gradient;
    double vertical = 0.0;
    double cost = 0.0;
  };
  auto round = [&](const SrvfCurve& mean, const std::vector<SrvfCurve>& targets) {
    Round r;
    r.shots.assign(n, {});
    template_parallel_for(n, options.threads, [&](int i, int) {
      r.shots[i] = shoot(mean, targets[i], registrar, options.smoothing);
    });
    // Summed in index order: the same mean for any number of threads.
    Points2 average = Points2::Zero(samples, 2);
    for (const ShootingVector& s : r.shots) {
      average += s.velocity / n;
      r.cost += s.distance * s.distance / n;
    }
    r.gradient = karcher_gradient(mean.q, average, samples / 4);
    r.vertical = norm(average - r.gradient);
    return r;
  };
  // The gradient at the same mean with every shape sampled half a sample later from its own
  // outline (the same curves, other samples): exact registrations would give the same gradient;
  // the difference is what registering the shapes on a sample grid adds to it. Two independent
  // errors of norm η differ by about √2 η. One registration round.
  std::vector<SrvfCurve> resampled;
  auto noise_at = [&](const SrvfCurve& mean, const Round& r) {
    if (resampled.empty())
      for (const SrvfCurve& s : shapes) resampled.push_back(srvf_curve_at_offset(s, 0.5 / samples));
    const Round other = round(mean, resampled);
    return norm(r.gradient - other.gradient) / std::sqrt(2.0);
  };
  double previous_gradient = options.previous_gradient;
  auto report = [&](const SrvfCurve& mean, const Points2& source, const Round& r, double step) {
    const KarcherIterate iterate{mean, source, r.shots};
    KarcherRound k;
    k.previous_gradient_norm = previous_gradient;
    const double g = norm(r.gradient);
    // A gradient that no longer falls (plateau_ratio) may be the registrations' noise: measured
    // at this mean, and the iteration ends if the gradient is within noise_factor of it.
    if (options.noise_factor > 0.0 && g >= options.tolerance &&
        g > options.plateau_ratio * previous_gradient)
      k.noise_floor = noise_at(mean, r);
    previous_gradient = g;
    if (options.companion) k.companion_change = options.companion(iterate);
    k.iterations = result.iterations;
    k.gradient_norm = norm(r.gradient);
    k.vertical_norm = r.vertical;
    k.cost = r.cost;
    k.step = step;
    result.rounds.push_back(k);
    result.gradient_history.push_back(k.gradient_norm);
    if (options.on_round) options.on_round(k, iterate);
    return k;
  };

  SrvfCurve mean = shapes[options.initial];
  Points2 source(0, 2);
  if (options.start.rows() > 0) {
    source = options.start;
    mean = prepare_srvf_curve(ClosedCurve{source}, samples);
  }
  result.iterations = options.iterations_done;
  Round current = round(mean, shapes);
  double step = options.step;
  // A resumed run's first round repeats the last one recorded, with the step that led to it.
  KarcherRound last = report(mean, source, current, options.iterations_done > 0 ? step : 0.0);
  auto companion_done = [&] {
    return !options.companion || last.companion_change < options.companion_tolerance;
  };
  while (true) {
    if (norm(current.gradient) < options.tolerance && companion_done()) {
      result.converged = true;
      break;
    }
    if (last.noise_floor >= 0.0 &&
        norm(current.gradient) <= options.noise_factor * last.noise_floor && companion_done()) {
      result.at_noise_floor = true;
      break;
    }
    if (result.iterations >= options.max_iterations) break;
    // The step along the horizontal gradient by the exponential map, the closure projection
    // (as fdasrsf's karcher_mean) and arc-length re-sampling: the gradient has no component
    // along the orbit of q̄, so re-sampling (a re-parameterisation) loses nothing of the step.
    // The full step (ε = 1) is the Karcher mean's standard fixed-point update; it is halved only
    // if the cost rises (at most `max_halvings` times, one registration round each).
    bool accepted = false;
    for (int halvings = 0; halvings <= options.max_halvings && !accepted; ++halvings) {
      Points2 polygon = preshape_polygon(exponential_map(mean.q, step * current.gradient));
      SrvfCurve candidate = prepare_srvf_curve(ClosedCurve{polygon}, samples);
      Round next = round(candidate, shapes);
      accepted = next.cost <= current.cost * (1.0 + 1e-12);
      if (accepted) {
        ++result.iterations;
        mean = std::move(candidate);
        source = std::move(polygon);
        current = std::move(next);
        last = report(mean, source, current, step);
      } else {
        step *= 0.5;
      }
    }
    if (!accepted) {
      // Even the smallest step raised the cost: the mean is as good as the registrations allow.
      result.stalled = true;
      break;
    }
  }
  // The noise floor at the mean returned (measured now if its round did not).
  result.noise_floor = last.noise_floor;
  if (std::isnan(result.noise_floor) && options.noise_factor > 0.0)
    result.noise_floor = noise_at(mean, current);
  result.mean = std::move(mean);
  result.shapes = std::move(current.shots);
  result.gradient_norm = norm(current.gradient);
  result.vertical_norm = current.vertical;
  result.cost = current.cost;
  return result;
}

}  // namespace fdaqc
