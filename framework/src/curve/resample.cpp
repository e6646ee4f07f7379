// Arc-length resampling of closed polygons (docs/method.md §1).
#include "fdaqc/curve/resample.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "fdaqc/core/errors.h"

namespace fdaqc {

namespace {

// Cumulative edge lengths: cum[k] = length from p_0 to p_k along the polygon, cum[N] = perimeter.
Eigen::VectorXd cumulative_lengths(const ClosedCurve& curve) {
  const Eigen::Index n = curve.size();
  Eigen::VectorXd cum(n + 1);
  cum[0] = 0.0;
  for (Eigen::Index k = 0; k < n; ++k)
    cum[k + 1] = cum[k] + (curve.points.row((k + 1) % n) - curve.points.row(k)).norm();
  return cum;
}

// Point at absolute arc length `s` ∈ [0, total] given cumulative lengths; `hint` is the segment
// to start the search from (monotone queries make the whole resampling O(N + n)).
Vec2 point_at_length(const ClosedCurve& curve, const Eigen::VectorXd& cum, double s,
                     Eigen::Index& hint) {
  const Eigen::Index n = curve.size();
  if (hint < 0 || hint >= n || cum[hint] > s) hint = 0;
  while (hint + 1 < n && cum[hint + 1] <= s) ++hint;
  const double len = cum[hint + 1] - cum[hint];
  const double f = len > 0.0 ? std::clamp((s - cum[hint]) / len, 0.0, 1.0) : 0.0;
  const Vec2 a = curve.points.row(hint).transpose();
  const Vec2 b = curve.points.row((hint + 1) % n).transpose();
  return a + f * (b - a);
}

}  // namespace

ClosedCurve resample_arc_length(const ClosedCurve& curve, int n) {
  if (n < 3) throw InputError("resample_arc_length: need n >= 3 samples, got " + std::to_string(n));
  if (curve.size() < 2)
    throw InputError("resample_arc_length: curve has " + std::to_string(curve.size()) +
                     " points; need at least 2");
  const Eigen::VectorXd cum = cumulative_lengths(curve);
  const double total = cum[curve.size()];
  if (!(total > 0.0) || !std::isfinite(total))
    throw InputError("resample_arc_length: curve has zero or non-finite length");
  ClosedCurve out;
  out.points.resize(n, 2);
  Eigen::Index hint = 0;
  for (int k = 0; k < n; ++k) {
    const double s = total * static_cast<double>(k) / static_cast<double>(n);
    out.points.row(k) = point_at_length(curve, cum, s, hint).transpose();
  }
  return out;
}

ArcLengthSampler::ArcLengthSampler(const ClosedCurve& curve) : curve_(curve) {
  if (curve.size() < 2) throw InputError("ArcLengthSampler: curve has fewer than 2 points");
  cum_ = cumulative_lengths(curve);
  if (!(length() > 0.0) || !std::isfinite(length()))
    throw InputError("ArcLengthSampler: curve has zero or non-finite length");
}

ClosedCurve ArcLengthSampler::sample(int n, double offset) const {
  if (n < 3) throw InputError("ArcLengthSampler: need n >= 3 samples, got " + std::to_string(n));
  const double total = length();
  const Eigen::Index m = curve_.size();
  offset -= std::floor(offset);
  ClosedCurve out;
  out.points.resize(n, 2);
  const double* cum = cum_.data();
  Eigen::Index above = 0;  // first index with cum[above] > s (std::upper_bound), m + 1 if none
  double previous = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    // Same arithmetic as resample_arc_length() at offset 0, so integer offsets of an
    // arc-length polygon reproduce its samples.
    double t = offset + static_cast<double>(k) / static_cast<double>(n);
    if (t >= 1.0) t -= 1.0;
    const double s = total * t;
    // Segment h with cum_[h] <= s < cum_[h+1]. s rises with k apart from one wrap, so the
    // upper bound is searched after a wrap and otherwise walked forward from the last one (the
    // same index std::upper_bound gives, at O(1) per sample on dense outlines).
    if (s < previous)
      above = std::upper_bound(cum, cum + m + 1, s) - cum;
    else
      while (above <= m && cum[above] <= s) ++above;
    previous = s;
    Eigen::Index h = std::clamp<Eigen::Index>(above - 1, 0, m - 1);
    const double len = cum_[h + 1] - cum_[h];
    const double f = len > 0.0 ? std::clamp((s - cum_[h]) / len, 0.0, 1.0) : 0.0;
    out.points.row(k) = (1.0 - f) * curve_.points.row(h) + f * curve_.points.row((h + 1) % m);
  }
  return out;
}

Vec2 point_at_arc_parameter(const ClosedCurve& curve, double t) {
  if (curve.size() < 2) throw InputError("point_at_arc_parameter: curve has fewer than 2 points");
  const Eigen::VectorXd cum = cumulative_lengths(curve);
  const double total = cum[curve.size()];
  if (!(total > 0.0)) throw InputError("point_at_arc_parameter: curve has zero length");
  t -= std::floor(t);
  Eigen::Index hint = 0;
  return point_at_length(curve, cum, t * total, hint);
}

Eigen::VectorXd arc_parameters(const ClosedCurve& curve) {
  const Eigen::VectorXd cum = cumulative_lengths(curve);
  const double total = cum[curve.size()];
  if (!(total > 0.0)) throw InputError("arc_parameters: curve has zero length");
  return cum.head(curve.size()) / total;
}

}  // namespace fdaqc
