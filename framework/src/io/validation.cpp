#include "fdaqc/io/validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <vector>

#include "fdaqc/core/errors.h"
#include "fdaqc/core/options.h"

namespace fdaqc::io {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string point(const Vec2& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")"; }

struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  Vec2 point = Vec2::Zero();
  Eigen::Index edge = 0;  // edge (i, i+1)
  int vertex = 0;
};

Nearest nearest_on_outline(const Points2& p, const Vec2& q) {
  Nearest best;
  double best_vertex = std::numeric_limits<double>::infinity();
  const Eigen::Index n = p.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 a = p.row(i).transpose(), b = p.row((i + 1) % n).transpose();
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Vec2 c = a + t * ab;
    const double d = (q - c).norm();
    if (d < best.distance) best.distance = d, best.point = c, best.edge = i;
    const double dv = (q - a).norm();
    if (dv < best_vertex) best_vertex = dv, best.vertex = static_cast<int>(i);
  }
  return best;
}

// Winding-number point-in-polygon test in double precision (cv::pointPolygonTest works in
// float and would lose digits for coordinates in the thousands with sub-micron units).
bool inside(const Points2& p, const Vec2& q) {
  int winding = 0;
  const Eigen::Index n = p.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 a = p.row(i).transpose(), b = p.row((i + 1) % n).transpose();
    const double cross = (b.x() - a.x()) * (q.y() - a.y()) - (q.x() - a.x()) * (b.y() - a.y());
    if (a.y() <= q.y()) {
      if (b.y() > q.y() && cross > 0) ++winding;
    } else if (b.y() <= q.y() && cross < 0) {
      --winding;
    }
  }
  return winding != 0;
}

std::string landmark_name(const Landmarks& lm, Eigen::Index k) {
  std::string s = "landmark index " + std::to_string(k);
  if (static_cast<size_t>(k) < lm.names.size() && !lm.names[static_cast<size_t>(k)].empty())
    s += " (" + lm.names[static_cast<size_t>(k)] + ")";
  return s;
}

bool is_missing(const Landmarks& lm, Eigen::Index k) {
  return static_cast<size_t>(k) < lm.missing.size() && lm.missing[static_cast<size_t>(k)];
}

}  // namespace

std::vector<int> normalize_outline(ClosedCurve& curve) {
  const Points2& p = curve.points;
  const Eigen::Index n = p.rows();
  std::vector<int> map(static_cast<size_t>(n), 0);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!keep.empty() && p.row(i) == p.row(keep.back())) {
      map[static_cast<size_t>(i)] = static_cast<int>(keep.size()) - 1;
      continue;
    }
    map[static_cast<size_t>(i)] = static_cast<int>(keep.size());
    keep.push_back(i);
  }
  // Trailing points equal to the first one (a repeated closing point) map to index 0.
  while (keep.size() > 1 && p.row(keep.back()) == p.row(keep.front())) {
    const int dropped = static_cast<int>(keep.size()) - 1;
    for (auto& m : map)
      if (m == dropped) m = 0;
    keep.pop_back();
  }
  Points2 out(static_cast<Eigen::Index>(keep.size()), 2);
  for (size_t k = 0; k < keep.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = p.row(keep[k]);
  curve.points = std::move(out);
  return map;
}

double signed_distance_to_outline(const ClosedCurve& outline, const Vec2& p, int* nearest_vertex) {
  const Nearest n = nearest_on_outline(outline.points, p);
  if (nearest_vertex) *nearest_vertex = n.vertex;
  return inside(outline.points, p) ? n.distance : -n.distance;
}

