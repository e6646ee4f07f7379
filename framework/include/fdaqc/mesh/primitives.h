#pragma once
// Structured test and benchmark meshes (no mesher needed).
#include "fdaqc/core/tri_mesh.h"

namespace fdaqc {

/// Triangulated disk of radius `radius` centred at the origin: a centre vertex and `rings`
/// concentric rings, ring k holding 6k equally spaced vertices (1 + 3·rings·(rings+1) vertices,
/// 6·rings² faces, near-equilateral). CCW faces; boundary_loop = the outer ring CCW starting at
/// angle 0; landmark_vertices empty. Throws InputError if rings < 1 or radius ≤ 0.
TriMesh disk_mesh(int rings, double radius = 1.0);

/// Vertex of `mesh` nearest to `p` (for tests that pick vertices by position).
int nearest_vertex(const TriMesh& mesh, const Vec2& p);

}  // namespace fdaqc
