// The early infeasibility test of the correction loop (qc/feasibility.h, qc/overlap_correction.h;
// docs/qc.md "Early infeasibility test"): known answers on a star with an empty kernel and on a
// feasible fold, and the loop reporting `infeasible` in 0 iterations.
#include <catch2/catch.hpp>

#include <cmath>

#include "fdaqc/qc/beltrami.h"
#include "fdaqc/qc/feasibility.h"
#include "fdaqc/qc/overlap_correction.h"
#include "plugins/overlap/laplacian_smooth.h"
#include "plugins/overlap/truncate_smooth.h"
#include "plugins/register_builtin.h"

using namespace fdaqc;

namespace {

// One free vertex (the centre, index n) fanned to the n boundary vertices of a regular n-gon.
TriMesh fan(int n) {
  TriMesh m;
  m.vertices.resize(n + 1, 2);
  m.faces.resize(n, 3);
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    m.vertices.row(k) << std::cos(a), std::sin(a);
    m.faces.row(k) << k, (k + 1) % n, n;
    m.boundary_loop.push_back(k);
  }
  m.vertices.row(n) << 0.0, 0.0;
  return m;
}

// A simple CCW "Z" octagon: its bottom bar needs y < 1 to be seen from inside, the top bar
// y > 2, so its kernel is empty: no position of the centre makes all eight faces CCW.
Points2 z_octagon() {
  Points2 p(8, 2);
  p << 0, 0, 3, 0, 3, 1, 1, 1, 1, 3, -2, 3, -2, 2, 0, 2;
  return p;
}

// A convex octagon (its kernel is itself).
Points2 convex_octagon() {
  const TriMesh m = fan(8);
  Points2 p = m.vertices.topRows(8);
  p.col(0) = p.col(0).array() * 2.0;
  return p;
}

MapResult map_fan(const Points2& boundary, const CorrectionStrategy& strategy,
                  const CorrectionLoop& loop) {
  static const auto solver = builtin_registries().beltrami_solvers.create("lbs_cholmod");
  const TriMesh mesh = fan(8);
  MapConstraints c;
  c.boundary_vertices = mesh.boundary_loop;
  c.boundary_targets = boundary;
  LbsSystems systems(mesh, *solver, c.boundary_vertices, c.landmark_vertices);
  return correct_overlaps(c, systems, strategy, loop);
}

// Brute force: a grid point where every face of the star is CCW, if any.
bool grid_finds_position(const Points2& link) {
  const Eigen::Index n = link.rows();
  for (double x = -3.0; x <= 4.0; x += 0.01)
    for (double y = -1.0; y <= 4.0; y += 0.01) {
      bool ok = true;
      for (Eigen::Index k = 0; k < n && ok; ++k) {
        const Vec2 b = link.row(k).transpose(), c = link.row((k + 1) % n).transpose();
        ok = (c - b).x() * (y - b.y()) - (c - b).y() * (x - b.x()) > 0.0;
      }
      if (ok) return true;
    }
  return false;
}

std::vector<Vec2> rows(const Points2& p, int shift) {
  std::vector<Vec2> out;
  for (Eigen::Index k = 0; k < p.rows(); ++k) out.push_back(p.row((k + shift) % p.rows()));
  return out;
}

}  // namespace

TEST_CASE("the kernel test agrees with a brute-force search on known stars", "[qc][feasibility]") {
  const Points2 z = z_octagon(), convex = convex_octagon();
  CHECK_FALSE(grid_finds_position(z));
  CHECK_FALSE(star_has_valid_position(rows(z, 0), rows(z, 1)));
  CHECK(grid_finds_position(convex));
  CHECK(star_has_valid_position(rows(convex, 0), rows(convex, 1)));
  // An L-shaped (non-convex, star-shaped) hexagon: kernel = the unit square at the corner.
  Points2 l(6, 2);
  l << 0, 0, 3, 0, 3, 1, 1, 1, 1, 3, 0, 3;
  CHECK(grid_finds_position(l));
  CHECK(star_has_valid_position(rows(l, 0), rows(l, 1)));
  // Reversed orientation (every face would be clockwise): empty.
  const Points2 reversed = convex.colwise().reverse();
  CHECK_FALSE(star_has_valid_position(rows(reversed, 0), rows(reversed, 1)));
}

