#include "plugins/meshers/mesher_common.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"

namespace fdaqc::meshing {

void validate_input(const ClosedCurve& boundary, const Points2& interior) {
  validate_outline(boundary, "mesher boundary", 3);
  if (signed_area(boundary) <= 0.0)
    throw InputError("mesher boundary: the outline must be counter-clockwise (docs/method.md §1)");
  const double scale = std::sqrt(std::abs(signed_area(boundary)));
  for (Eigen::Index k = 0; k < interior.rows(); ++k) {
    const Vec2 p = interior.row(k);
    std::ostringstream where;
    where << "interior point " << k << " (" << p.x() << ", " << p.y() << ")";
    if (!p.allFinite()) throw InputError("mesher: " + where.str() + " is not finite");
    const double d = polygon_signed_distance(boundary.points, p);
    if (!(d < -1e-9 * scale))
      throw InputError("mesher: " + where.str() + " is not strictly inside the boundary");
    for (Eigen::Index j = 0; j < k; ++j)
      if ((Vec2(interior.row(j)) - p).norm() <= 1e-9 * scale)
        throw InputError("mesher: " + where.str() + " coincides with interior point " +
                         std::to_string(j));
  }
}

Points2 narrow_part_seeds(const Points2& outline, const Points2& landmarks, double h,
                          double narrow_width) {
  const Eigen::Index n = outline.rows();
  if (!(narrow_width > 0.0) || n < 4 || !(h > 0.0)) return Points2(0, 2);
  std::vector<double> arc(static_cast<size_t>(n) + 1, 0.0);  // arc length at each sample
  for (Eigen::Index i = 0; i < n; ++i)
    arc[static_cast<size_t>(i) + 1] =
        arc[static_cast<size_t>(i)] + (outline.row((i + 1) % n) - outline.row(i)).norm();
  const double perimeter = arc.back();
  const double limit = narrow_width * h;
  struct Candidate {
    double chord;
    Vec2 midpoint;
  };
  std::vector<Candidate> candidates;
  for (Eigen::Index i = 0; i < n; ++i) {
    double best = limit;
    Eigen::Index opposite = -1;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (j == i) continue;
      const double chord = (outline.row(j) - outline.row(i)).norm();
      if (!(chord < best)) continue;
      const double along = std::abs(arc[static_cast<size_t>(j)] - arc[static_cast<size_t>(i)]);
      if (std::min(along, perimeter - along) < 2.0 * chord) continue;  // a neighbour on the curve
      best = chord;
      opposite = j;
    }
    if (opposite < 0) continue;
    const Vec2 m = 0.5 * (Vec2(outline.row(i)) + Vec2(outline.row(opposite)));
    if (-polygon_signed_distance(outline, m) >= 0.3 * best) candidates.push_back({best, m});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.chord < b.chord; });
  std::vector<Vec2> kept;
  const double spacing = 0.5 * h;
  for (const Candidate& c : candidates) {
    bool close = false;
    for (const Vec2& q : kept) close = close || (q - c.midpoint).norm() < spacing;
    for (Eigen::Index k = 0; k < landmarks.rows() && !close; ++k)
      close = (Vec2(landmarks.row(k)) - c.midpoint).norm() < spacing;
    if (!close) kept.push_back(c.midpoint);
  }
  Points2 seeds(static_cast<Eigen::Index>(kept.size()), 2);
  for (size_t k = 0; k < kept.size(); ++k) seeds.row(static_cast<Eigen::Index>(k)) = kept[k];
  return seeds;
}

double mean_edge_length(const Points2& polygon) {
  double sum = 0.0;
  const Eigen::Index n = polygon.rows();
  for (Eigen::Index i = 0; i < n; ++i) sum += (polygon.row((i + 1) % n) - polygon.row(i)).norm();
  return sum / static_cast<double>(n);
}

namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Smallest angle (radians) of the CCW triangle (a, b, c); -1 if it is not CCW.
double min_angle_ccw(const Vec2& a, const Vec2& b, const Vec2& c) {
  if (!(cross2(b - a, c - a) > 0.0)) return -1.0;
  const Vec2 p[3] = {a, b, c};
  double best = 4.0;
  for (int k = 0; k < 3; ++k) {
    const Vec2 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
    best = std::min(best, std::atan2(std::abs(cross2(e1, e2)), e1.dot(e2)));
  }
  return best;
}

}  // namespace

