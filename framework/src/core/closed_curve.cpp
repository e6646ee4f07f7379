#include "fdaqc/core/closed_curve.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "fdaqc/core/errors.h"

namespace fdaqc {

double signed_area(const ClosedCurve& curve) {
  // Shoelace on coordinates relative to the first point (docs/reliability.md): the products of
  // raw coordinates cancel catastrophically far from the origin (a unit circle at x = 1e12 gave
  // an area of 5e8 and a random sign); the differences to a nearby point are exact.
  const auto& p = curve.points;
  const Eigen::Index n = p.rows();
  if (n < 3) return 0.0;
  const double x0 = p(0, 0), y0 = p(0, 1);
  double twice = 0.0;
  for (Eigen::Index i = 1; i + 1 < n; ++i)
    twice += (p(i, 0) - x0) * (p(i + 1, 1) - y0) - (p(i + 1, 0) - x0) * (p(i, 1) - y0);
  return 0.5 * twice;
}

double perimeter(const ClosedCurve& curve) {
  const auto& p = curve.points;
  const Eigen::Index n = p.rows();
  double length = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) length += (p.row((i + 1) % n) - p.row(i)).norm();
  return length;
}

Vec2 area_centroid(const ClosedCurve& curve) {
  // Relative to the first point, like signed_area().
  const auto& p = curve.points;
  const Eigen::Index n = p.rows();
  if (n == 0) return Vec2::Zero();
  const Vec2 o = p.row(0).transpose();
  double a2 = 0.0;
  Vec2 c = Vec2::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    const Vec2 a = p.row(i).transpose() - o, b = p.row(j).transpose() - o;
    const double cross = a.x() * b.y() - b.x() * a.y();
    a2 += cross;
    c += (a + b) * cross;
  }
  if (!(std::abs(a2) > 0.0) || !std::isfinite(a2)) return p.colwise().mean().transpose();
  return o + c / (3.0 * a2);
}

void reverse_keep_start(ClosedCurve& curve) {
  const Eigen::Index n = curve.points.rows();
  Points2 reversed(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) reversed.row(k) = curve.points.row((n - k) % n);
  curve.points = std::move(reversed);
}

bool orient_counter_clockwise(ClosedCurve& curve) {
  if (signed_area(curve) >= 0.0) return false;
  reverse_keep_start(curve);
  return true;
}

void remove_duplicate_points(ClosedCurve& curve, double tolerance) {
  const auto& p = curve.points;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    if (!keep.empty() && (p.row(i) - p.row(keep.back())).norm() <= tolerance) continue;
    keep.push_back(i);
  }
  while (keep.size() > 1 && (p.row(keep.back()) - p.row(keep.front())).norm() <= tolerance)
    keep.pop_back();
  Points2 out(static_cast<Eigen::Index>(keep.size()), 2);
  for (size_t k = 0; k < keep.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = p.row(keep[k]);
  curve.points = std::move(out);
}

namespace {

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b);
  const double d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  if (d1 == 0 && on_segment(c, d, a)) return true;
  if (d2 == 0 && on_segment(c, d, b)) return true;
  if (d3 == 0 && on_segment(a, b, c)) return true;
  if (d4 == 0 && on_segment(a, b, d)) return true;
  return false;
}

}  // namespace

bool is_self_intersecting(const ClosedCurve& curve) {
  // Sweep over edges sorted by min x: O(N log N + K) in practice for outlines.
  const auto& p = curve.points;
  const Eigen::Index n = p.rows();
  if (n < 4) return false;
  std::vector<Eigen::Index> order(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  auto min_x = [&](Eigen::Index e) { return std::min(p(e, 0), p((e + 1) % n, 0)); };
  auto max_x = [&](Eigen::Index e) { return std::max(p(e, 0), p((e + 1) % n, 0)); };
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return min_x(a) < min_x(b); });
  for (size_t s = 0; s < order.size(); ++s) {
    const Eigen::Index e = order[s];
    const double right = max_x(e);
    for (size_t t = s + 1; t < order.size() && min_x(order[t]) <= right; ++t) {
      const Eigen::Index f = order[t];
      const Eigen::Index diff = std::abs(e - f);
      if (diff == 1 || diff == n - 1) continue;  // adjacent edges share a vertex
      if (segments_intersect(p.row(e), p.row((e + 1) % n), p.row(f), p.row((f + 1) % n)))
        return true;
    }
  }
  return false;
}

void validate_outline(const ClosedCurve& curve, const std::string& what, int min_points) {
  if (!curve.points.allFinite()) throw InputError(what + ": outline has non-finite coordinates");
  ClosedCurve distinct = curve;
  remove_duplicate_points(distinct);
  if (distinct.size() < min_points) {
    std::ostringstream s;
    s << what << ": outline has " << distinct.size() << " distinct points; at least " << min_points
      << " are needed";
    throw InputError(s.str());
  }
  // Both tests compare area with perimeter², so they do not depend on units or position.
  const double area = signed_area(distinct);
  const double len = perimeter(distinct);
  if (!(std::abs(area) > 1e-12 * len * len))
    throw InputError(what + ": outline has zero area (its points are collinear)");
  // 4πA/L² is 1 for a circle and about π/r for a rectangle of aspect ratio r:1.
  const double roundness = 4.0 * M_PI * std::abs(area) / (len * len);
  if (roundness < kMinRoundness) {
    std::ostringstream s;
    s.precision(3);
    s << what << ": outline is a sliver (4*pi*area/perimeter^2 = " << roundness << ", about a "
      << M_PI / roundness << ":1 strip; at least " << kMinRoundness
      << " is needed to mesh its interior)";
    throw InputError(s.str());
  }
  if (is_self_intersecting(distinct)) throw InputError(what + ": outline is self-intersecting");
}

}  // namespace fdaqc
