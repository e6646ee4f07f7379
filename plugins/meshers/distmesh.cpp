#include "plugins/meshers/distmesh.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"
#include "plugins/meshers/mesher_common.h"

namespace fdaqc {

namespace {

/// Unique undirected edges (a < b) of the faces.
void bars_of(const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces,
             std::vector<std::pair<int, int>>& bars) {
  bars.clear();
  bars.reserve(static_cast<size_t>(faces.rows()) * 3);
  for (Eigen::Index t = 0; t < faces.rows(); ++t)
    for (int a = 0; a < 3; ++a) {
      int i = faces(t, a), j = faces(t, (a + 1) % 3);
      if (i > j) std::swap(i, j);
      bars.emplace_back(i, j);
    }
  std::sort(bars.begin(), bars.end());
  bars.erase(std::unique(bars.begin(), bars.end()), bars.end());
}

double min_angle_deg(const Points2& p, const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces) {
  double best = 180.0;
  for (Eigen::Index t = 0; t < faces.rows(); ++t)
    for (int a = 0; a < 3; ++a) {
      const Vec2 o = p.row(faces(t, a));
      const Vec2 e1 = Vec2(p.row(faces(t, (a + 1) % 3))) - o;
      const Vec2 e2 = Vec2(p.row(faces(t, (a + 2) % 3))) - o;
      best = std::min(best, std::atan2(std::abs(e1.x() * e2.y() - e1.y() * e2.x()), e1.dot(e2)));
    }
  return best * 180.0 / 3.14159265358979323846;
}

}  // namespace

DistMesh::DistMesh(const Options& options) : options_(options) {
  config::validate_options(options_, "distmesh");
}

MeshResult DistMesh::mesh(const ClosedCurve& boundary, const Points2& interior) const {
  meshing::validate_input(boundary, interior);
  const Points2& outline = boundary.points;
  const auto nb = static_cast<int>(outline.rows());
  const auto nl = static_cast<int>(interior.rows());
  const int nfix = nb + nl;
  double h0 = options_.target_edge_length > 0.0 ? options_.target_edge_length
                                                : meshing::mean_edge_length(outline);
  if (options_.target_vertices > 0)
    h0 = std::sqrt(2.0 * signed_area(boundary) / (std::sqrt(3.0) * options_.target_vertices));
  const double margin = options_.boundary_margin * h0;
  // Narrow parts: seeds along their middle, placed once and not moved by the force iteration
  // (free vertices of the map all the same).
  const Points2 seeds = meshing::narrow_part_seeds(outline, interior, h0, options_.narrow_width);
  const auto ns = static_cast<int>(seeds.rows());
  const int first_moving = nfix + ns;

  // Equilateral initial grid over the bounding box, kept strictly inside (≥ 0.5·h0 from the
  // outline and the landmarks), then rejection by density r0 = 1/h(p)² (uniform h here, so the
  // test keeps every point, but the RNG sequence is fixed by the seed either way).
  const Vec2 lo = outline.colwise().minCoeff(), hi = outline.colwise().maxCoeff();
  std::mt19937_64 rng(static_cast<std::uint64_t>(options_.seed));
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<Vec2> grid;
  const double dy = h0 * std::sqrt(3.0) / 2.0;
  for (int row = 0; lo.y() + row * dy <= hi.y(); ++row)
    for (int col = 0;; ++col) {
      const Vec2 q(lo.x() + h0 * (col + (row % 2 ? 0.5 : 0.0)), lo.y() + row * dy);
      if (q.x() > hi.x()) break;
      if (polygon_signed_distance(outline, q) > -0.5 * h0) continue;
      bool near_landmark = false;
      for (int k = 0; k < nl; ++k) near_landmark |= (Vec2(interior.row(k)) - q).norm() < 0.5 * h0;
      for (int k = 0; k < ns; ++k) near_landmark |= (Vec2(seeds.row(k)) - q).norm() < 0.5 * h0;
      if (near_landmark) continue;
      const double r0 = 1.0;  // 1/h(q)² relative to its maximum, uniform density
      if (uniform() < r0) grid.push_back(q);
    }

  const int n = first_moving + static_cast<int>(grid.size());
  Points2 p(n, 2);
  p.topRows(nb) = outline;
  if (nl > 0) p.middleRows(nb, nl) = interior;
  if (ns > 0) p.middleRows(nfix, ns) = seeds;
  for (size_t k = 0; k < grid.size(); ++k)
    p.row(first_moving + static_cast<Eigen::Index>(k)) = grid[k];

  Points2 p_tri = p;  // positions at the last triangulation
  Eigen::Matrix<int, Eigen::Dynamic, 3> faces;
  std::vector<std::pair<int, int>> bars;
  Points2 force(n, 2);
  // Distance bookkeeping: a free point is re-projected only when it may have come within
  // `margin` of the outline (|d| at the last evaluation minus the distance moved since).
  Eigen::VectorXd slack(n);
  for (int i = first_moving; i < n; ++i)
    slack[i] = -polygon_signed_distance(outline, p.row(i)) - margin;
  std::vector<double> lengths;

  int it = 0;
  bool retriangulate = true;
  for (; it < options_.max_iterations; ++it) {
    if (retriangulate) {
      faces = meshing::constrained_delaunay(p, nb);
      bars_of(faces, bars);
      p_tri = p;
      retriangulate = false;
      if (options_.stop_min_angle_deg > 0.0 && it > 0 &&
          min_angle_deg(p, faces) >= options_.stop_min_angle_deg)
        break;
    }
    // Bar forces F = max(L0 - L, 0) along the bar, L0 = Fscale·h·sqrt(ΣL²/Σh²) (uniform h).
    lengths.resize(bars.size());
    double sum_l2 = 0.0;
    for (size_t b = 0; b < bars.size(); ++b) {
      lengths[b] = (p.row(bars[b].first) - p.row(bars[b].second)).norm();
      sum_l2 += lengths[b] * lengths[b];
    }
    const double l0 = options_.fscale * std::sqrt(sum_l2 / static_cast<double>(bars.size()));
    force.setZero();
    for (size_t b = 0; b < bars.size(); ++b) {
      const double f = std::max(l0 - lengths[b], 0.0);
      if (f == 0.0 || lengths[b] == 0.0) continue;
      const Eigen::RowVector2d v =
          (f / lengths[b]) * (p.row(bars[b].first) - p.row(bars[b].second));
      force.row(bars[b].first) += v;
      force.row(bars[b].second) -= v;
    }
    double max_move = 0.0;
    for (int i = first_moving; i < n; ++i) {
      const Vec2 old = p.row(i);
      Vec2 q = old + options_.dt * Vec2(force.row(i));
      const double step = (q - old).norm();
      slack[i] -= step;
      if (slack[i] < 0.0) {
        const double d = polygon_signed_distance(outline, q);
        if (d > -margin) {
          // Project back to distance `margin` inside along the distance gradient.
          const Vec2 c = polygon_closest_point(outline, q);
          Vec2 g = d > 0.0 ? Vec2(c - q) : Vec2(q - c);
          const double gn = g.norm();
          q = gn > 0.0 ? Vec2(c + margin * g / gn) : old;
          if (!(polygon_signed_distance(outline, q) < 0.0)) q = old;  // concave corner: stay
        }
        slack[i] = -polygon_signed_distance(outline, q) - margin;
      }
      p.row(i) = q;
      max_move = std::max(max_move, (q - old).norm());
      if ((q - Vec2(p_tri.row(i))).norm() > options_.ttol * h0) retriangulate = true;
    }
    if (max_move < options_.dptol * h0) {
      ++it;
      break;
    }
  }
  faces = meshing::constrained_delaunay(p, nb);
  if (options_.split_pinned_faces) meshing::split_pinned_faces(p, faces, nfix);
  return meshing::finish_mesh(std::move(p), std::move(faces), nb, nl, it);
}

}  // namespace fdaqc
