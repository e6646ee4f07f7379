#pragma once
// OpenMesh adapter: the only fdaqc header that includes OpenMesh. Topology checks through
// OpenMesh's half-edge structure and mesh files (OBJ, OFF, PLY with per-face scalar fields such
// as |μ|), written atomically (temporary file, then rename; docs/method.md §8).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "fdaqc/core/tri_mesh.h"

namespace fdaqc {

using OpenMeshTri = OpenMesh::TriMesh_ArrayKernelT<>;

/// Copy into an OpenMesh triangle mesh (z = 0; vertex k ↔ handle k, face t ↔ handle t).
/// Throws InputError if OpenMesh rejects a face (non-manifold or inconsistently oriented).
OpenMeshTri to_openmesh(const TriMesh& mesh);

/// Topology of a planar triangle mesh, computed with OpenMesh.
struct TopologyReport {
  int n_vertices = 0;
  int n_edges = 0;
  int n_faces = 0;
  int n_boundary_loops = 0;
  int n_isolated_vertices = 0;
  int euler_characteristic = 0;  ///< V - E + F; 1 for a disk
  bool manifold = true;          ///< every face accepted and no complex vertex
  /// A topological disk: manifold, one boundary loop, χ = 1, no isolated vertex.
  bool is_disk() const {
    return manifold && n_boundary_loops == 1 && euler_characteristic == 1 &&
           n_isolated_vertices == 0;
  }
};
/// Never throws for a bad mesh: problems are reported in the TopologyReport.
TopologyReport check_topology(const TriMesh& mesh);

/// A named per-face scalar field (#F values), e.g. {"abs_mu", |μ|}.
using FaceField = std::pair<std::string, Eigen::VectorXd>;

/// Writes `mesh` (positions = `positions` if given, #V by 2, else mesh.vertices) in the format
/// chosen by the extension: .obj, .off or .ply (ASCII; PLY carries the face fields as float
/// properties; other formats ignore them). Atomic: writes `path.tmp` then renames. Throws
/// IOError on failure or an unknown extension, InputError for a field of the wrong size or a
/// face field name that is not an identifier.
void write_mesh_file(const std::filesystem::path& path, const TriMesh& mesh,
                     const Points2* positions = nullptr,
                     const std::vector<FaceField>& face_fields = {});

}  // namespace fdaqc
