#pragma once
// `cgal_delaunay`: constrained Delaunay refinement (CGAL Mesh_2, docs/method.md §4) of the interior
// of the outline. The outline edges are constraints that are never split (Delaunay_mesher_no_edge_
// refinement_2), so the mesh boundary is exactly the resampled outline; landmarks are inserted
// vertices. Optional Lloyd optimisation (CGAL lloyd_optimize_mesh_2) moves only free vertices.
#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/mesher.h"

namespace fdaqc {

class CgalDelaunay final : public Mesher {
 public:
  struct Options {
    // Target edge length in input units; 0 = mean boundary edge length (docs/method.md §4 default).
    double target_edge_length = 0.0;
    // Target vertex count; > 0 overrides target_edge_length (h from area / count).
    int target_vertices = 0;
    // Upper bound on triangle edge length as a multiple of the target edge length.
    double size_factor = 1.4;
    // Minimum-angle goal of the refinement in degrees (CGAL guarantees termination up to ~20.7).
    double min_angle_deg = 20.0;
    // Lloyd iterations after refinement (0 = off). Landmarks are pinned during Lloyd.
    int lloyd_iterations = 0;
    // Split every face whose three vertices are all fixed (outline samples, landmarks) by a
    // free vertex on its longest interior edge: the image of such a face is set by the
    // Dirichlet data alone, so a fold there cannot be corrected (docs/qc.md "Meshing").
    bool split_pinned_faces = true;
    // Parts narrower than narrow_width × the target edge length get a row of free vertices
    // along their middle before refinement (meshing::narrow_part_seeds, docs/qc.md "Meshing:
    // narrow parts"); 0 = off (the uniform criteria alone).
    double narrow_width = 1.5;
    template <class V>
    void visit(V& v) {
      v.field("narrow_width", narrow_width,
              "parts narrower than this x the target edge get free vertices along their middle "
              "(0 = off)",
              config::Range{0.0, 100.0});
      v.field("target_edge_length", target_edge_length,
              "target edge length (0 = mean boundary edge)", config::Range{0.0, 1e300});
      v.field("target_vertices", target_vertices, "target vertex count (0 = off)",
              config::Range{0, 1e8});
      v.field("size_factor", size_factor, "max edge length / target edge length",
              config::Range{0.5, 10.0});
      v.field("min_angle_deg", min_angle_deg, "minimum angle goal (degrees)",
              config::Range{0.0, 20.7});
      v.field("lloyd_iterations", lloyd_iterations, "Lloyd iterations (0 = off)",
              config::Range{0, 1000});
      v.field("split_pinned_faces", split_pinned_faces,
              "split faces whose 3 vertices are all fixed (their image cannot be corrected)");
    }
  };
  explicit CgalDelaunay(const Options& options);
  /// See Mesher::mesh. Throws InputError for an invalid outline or landmark.
  MeshResult mesh(const ClosedCurve& boundary, const Points2& interior_points) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