TEST_CASE("find_infeasible_faces certifies a free vertex with an empty kernel and pinned folds",
          "[qc][feasibility]") {
  const TriMesh mesh = fan(8);
  Points2 mapped(9, 2);
  mapped.topRows(8) = z_octagon();
  mapped.row(8) << 0.5, 1.5;
  const InfeasibleFaces z = find_infeasible_faces(mesh, mesh.boundary_loop, mapped);
  CHECK(z.vertices == std::vector<int>{8});
  CHECK(z.pinned_faces.empty());

  mapped.topRows(8) = convex_octagon();
  CHECK_FALSE(find_infeasible_faces(mesh, mesh.boundary_loop, mapped).any());
  // With the centre constrained too, a clockwise face of three constrained corners is certified.
  std::vector<int> all = mesh.boundary_loop;
  all.push_back(8);
  mapped.row(8) << 3.0, 0.0;  // outside the convex octagon: faces 2..5 turn clockwise
  const InfeasibleFaces pinned = find_infeasible_faces(mesh, all, mapped);
  CHECK(pinned.vertices.empty());
  CHECK(!pinned.pinned_faces.empty());
  // A free neighbour: no certificate (the neighbour could move).
  TriMesh two = fan(8);
  CHECK_FALSE(find_infeasible_faces(two, {0, 1, 2, 3, 4, 5, 6}, mapped).any());
}

TEST_CASE("an infeasible map is reported at once; the paper's loop iterates to its cap",
          "[qc][feasibility][overlap]") {
  const MeanAbsTruncation paper(MeanAbsTruncation::Options{});
  TruncationOptions o;
  CorrectionLoop loop = o.loop("truncate_smooth");
  REQUIRE(loop.infeasibility_test);
  const MapResult r = map_fan(z_octagon(), paper, loop);
  CHECK(r.branch == "infeasible");
  CHECK(r.status == Status::kInfeasible);
  CHECK(to_string(r.status) == "infeasible");
  CHECK(r.iterations == 0);
  CHECK(r.log.size() == 1);
  CHECK(r.flipped_faces > 0);
  CHECK(r.message.find("vertex 8") != std::string::npos);

  loop.infeasibility_test = false;  // the paper: 100 re-solves, still folded
  const MapResult capped = map_fan(z_octagon(), paper, loop);
  CHECK(capped.branch == "cap");
  CHECK(capped.status == Status::kNoConvergence);
  CHECK(capped.iterations == 100);
  CHECK(capped.flipped_faces > 0);
}

TEST_CASE("a feasible fold is still repaired with the infeasibility test on",
          "[qc][feasibility][overlap]") {
  // An L-shaped octagon with long arms: its kernel is the unit square at the inner corner, but
  // the harmonic (μ = 0) centre is the mean of the targets, (2.125, 2.125), outside it.
  Points2 l(8, 2);
  l << 0, 0, 3, 0, 6, 0, 6, 1, 1, 1, 1, 6, 0, 6, 0, 3;
  REQUIRE(star_has_valid_position(rows(l, 0), rows(l, 1)));
  const LaplacianTruncation smooth(LaplacianTruncation::Options{});
  const MapResult r = map_fan(l, smooth, LaplacianTruncation::Options{}.loop("laplacian_smooth"));
  INFO(r.message);
  REQUIRE(r.log[0].flipped_faces > 0);  // the μ = 0 map folds
  CHECK(r.flipped_faces == 0);
  CHECK(r.status == Status::kSuccess);
  CHECK(r.iterations > 0);
  CHECK((r.branch == "corrected" || r.branch == "untangled"));
  const Vec2 centre = r.mapped.row(8).transpose();
  CHECK((centre.x() > 0.0 && centre.x() < 1.0 && centre.y() > 0.0 && centre.y() < 1.0));
  // The paper's corrector iterates too (it is not declared infeasible).
  const MeanAbsTruncation paper(MeanAbsTruncation::Options{});
  const MapResult q = map_fan(l, paper, TruncationOptions{}.loop("truncate_smooth"));
  CHECK(q.branch != "infeasible");
  CHECK(q.iterations > 0);
}
