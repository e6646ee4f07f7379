// Elastic Karcher mean of closed outlines (template/karcher_mean.h).
#include "fdaqc/template/karcher_mean.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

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

  auto round = [&](const SrvfCurve& mean, std::vector<ShootingVector>& out, Points2& average,
                   double& cost) {
    out.assign(n, {});
    template_parallel_for(n, options.threads, [&](int i, int) {
      out[i] = shoot(mean, shapes[i], registrar, options.smoothing);
    });
    // Summed in index order: the same mean for any number of threads.
    average = Points2::Zero(samples, 2);
    cost = 0.0;
    for (const ShootingVector& s : out) {
      average += s.velocity / n;
      cost += s.distance * s.distance / n;
    }
  };

  SrvfCurve mean = shapes[options.initial];
  if (options.start.rows() > 0) {
    ClosedCurve polygon;
    polygon.points = options.start;
    mean = prepare_srvf_curve(polygon, samples);
  }
  result.iterations = options.iterations_done;
  std::vector<ShootingVector> shots;
  Points2 average;
  double cost = 0.0;
  round(mean, shots, average, cost);
  double step = options.step;
  while (true) {
    const double g = norm(average);
    result.gradient_history.push_back(g);
    if (options.on_round) options.on_round(result.iterations, g, mean);
    if (g < options.tolerance) {
      result.converged = true;
      break;
    }
    if (result.iterations >= options.max_iterations) break;
    // The tangent average lies in the tangent space of the sphere at q̄ up to rounding; the
    // exponential map is followed by the closure projection (fdasrsf's karcher_mean does the same).
    SrvfCurve candidate;
    std::vector<ShootingVector> candidate_shots;
    Points2 candidate_average;
    double candidate_cost = 0.0;
    bool accepted = false;
    for (int halvings = 0; halvings < 8 && !accepted; ++halvings) {
      ClosedCurve polygon;
      polygon.points = preshape_polygon(exponential_map(mean.q, step * average));
      // Kept as sampled: re-sampling by arc length here would undo the part of the step that
      // re-parameterises the mean towards the specimens' matched parameterisations, and the
      // iteration would stall (the mean is re-sampled once, after the loop).
      candidate = srvf_curve_from_samples(polygon);
      round(candidate, candidate_shots, candidate_average, candidate_cost);
      accepted = candidate_cost <= cost * (1.0 + 1e-12);
      if (!accepted) step *= 0.5;
    }
    ++result.iterations;
    if (!accepted) {
      // Even a small step raised the cost: the mean is as good as the registrations allow.
      --result.iterations;
      result.stalled = true;
      break;
    }
    // A step that lowers the cost by less than 1e-6 of it: what is left of |v̄| is the
    // registrations' discretisation, not a direction of descent.
    const bool negligible = cost - candidate_cost < 1e-6 * cost;
    mean = std::move(candidate);
    shots = std::move(candidate_shots);
    average = std::move(candidate_average);
    cost = candidate_cost;
    if (negligible) {
      result.gradient_history.push_back(norm(average));
      result.stalled = norm(average) >= options.tolerance;
      result.converged = !result.stalled;
      break;
    }
  }
  if (result.iterations > options.iterations_done) {
    // The mean re-sampled by arc length (well-spaced samples for meshing; the same point of shape
    // space) and registered once more: the shooting vectors are those of the mean returned.
    ClosedCurve polygon{mean.preshape.points};
    mean = prepare_srvf_curve(polygon, samples);
    round(mean, shots, average, cost);
    std::vector<Points2> v;
    for (const ShootingVector& sv : shots) v.push_back(sv.velocity);
    Points2 horizontal = Points2::Zero(samples, 2);
    for (const Points2& h : horizontal_parts(mean.q, v, samples / 4)) horizontal += h / n;
    result.gradient_history.push_back(norm(horizontal));
    if (options.on_round) options.on_round(result.iterations, result.gradient_history.back(), mean);
  }
  result.mean = std::move(mean);
  result.shapes = std::move(shots);
  result.gradient_norm = result.gradient_history.back();
  result.cost = cost;
  return result;
}

}  // namespace fdaqc