int split_pinned_faces(Points2& vertices, Eigen::Matrix<int, Eigen::Dynamic, 3>& faces,
                       int n_fixed) {
  using Face = std::array<int, 3>;
  std::vector<Face> f(static_cast<size_t>(faces.rows()));
  for (Eigen::Index t = 0; t < faces.rows(); ++t) f[t] = {faces(t, 0), faces(t, 1), faces(t, 2)};
  std::vector<Vec2> v(static_cast<size_t>(vertices.rows()));
  for (Eigen::Index i = 0; i < vertices.rows(); ++i) v[i] = vertices.row(i);
  auto pinned = [&](const Face& face) {
    return face[0] < n_fixed && face[1] < n_fixed && face[2] < n_fixed;
  };
  int added = 0;
  // Each split replaces a pinned face and its neighbour across the split edge by four faces that
  // all contain the new free vertex, so the number of pinned faces strictly decreases. The edge
  // is chosen so that the neighbour's third vertex d is free: the new vertex then has a free
  // neighbour and is not a fixed combination of pinned images (if those were collinear it would
  // be stuck on their line). Such an edge exists while a pinned face is left: the boundary of
  // a region of pinned faces is made of interior edges whose other face has a free vertex.
  for (;;) {
    // Directed edge (a, b) → the face holding it (CCW faces hold each interior edge once in
    // each direction).
    std::map<std::pair<int, int>, size_t> owner;
    for (size_t u = 0; u < f.size(); ++u)
      for (int k = 0; k < 3; ++k) owner[{f[u][k], f[u][(k + 1) % 3]}] = u;
    size_t t = f.size(), u = 0;
    int best_k = -1, d = -1;
    double best_len = -1.0;
    bool any_pinned = false;
    for (size_t s = 0; s < f.size(); ++s) {
      if (!pinned(f[s])) continue;
      any_pinned = true;
      for (int k = 0; k < 3; ++k) {
        const int a = f[s][k], b = f[s][(k + 1) % 3];
        const auto it = owner.find({b, a});
        if (it == owner.end()) continue;  // an outline edge: never split (docs/method.md §4)
        int opposite = -1;
        for (int j = 0; j < 3; ++j)
          if (f[it->second][j] != a && f[it->second][j] != b) opposite = f[it->second][j];
        if (opposite < n_fixed) continue;
        const double len = (v[a] - v[b]).norm();
        if (len > best_len) best_len = len, best_k = k, t = s, u = it->second, d = opposite;
      }
    }
    if (!any_pinned || best_k < 0) break;  // none left, or no free vertex anywhere
    const int a = f[t][best_k], b = f[t][(best_k + 1) % 3], c = f[t][(best_k + 2) % 3];
    const int m = static_cast<int>(v.size());
    // Candidates between the edge midpoint and the centroid of the ring a, c, b, d (and a little
    // beyond it); the first valid one with the largest smallest angle wins (deterministic).
    const Vec2 mid = 0.5 * (v[a] + v[b]);
    const Vec2 ring = 0.25 * (v[a] + v[b] + v[c] + v[d]);
    Vec2 best_p = mid;
    double best_angle = -2.0;
    for (int s = 0; s <= 12; ++s) {
      const Vec2 q = mid + (s / 8.0) * (ring - mid);
      const double angle = std::min({min_angle_ccw(v[a], q, v[c]), min_angle_ccw(q, v[b], v[c]),
                                     min_angle_ccw(v[b], q, v[d]), min_angle_ccw(q, v[a], v[d])});
      if (angle > best_angle) best_angle = angle, best_p = q;
    }
    if (!(best_angle > 0.0))
      throw SolverError("mesher: cannot split the face of fixed points " + std::to_string(a) +
                        ", " + std::to_string(b) + ", " + std::to_string(c));
    v.push_back(best_p);
    f[t] = {a, m, c};
    f.push_back({m, b, c});
    f[u] = {b, m, d};
    f.push_back({m, a, d});
    ++added;
  }
  vertices.resize(static_cast<Eigen::Index>(v.size()), 2);
  for (size_t i = 0; i < v.size(); ++i) vertices.row(static_cast<Eigen::Index>(i)) = v[i];
  faces.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t t = 0; t < f.size(); ++t)
    faces.row(static_cast<Eigen::Index>(t)) << f[t][0], f[t][1], f[t][2];
  return added;
}

MeshResult finish_mesh(Points2 vertices, Eigen::Matrix<int, Eigen::Dynamic, 3> faces,
                       int n_boundary, int n_landmarks, int iterations) {
  const int nfix = n_boundary + n_landmarks;
  const auto nv = static_cast<int>(vertices.rows());
  std::vector<int> used(static_cast<size_t>(nv), 0);
  for (Eigen::Index t = 0; t < faces.rows(); ++t)
    for (int a = 0; a < 3; ++a) used[faces(t, a)] = 1;
  std::vector<int> remap(static_cast<size_t>(nv), -1);
  int next = 0;
  for (int v = 0; v < nv; ++v) {
    if (!used[v] && v < nfix)
      throw SolverError("mesher: fixed point " + std::to_string(v) + " is in no triangle");
    if (used[v]) remap[v] = next++;
  }
  MeshResult out;
  TriMesh& m = out.mesh;
  m.vertices.resize(next, 2);
  for (int v = 0; v < nv; ++v)
    if (remap[v] >= 0) m.vertices.row(remap[v]) = vertices.row(v);
  m.faces.resize(faces.rows(), 3);
  for (Eigen::Index t = 0; t < faces.rows(); ++t)
    for (int a = 0; a < 3; ++a) m.faces(t, a) = remap[faces(t, a)];
  // Fixed points keep their indices (they precede every dropped vertex).
  m.boundary_loop.resize(static_cast<size_t>(n_boundary));
  for (int i = 0; i < n_boundary; ++i) m.boundary_loop[i] = i;
  m.landmark_vertices.resize(static_cast<size_t>(n_landmarks));
  for (int k = 0; k < n_landmarks; ++k) m.landmark_vertices[k] = n_boundary + k;

  const Eigen::VectorXd areas = signed_face_areas(m.vertices, m.faces);
  if (m.n_faces() == 0 || !(areas.minCoeff() > 0.0))
    throw SolverError("mesher: produced a degenerate or clockwise face");
  const auto loops = boundary_loops(static_cast<int>(m.n_vertices()), m.faces);
  if (loops.size() != 1 || loops[0] != m.boundary_loop)
    throw SolverError("mesher: the mesh boundary is not the outline in order (" +
                      std::to_string(loops.size()) + " boundary loop(s))");
  out.quality = mesh_quality(m);
  out.quality.iterations = iterations;
  return out;
}

}  // namespace fdaqc::meshing
