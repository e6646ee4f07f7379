#pragma once
// A planar triangle mesh as plain arrays, the form every numerical routine uses. Topology
// queries and mesh files go through the OpenMesh adapter (mesh/openmesh_adapter.h), the only
// header that includes OpenMesh.
#include <vector>

#include <Eigen/Core>

#include "fdaqc/core/types.h"

namespace fdaqc {

struct TriMesh {
  Points2 vertices;                             ///< #V by 2
  Eigen::Matrix<int, Eigen::Dynamic, 3> faces;  ///< #F by 3, counter-clockwise
  std::vector<int> boundary_loop;      ///< boundary vertices in order, CCW; = the resampled outline
  std::vector<int> landmark_vertices;  ///< vertex index of each interior landmark, in order

  Eigen::Index n_vertices() const { return vertices.rows(); }
  Eigen::Index n_faces() const { return faces.rows(); }
};

/// Quality report of a mesh (docs/method.md §4).
struct MeshQuality {
  int n_vertices = 0;
  int n_faces = 0;
  double min_angle_deg = 0.0;
  double max_aspect_ratio = 0.0;  ///< longest edge / (2·sqrt(3)·inradius); 1 for equilateral
  double min_signed_area = 0.0;
  int iterations = 0;
};

}  // namespace fdaqc