std::vector<LandmarkAdjustment> check_landmarks(const ClosedCurve& outline, Landmarks& landmarks,
                                                const std::string& what,
                                                const LandmarkCheckOptions& options) {
  config::validate_options(options, "landmarks");
  std::vector<LandmarkAdjustment> changes;
  const Points2& poly = outline.points;
  if (poly.rows() < 3)
    throw InputError(what + ": cannot check landmarks against an outline of " +
                     std::to_string(poly.rows()) + " points");
  const bool ccw = signed_area(outline) > 0.0;
  const double d_min = options.min_boundary_distance;
  // "On the outline": outside by at most this much (a landmark digitised onto the margin lies
  // on either side of the polygon by rounding alone).
  const double tolerance =
      std::max(options.outline_tolerance * perimeter(outline), options.max_outside_distance);
  // Where move_inside puts a landmark: at least this far inside.
  const double length = perimeter(outline);
  const double inward_distance = d_min > 0.0 ? d_min : options.outline_tolerance * length;
  // Closer than this inside counts as on the outline too (rounding of a point on an edge).
  const double on_edge = 1e-9 * length;
  const std::string fix =
      " (set dataset.loading.landmarks.near_boundary to move_inside or boundary to accept it)";
  for (Eigen::Index k = 0; k < landmarks.size(); ++k) {
    const std::string name = what + ": " + landmark_name(landmarks, k);
    if (is_missing(landmarks, k)) {
      if (options.missing == "error")
        throw InputError(name +
                         " is missing (set dataset.loading.landmarks.missing: allow to accept "
                         "it, or dataset.use_landmarks: false to map without landmarks)");
      continue;
    }
    const Vec2 p = landmarks.points.row(k).transpose();
    if (!p.allFinite()) throw InputError(name + " has non-finite coordinates");
    const Nearest near = nearest_on_outline(poly, p);
    const bool in = inside(poly, p);
    const double signed_d = in ? near.distance : -near.distance;
    if (in && near.distance >= d_min && near.distance > on_edge) continue;
    if (!in && near.distance > tolerance)
      throw InputError(name + " at " + point(p) + " lies outside the outline (" +
                       fmt(near.distance) + " from it, more than the tolerance " + fmt(tolerance) +
                       " = dataset.loading.landmarks.outline_tolerance " +
                       fmt(options.outline_tolerance) + " of the perimeter)");
    if (options.near_boundary == "error") {
      if (!in || near.distance <= on_edge)
        throw InputError(name + " at " + point(p) + " lies on the outline (" + fmt(near.distance) +
                         " outside it)" + fix);
      throw InputError(name + " at " + point(p) + " is " + fmt(near.distance) +
                       " from the outline, closer than min_boundary_distance " + fmt(d_min) + fix);
    }
    LandmarkAdjustment change;
    change.landmark = static_cast<int>(k);
    change.action = options.near_boundary;
    change.distance = signed_d;
    change.before = p;
    change.nearest_vertex = near.vertex;
    if (options.near_boundary == "boundary") {
      change.after = near.point;
    } else {
      // Inward normal of the nearest edge (left normal of a CCW polygon), then back off until
      // the point is inside and far enough; a part thinner than 2·d_min has no such point.
      const Vec2 a = poly.row(near.edge).transpose();
      const Vec2 b = poly.row((near.edge + 1) % poly.rows()).transpose();
      auto inward_normal = [&](const Vec2& from, const Vec2& to) {
        const Vec2 t = (to - from).normalized();
        return ccw ? Vec2(-t.y(), t.x()) : Vec2(t.y(), -t.x());
      };
      Vec2 inward = inward_normal(a, b);
      // At a vertex (a landmark digitised onto an outline point) the edge normal runs along the
      // neighbouring edge: go along the bisector of the two edges' normals instead.
      const Eigen::Index m = poly.rows();
      const Eigen::Index v =
          (near.point - a).norm() <= (near.point - b).norm() ? near.edge : (near.edge + 1) % m;
      const Vec2 pv = poly.row(v).transpose();
      if ((near.point - pv).norm() <= on_edge + 1e-12 * (1.0 + pv.norm())) {
        const Vec2 prev = poly.row((v + m - 1) % m).transpose();
        const Vec2 next = poly.row((v + 1) % m).transpose();
        const Vec2 bisector = inward_normal(prev, pv) + inward_normal(pv, next);
        if (bisector.norm() > 1e-9) inward = bisector.normalized();
      }
      bool ok = false;
      const double target = std::max(inward_distance, 1e-9 * (1.0 + p.norm()));
      for (double f : {1.0, 1.5, 2.0, 3.0}) {
        const Vec2 q = near.point + inward * (f * target);
        const Nearest nq = nearest_on_outline(poly, q);
        if (inside(poly, q) && nq.distance >= target * (1.0 - 1e-9)) {
          change.after = q;
          ok = true;
          break;
        }
      }
      if (!ok)
        throw InputError(name + " at " + point(p) + " cannot be moved to " + fmt(target) +
                         " inside the outline (the shape is too thin there; set "
                         "dataset.loading.landmarks.near_boundary: boundary to keep it on the "
                         "outline)");
    }
    landmarks.points.row(k) = change.after.transpose();
    changes.push_back(change);
  }
  check_duplicate_landmarks(landmarks, what, options.duplicate_tolerance);
  return changes;
}

