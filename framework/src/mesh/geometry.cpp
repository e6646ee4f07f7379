#include "fdaqc/mesh/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "fdaqc/core/errors.h"

namespace fdaqc {

Eigen::VectorXd signed_face_areas(const Points2& v,
                                  const Eigen::Matrix<int, Eigen::Dynamic, 3>& f) {
  Eigen::VectorXd areas(f.rows());
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    const Vec2 a = v.row(f(t, 0)), b = v.row(f(t, 1)), c = v.row(f(t, 2));
    areas[t] = 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
  }
  return areas;
}

FaceGradients p1_gradients(const Points2& v, const Eigen::Matrix<int, Eigen::Dynamic, 3>& f,
                           Eigen::VectorXd* areas_out) {
  FaceGradients g(f.rows(), 6);
  Eigen::VectorXd areas(f.rows());
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    const Vec2 p[3] = {v.row(f(t, 0)), v.row(f(t, 1)), v.row(f(t, 2))};
    const double twice = (p[1].x() - p[0].x()) * (p[2].y() - p[0].y()) -
                         (p[1].y() - p[0].y()) * (p[2].x() - p[0].x());
    if (!(std::abs(twice) > 0.0) || !std::isfinite(twice)) {
      std::ostringstream s;
      s << "p1_gradients: face " << t << " has zero area";
      throw InputError(s.str());
    }
    // ∇φ_a = rot90(e_a) / (2A) with e_a = p_{a+2} - p_{a+1}, the edge opposite corner a.
    for (int a = 0; a < 3; ++a) {
      const Vec2& q1 = p[(a + 1) % 3];
      const Vec2& q2 = p[(a + 2) % 3];
      g(t, a) = (q1.y() - q2.y()) / twice;
      g(t, 3 + a) = (q2.x() - q1.x()) / twice;
    }
    areas[t] = 0.5 * twice;
  }
  if (areas_out) *areas_out = std::move(areas);
  return g;
}

std::vector<std::vector<int>> boundary_loops(int n_vertices,
                                             const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces) {
  // Directed half-edges; a boundary half-edge (a→b) has no twin (b→a).
  std::vector<std::pair<int, int>> half;
  half.reserve(static_cast<size_t>(faces.rows()) * 3);
  for (Eigen::Index t = 0; t < faces.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = faces(t, k), b = faces(t, (k + 1) % 3);
      if (a < 0 || b < 0 || a >= n_vertices || b >= n_vertices)
        throw InputError("boundary_loops: face " + std::to_string(t) + " has a bad vertex index");
      half.emplace_back(a, b);
    }
  std::sort(half.begin(), half.end());
  for (size_t k = 1; k < half.size(); ++k)
    if (half[k] == half[k - 1])
      throw InputError("boundary_loops: half-edge " + std::to_string(half[k].first) + "->" +
                       std::to_string(half[k].second) +
                       " used twice (inconsistent orientation or non-manifold edge)");
  std::vector<int> next(static_cast<size_t>(n_vertices), -1);
  for (const auto& [a, b] : half) {
    if (std::binary_search(half.begin(), half.end(), std::make_pair(b, a))) continue;
    if (next[a] != -1)
      throw InputError("boundary_loops: vertex " + std::to_string(a) +
                       " is a non-manifold boundary vertex");
    next[a] = b;
  }
  std::vector<std::vector<int>> loops;
  std::vector<char> used(static_cast<size_t>(n_vertices), 0);
  for (int s = 0; s < n_vertices; ++s) {
    if (next[s] == -1 || used[s]) continue;
    std::vector<int> loop;
    int v = s;
    while (!used[v]) {
      used[v] = 1;
      loop.push_back(v);
      v = next[v];
      if (v == -1) throw InputError("boundary_loops: open boundary chain");
    }
    if (v != s) throw InputError("boundary_loops: boundary is not a union of simple cycles");
    loops.push_back(std::move(loop));
  }
  return loops;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> face_angles_deg(const TriMesh& mesh) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> angles(mesh.n_faces(), 3);
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  for (Eigen::Index t = 0; t < mesh.n_faces(); ++t)
    for (int a = 0; a < 3; ++a) {
      const Vec2 p = mesh.vertices.row(mesh.faces(t, a));
      const Vec2 e1 = Vec2(mesh.vertices.row(mesh.faces(t, (a + 1) % 3))) - p;
      const Vec2 e2 = Vec2(mesh.vertices.row(mesh.faces(t, (a + 2) % 3))) - p;
      angles(t, a) = kDeg * std::atan2(std::abs(e1.x() * e2.y() - e1.y() * e2.x()), e1.dot(e2));
    }
  return angles;
}

