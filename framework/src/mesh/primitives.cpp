#include "fdaqc/mesh/primitives.h"

#include <cmath>
#include <limits>
#include <vector>

#include "fdaqc/core/errors.h"

namespace fdaqc {

TriMesh disk_mesh(int rings, double radius) {
  if (rings < 1) throw InputError("disk_mesh: rings must be >= 1");
  if (!(radius > 0.0)) throw InputError("disk_mesh: radius must be > 0");
  constexpr double kTwoPi = 6.283185307179586476925;
  TriMesh m;
  const int nv = 1 + 3 * rings * (rings + 1);
  m.vertices.resize(nv, 2);
  std::vector<int> first(static_cast<size_t>(rings) + 1);
  m.vertices.row(0) << 0.0, 0.0;
  first[0] = 0;
  int next = 1;
  for (int k = 1; k <= rings; ++k) {
    first[k] = next;
    const double r = radius * k / rings;
    for (int j = 0; j < 6 * k; ++j, ++next) {
      const double a = kTwoPi * j / (6.0 * k);
      m.vertices.row(next) << r * std::cos(a), r * std::sin(a);
    }
  }
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(static_cast<size_t>(6) * rings * rings);
  for (int k = 1; k <= rings; ++k) {
    const int na = k == 1 ? 1 : 6 * (k - 1), nb = 6 * k;
    auto a = [&](int i) { return k == 1 ? 0 : first[k - 1] + i % na; };
    auto b = [&](int j) { return first[k] + j % nb; };
    int i = 0, j = 0;
    // Merge-walk around the two rings by angle; each step adds one triangle.
    while (i < (k == 1 ? 0 : na) || j < nb) {
      const double ta = k == 1 ? 2.0 : static_cast<double>(i + 1) / na;
      const double tb = static_cast<double>(j + 1) / nb;
      if (j < nb && (tb <= ta || i >= na || k == 1)) {
        faces.emplace_back(a(i), b(j), b(j + 1));
        ++j;
      } else {
        faces.emplace_back(a(i), b(j), a(i + 1));
        ++i;
      }
    }
  }
  m.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) m.faces.row(static_cast<Eigen::Index>(f)) = faces[f];
  for (int j = 0; j < 6 * rings; ++j) m.boundary_loop.push_back(first[rings] + j);
  return m;
}

int nearest_vertex(const TriMesh& mesh, const Vec2& p) {
  int best = -1;
  double d = std::numeric_limits<double>::infinity();
  for (Eigen::Index v = 0; v < mesh.n_vertices(); ++v) {
    const double dv = (Vec2(mesh.vertices.row(v)) - p).squaredNorm();
    if (dv < d) {
      d = dv;
      best = static_cast<int>(v);
    }
  }
  return best;
}

}  // namespace fdaqc