void check_duplicate_landmarks(const Landmarks& landmarks, const std::string& what,
                               double tolerance) {
  // Sweep over the landmarks sorted by (x, y): only pairs whose x differ by at most the
  // tolerance are compared, so the test is O(n log n) for any realistic set (200,000 landmarks
  // took 70 s with the all-pairs loop). The reported pair is the first in landmark order.
  const Eigen::Index n = landmarks.size();
  const Points2& p = landmarks.points;
  std::vector<Eigen::Index> order;
  order.reserve(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    if (!is_missing(landmarks, i) && p.row(i).allFinite()) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return std::tie(p(a, 0), p(a, 1), a) < std::tie(p(b, 0), p(b, 1), b);
  });
  std::pair<Eigen::Index, Eigen::Index> first{n, n};
  for (size_t s = 0; s < order.size(); ++s) {
    const Eigen::Index i = order[s];
    for (size_t t = s + 1; t < order.size(); ++t) {
      const Eigen::Index j = order[t];
      if (p(j, 0) - p(i, 0) > tolerance) break;
      // Same x: sorted by y, so nothing further in this column is close enough.
      if (p(j, 0) == p(i, 0) && p(j, 1) - p(i, 1) > tolerance && tolerance == 0.0) break;
      if ((p.row(i) - p.row(j)).norm() <= tolerance)
        first = std::min(first, std::make_pair(std::min(i, j), std::max(i, j)));
    }
  }
  if (first.first < n) {
    const auto [i, j] = first;
    throw InputError(what + ": " + landmark_name(landmarks, i) + " and " +
                     landmark_name(landmarks, j) + " coincide at " +
                     point(landmarks.points.row(i).transpose()) +
                     (tolerance > 0.0 ? " (closer than " + fmt(tolerance) + ")" : ""));
  }
}

void check_landmark_counts(const std::vector<Specimen>& specimens) {
  if (specimens.empty()) return;
  const Specimen& first = specimens.front();
  for (const Specimen& s : specimens) {
    if (s.landmarks.size() != first.landmarks.size())
      throw InputError("specimen '" + s.id + "' has " + std::to_string(s.landmarks.size()) +
                       " landmarks but specimen '" + first.id + "' has " +
                       std::to_string(first.landmarks.size()) +
                       " (every specimen needs the same landmarks, in the same order)");
    if (s.outline_landmark_indices.size() != first.outline_landmark_indices.size())
      throw InputError("specimen '" + s.id + "' has " +
                       std::to_string(s.outline_landmark_indices.size()) +
                       " outline landmarks but specimen '" + first.id + "' has " +
                       std::to_string(first.outline_landmark_indices.size()));
  }
}

}  // namespace fdaqc::io