MeshQuality mesh_quality(const TriMesh& mesh) {
  MeshQuality q;
  q.n_vertices = static_cast<int>(mesh.n_vertices());
  q.n_faces = static_cast<int>(mesh.n_faces());
  if (mesh.n_faces() == 0) return q;
  const auto angles = face_angles_deg(mesh);
  q.min_angle_deg = angles.minCoeff();
  const Eigen::VectorXd areas = signed_face_areas(mesh.vertices, mesh.faces);
  q.min_signed_area = areas.minCoeff();
  double worst = 0.0;
  for (Eigen::Index t = 0; t < mesh.n_faces(); ++t) {
    double l[3], longest = 0.0;
    for (int a = 0; a < 3; ++a) {
      l[a] = (mesh.vertices.row(mesh.faces(t, (a + 1) % 3)) -
              mesh.vertices.row(mesh.faces(t, (a + 2) % 3)))
                 .norm();
      longest = std::max(longest, l[a]);
    }
    const double inradius = 2.0 * std::abs(areas[t]) / (l[0] + l[1] + l[2]);
    const double ratio = inradius > 0.0 ? longest / (2.0 * std::sqrt(3.0) * inradius)
                                        : std::numeric_limits<double>::infinity();
    worst = std::max(worst, ratio);
  }
  q.max_aspect_ratio = worst;
  return q;
}

namespace {

double segment_distance2(const Vec2& a, const Vec2& b, const Vec2& p, Vec2* closest) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double s = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const Vec2 c = a + s * ab;
  if (closest) *closest = c;
  return (p - c).squaredNorm();
}

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

bool segments_touch(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a),
               o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

}  // namespace

double polygon_signed_distance(const Points2& poly, const Vec2& p) {
  const Eigen::Index n = poly.rows();
  double d2 = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (Eigen::Index i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = poly.row(j), b = poly.row(i);
    d2 = std::min(d2, segment_distance2(a, b, p, nullptr));
    if ((b.y() > p.y()) != (a.y() > p.y()) &&
        p.x() < (a.x() - b.x()) * (p.y() - b.y()) / (a.y() - b.y()) + b.x())
      inside = !inside;
  }
  const double d = std::sqrt(d2);
  return inside ? -d : d;
}

Vec2 polygon_closest_point(const Points2& poly, const Vec2& p) {
  const Eigen::Index n = poly.rows();
  double best = std::numeric_limits<double>::infinity();
  Vec2 out = p;
  for (Eigen::Index i = 0, j = n - 1; i < n; j = i++) {
    Vec2 c;
    const double d2 = segment_distance2(poly.row(j), poly.row(i), p, &c);
    if (d2 < best) {
      best = d2;
      out = c;
    }
  }
  return out;
}

bool is_simple_ccw_polygon(const Points2& poly) {
  const Eigen::Index n = poly.rows();
  if (n < 3) return false;
  double twice = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    if (!std::isfinite(poly(i, 0)) || !std::isfinite(poly(i, 1))) return false;
    twice += poly(i, 0) * poly(j, 1) - poly(j, 0) * poly(i, 1);
  }
  if (!(twice > 0.0)) return false;
  // Bounding-box pruned O(N²) test of non-adjacent edges; N is a few hundred.
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec2 a = poly.row(i), b = poly.row((i + 1) % n);
    if (a == b) return false;
    const double minx = std::min(a.x(), b.x()), maxx = std::max(a.x(), b.x());
    const double miny = std::min(a.y(), b.y()), maxy = std::max(a.y(), b.y());
    for (Eigen::Index j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      const Vec2 c = poly.row(j), d = poly.row((j + 1) % n);
      if (std::max(c.x(), d.x()) < minx || std::min(c.x(), d.x()) > maxx ||
          std::max(c.y(), d.y()) < miny || std::min(c.y(), d.y()) > maxy)
        continue;
      if (segments_touch(a, b, c, d)) return false;
    }
  }
  return true;
}

}  // namespace fdaqc
