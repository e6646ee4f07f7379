#pragma once
// `distmesh`: Persson–Strang DistMesh (SIAM Review 2004) as used by the paper, with the details
// fixed by docs/method.md §4: h0 = mean boundary edge length by default; equilateral initial grid,
// rejection by density with a seeded RNG (deterministic); retriangulation (CGAL constrained
// Delaunay, the outline as constraint) when a point moved more than ttol·h0 since the last one;
// repulsive bar forces with Fscale, time step Δt; projection of escaping points back inside;
// stop when the largest interior move < dptol·h0, or the minimum angle reaches
// stop_min_angle_deg, or after max_iterations. Boundary samples and landmarks are fixed points.
#include <cstdint>

#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/mesher.h"

namespace fdaqc {

class DistMesh final : public Mesher {
 public:
  struct Options {
    // Target edge length h0 in input units; 0 = mean boundary edge length (docs/method.md §4).
    double target_edge_length = 0.0;
    // Target vertex count; > 0 overrides target_edge_length (h0 from area / count). Note that
    // the boundary keeps its own sample spacing.
    int target_vertices = 0;
    // Bar rest-length inflation Fscale (Persson–Strang: 1.2).
    double fscale = 1.2;
    // Time step Δt of the force iteration (Persson–Strang: 0.2).
    double dt = 0.2;
    // Retriangulate when a point moved more than ttol·h0 since the last triangulation.
    double ttol = 0.1;
    // Stop when the largest interior move of one step is below dptol·h0.
    double dptol = 1e-3;
    // Stop when the minimum angle (degrees) at a retriangulation reaches this (0 = off).
    double stop_min_angle_deg = 0.0;
    // Iteration cap (the original has none and may not terminate).
    int max_iterations = 1000;
    // Free points are kept at least this fraction of h0 inside the outline.
    double boundary_margin = 0.3;
    // Seed of the rejection RNG (results are deterministic for a given seed).
    int seed = 1;
    // Split every face whose three vertices are all fixed (outline samples, landmarks) by a
    // free vertex on its longest interior edge: the image of such a face is set by the
    // Dirichlet data alone, so a fold there cannot be corrected (docs/qc.md "Meshing").
    bool split_pinned_faces = true;
    // Parts of the shape narrower than narrow_width·h0 get a row of free vertices along their
    // middle, so that they are at least two triangles across (meshing::narrow_part_seeds,
    // docs/qc.md "Meshing: narrow parts"); 0 = the uniform mesh (the paper).
    double narrow_width = 1.5;
    template <class V>
    void visit(V& v) {
      v.field("target_edge_length", target_edge_length,
              "target edge length h0 (0 = mean boundary edge)", config::Range{0.0, 1e300});
      v.field("narrow_width", narrow_width,
              "parts narrower than this x h0 get free vertices along their middle (0 = uniform)",
              config::Range{0.0, 100.0});
      v.field("target_vertices", target_vertices, "target vertex count (0 = off)",
              config::Range{0, 1e8});
      v.field("fscale", fscale, "bar rest-length inflation", config::Range{1.0, 2.0});
      v.field("dt", dt, "time step", config::Range{0.0, 1.0, true});
      v.field("ttol", ttol, "retriangulation threshold (x h0)", config::Range{0.0, 1.0, true});
      v.field("dptol", dptol, "convergence threshold (x h0)", config::Range{0.0, 1.0, true});
      v.field("stop_min_angle_deg", stop_min_angle_deg,
              "stop when the minimum angle reaches this (0 = off)", config::Range{0.0, 60.0});
      v.field("max_iterations", max_iterations, "iteration cap", config::Range{0, 1e7});
      v.field("boundary_margin", boundary_margin,
              "minimum distance of free points to the "
              "outline (x h0)",
              config::Range{0.0, 1.0});
      v.field("seed", seed, "RNG seed", config::Range{0, 2147483647});
      v.field("split_pinned_faces", split_pinned_faces,
              "split faces whose 3 vertices are all fixed (their image cannot be corrected)");
    }
  };
  explicit DistMesh(const Options& options);
  /// See Mesher::mesh. Throws InputError for an invalid outline or landmark, SolverError if the
  /// triangulation fails.
  MeshResult mesh(const ClosedCurve& boundary, const Points2& interior_points) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
