// Provable infeasibility of a bijective map for given constraints (docs/qc.md "Early
// infeasibility test").
#include "fdaqc/qc/feasibility.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fdaqc/core/errors.h"

namespace fdaqc {

namespace {

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double polygon_area(const std::vector<Vec2>& p) {
  double s = 0.0;
  for (size_t k = 0; k < p.size(); ++k) s += cross(p[k], p[(k + 1) % p.size()]);
  return 0.5 * s;
}

// Sutherland–Hodgman: the part of the convex polygon `in` with cross(c − b, p − b) ≥ 0.
void clip(const std::vector<Vec2>& in, const Vec2& b, const Vec2& c, std::vector<Vec2>& out) {
  out.clear();
  const Vec2 d = c - b;
  for (size_t k = 0; k < in.size(); ++k) {
    const Vec2& p = in[k];
    const Vec2& q = in[(k + 1) % in.size()];
    const double sp = cross(d, p - b), sq = cross(d, q - b);
    if (sp >= 0.0) out.push_back(p);
    if ((sp >= 0.0) != (sq >= 0.0)) out.push_back(p + (sp / (sp - sq)) * (q - p));
  }
}

}  // namespace

bool star_has_valid_position(const std::vector<Vec2>& b, const std::vector<Vec2>& c) {
  if (b.empty() || b.size() != c.size())
    throw InputError("star_has_valid_position: needs as many edge starts as ends, at least one");
  Vec2 lo = b[0], hi = b[0];
  for (size_t k = 0; k < b.size(); ++k) {
    if (!b[k].allFinite() || !c[k].allFinite())
      throw InputError("star_has_valid_position: a coordinate is not finite");
    lo = lo.cwiseMin(b[k]).cwiseMin(c[k]);
    hi = hi.cwiseMax(b[k]).cwiseMax(c[k]);
  }
  // A point where every face (p, b_k, c_k) is CCW lies inside the closed link polygon (the
  // faces' angles at p are all positive and sum to 2π·winding), hence inside this box; the
  // margin only keeps the box non-degenerate for a collinear link.
  const double margin = 1e-3 * std::max((hi - lo).maxCoeff(), 1e-300);
  lo.array() -= margin;
  hi.array() += margin;
  std::vector<Vec2> poly = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())}, next;
  const double box_area = polygon_area(poly);
  for (size_t k = 0; k < b.size() && !poly.empty(); ++k) {
    clip(poly, b[k], c[k], next);
    poly.swap(next);
  }
  return poly.size() >= 3 && polygon_area(poly) > 1e-12 * box_area;
}

InfeasibleFaces find_infeasible_faces(const TriMesh& mesh, const std::vector<int>& constrained,
                                      const Points2& mapped) {
  const Eigen::Index nv = mesh.n_vertices();
  if (mapped.rows() != nv || mapped.cols() != 2)
    throw InputError("find_infeasible_faces: " + std::to_string(mapped.rows()) +
                     " mapped vertices for a mesh of " + std::to_string(nv));
  std::vector<char> fixed(static_cast<size_t>(nv), 0);
  for (int v : constrained) {
    if (v < 0 || v >= nv)
      throw InputError("find_infeasible_faces: constrained vertex " + std::to_string(v) +
                       " out of range");
    fixed[static_cast<size_t>(v)] = 1;
  }
  // Per free vertex: does it have a free neighbour? Its star's opposite edges, CCW.
  std::vector<char> free_neighbour(static_cast<size_t>(nv), 0);
  std::vector<std::vector<int>> star(static_cast<size_t>(nv));
  InfeasibleFaces out;
  const auto& F = mesh.faces;
  for (Eigen::Index t = 0; t < mesh.n_faces(); ++t) {
    int n_fixed = 0;
    for (int k = 0; k < 3; ++k) n_fixed += fixed[static_cast<size_t>(F(t, k))];
    if (n_fixed == 3) {
      const Vec2 a = mapped.row(F(t, 0)).transpose(), b = mapped.row(F(t, 1)).transpose(),
                 c = mapped.row(F(t, 2)).transpose();
      if (a.allFinite() && b.allFinite() && c.allFinite() && !(cross(b - a, c - a) > 0.0))
        out.pinned_faces.push_back(static_cast<int>(t));
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int v = F(t, k);
      if (fixed[static_cast<size_t>(v)]) continue;
      star[static_cast<size_t>(v)].push_back(static_cast<int>(t));
      for (int m = 1; m < 3; ++m)
        if (!fixed[static_cast<size_t>(F(t, (k + m) % 3))])
          free_neighbour[static_cast<size_t>(v)] = 1;
    }
  }
  std::vector<Vec2> b, c;
  for (Eigen::Index v = 0; v < nv; ++v) {
    const auto vi = static_cast<size_t>(v);
    if (fixed[vi] || free_neighbour[vi] || star[vi].empty()) continue;
    b.clear();
    c.clear();
    bool finite = true;
    for (int t : star[vi]) {
      int k = 0;
      while (F(t, k) != v) ++k;
      b.push_back(mapped.row(F(t, (k + 1) % 3)).transpose());
      c.push_back(mapped.row(F(t, (k + 2) % 3)).transpose());
      finite = finite && b.back().allFinite() && c.back().allFinite();
    }
    if (finite && !star_has_valid_position(b, c)) out.vertices.push_back(static_cast<int>(v));
  }
  return out;
}

}  // namespace fdaqc
