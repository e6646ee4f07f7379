// The one translation unit that includes CGAL (it is heavy to compile): the constrained
// Delaunay triangulation used by distmesh and the `cgal_delaunay` Mesh_2 mesher.
#include "plugins/meshers/cgal_delaunay.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_no_edge_refinement_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/lloyd_optimize_mesh_2.h>

#include <algorithm>
#include <cmath>
#include <list>
#include <set>
#include <vector>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"
#include "plugins/meshers/mesher_common.h"

namespace fdaqc {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

/// Vertex info: 1-based index into the output vertices, 0 = not assigned yet (CGAL
/// default-constructs the info, so the in-class initialiser applies).
struct VertexIndex {
  int value = 0;
};

// Plain CDT with an int per vertex (index into the input points) for distmesh.
using InfoVb = CGAL::Triangulation_vertex_base_with_info_2<VertexIndex, K>;
using PlainFb =
    CGAL::Constrained_triangulation_face_base_2<K,
                                                CGAL::Triangulation_face_base_with_info_2<int, K>>;
using PlainTds = CGAL::Triangulation_data_structure_2<InfoVb, PlainFb>;
using PlainCdt =
    CGAL::Constrained_Delaunay_triangulation_2<K, PlainTds, CGAL::Exact_predicates_tag>;

// Mesh_2 CDT (vertex/face bases needed by the mesher and Lloyd).
using MeshVb0 = CGAL::Triangulation_vertex_base_with_info_2<VertexIndex, K>;
using MeshVb = CGAL::Delaunay_mesh_vertex_base_2<K, MeshVb0>;
using MeshFb = CGAL::Delaunay_mesh_face_base_2<K>;
using MeshTds = CGAL::Triangulation_data_structure_2<MeshVb, MeshFb>;
using MeshCdt = CGAL::Constrained_Delaunay_triangulation_2<K, MeshTds, CGAL::Exact_predicates_tag>;
using SizeCriteria = CGAL::Delaunay_mesh_size_criteria_2<MeshCdt>;

/// Size + shape criteria that never ask for a Steiner point that could encroach the outline:
/// a bad face whose circumcenter lies within `clearance` (> half the longest outline edge) of
/// the outline is accepted. Delaunay_mesher_no_edge_refinement_2 cannot split constrained edges,
/// so without this it would revisit such faces forever.
class OutlineSafeCriteria : public SizeCriteria {
 public:
  OutlineSafeCriteria(double shape, double size, const Points2* outline, double clearance)
      : CGAL::Delaunay_mesh_criteria_2<MeshCdt>(shape),
        SizeCriteria(shape, size),
        outline_(outline),
        clearance_(clearance) {}

  class Is_bad : public SizeCriteria::Is_bad {
   public:
    Is_bad(double shape, double size, const Geom_traits& traits, const Points2* outline,
           double clearance)
        : SizeCriteria::Is_bad(shape, size, traits), outline_(outline), clearance_(clearance) {}
    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      return SizeCriteria::Is_bad::operator()(q);
    }
    CGAL::Mesh_2::Face_badness operator()(const MeshCdt::Face_handle& fh, Quality& q) const {
      const CGAL::Mesh_2::Face_badness b = SizeCriteria::Is_bad::operator()(fh, q);
      if (b == CGAL::Mesh_2::NOT_BAD) return b;
      const K::Point_2 c = CGAL::circumcenter(fh->vertex(0)->point(), fh->vertex(1)->point(),
                                              fh->vertex(2)->point());
      if (polygon_signed_distance(*outline_, Vec2(c.x(), c.y())) > -clearance_)
        return CGAL::Mesh_2::NOT_BAD;
      return b;
    }

   private:
    const Points2* outline_;
    double clearance_;
  };

  Is_bad is_bad_object() const {
    return Is_bad(this->bound(), this->size_bound(), this->traits, outline_, clearance_);
  }

 private:
  const Points2* outline_;
  double clearance_;
};

/// Marks faces inside the outline: flood fill from the infinite face, crossing constraints
/// flips inside/outside (the CGAL "nesting level" recipe, one level for a simple outline).
template <class Cdt, class SetInside>
void mark_inside(const Cdt& cdt, SetInside set_inside) {
  std::vector<typename Cdt::Face_handle> stack{cdt.infinite_face()};
  std::vector<typename Cdt::Face_handle> next;
  std::set<typename Cdt::Face_handle> seen{cdt.infinite_face()};
  bool inside = false;
  while (!stack.empty()) {
    next.clear();
    while (!stack.empty()) {
      auto f = stack.back();
      stack.pop_back();
      set_inside(f, inside);
      for (int i = 0; i < 3; ++i) {
        auto n = f->neighbor(i);
        if (seen.count(n)) continue;
        if (cdt.is_constrained(typename Cdt::Edge(f, i))) {
          next.push_back(n);
        } else {
          seen.insert(n);
          stack.push_back(n);
        }
      }
    }
    for (auto f : next)
      if (!seen.count(f)) {
        seen.insert(f);
        stack.push_back(f);
      }
    inside = !inside;
  }
}

}  // namespace

namespace meshing {

Eigen::Matrix<int, Eigen::Dynamic, 3> constrained_delaunay(const Points2& points, int n_boundary) {
  PlainCdt cdt;
  std::vector<PlainCdt::Vertex_handle> handles(static_cast<size_t>(points.rows()));
  PlainCdt::Face_handle hint;
  for (Eigen::Index k = 0; k < points.rows(); ++k) {
    auto v = cdt.insert(K::Point_2(points(k, 0), points(k, 1)), hint);
    if (v->info().value != 0)
      throw SolverError("constrained_delaunay: point " + std::to_string(k) +
                        " coincides with point " + std::to_string(v->info().value - 1));
    v->info().value = static_cast<int>(k) + 1;  // 1-based while inserting so 0 means "new"
    handles[static_cast<size_t>(k)] = v;
    hint = v->face();
  }
  for (int i = 0; i < n_boundary; ++i)
    cdt.insert_constraint(handles[static_cast<size_t>(i)],
                          handles[static_cast<size_t>((i + 1) % n_boundary)]);
  if (static_cast<Eigen::Index>(cdt.number_of_vertices()) != points.rows())
    throw SolverError("constrained_delaunay: the outline constraints intersect");
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = 0;
  mark_inside(cdt, [](PlainCdt::Face_handle f, bool inside) { f->info() = inside ? 1 : 0; });
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(cdt.number_of_faces());
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info() == 1)
      faces.emplace_back(f->vertex(0)->info().value - 1, f->vertex(1)->info().value - 1,
                         f->vertex(2)->info().value - 1);
  Eigen::Matrix<int, Eigen::Dynamic, 3> out(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t t = 0; t < faces.size(); ++t) out.row(static_cast<Eigen::Index>(t)) = faces[t];
  return out;
}

}  // namespace meshing

CgalDelaunay::CgalDelaunay(const Options& options) : options_(options) {
  config::validate_options(options_, "cgal_delaunay");
}

MeshResult CgalDelaunay::mesh(const ClosedCurve& boundary, const Points2& interior) const {
  meshing::validate_input(boundary, interior);
  const auto nb = static_cast<int>(boundary.size());
  const auto nl = static_cast<int>(interior.rows());
  double h = options_.target_edge_length > 0.0 ? options_.target_edge_length
                                               : meshing::mean_edge_length(boundary.points);
  if (options_.target_vertices > 0)
    h = std::sqrt(2.0 * signed_area(boundary) / (std::sqrt(3.0) * options_.target_vertices));

  MeshCdt cdt;
  std::vector<MeshCdt::Vertex_handle> handles;
  for (int i = 0; i < nb; ++i) {
    handles.push_back(cdt.insert(K::Point_2(boundary.points(i, 0), boundary.points(i, 1))));
    handles.back()->info().value = i + 1;
  }
  for (int i = 0; i < nb; ++i) cdt.insert_constraint(handles[i], handles[(i + 1) % nb]);
  std::vector<MeshCdt::Vertex_handle> landmarks;
  for (int k = 0; k < nl; ++k) {
    landmarks.push_back(cdt.insert(K::Point_2(interior(k, 0), interior(k, 1))));
    landmarks.back()->info().value = nb + k + 1;
  }
  if (static_cast<int>(cdt.number_of_vertices()) != nb + nl)
    throw InputError("cgal_delaunay: the outline or landmarks overlap");
  // Narrow parts: free seeds along their middle (Steiner points like the refinement's).
  const Points2 seeds =
      meshing::narrow_part_seeds(boundary.points, interior, h, options_.narrow_width);
  for (Eigen::Index k = 0; k < seeds.rows(); ++k) cdt.insert(K::Point_2(seeds(k, 0), seeds(k, 1)));

  // Shape bound B = sin²(θ_min) on the squared minimum sine (CGAL's Delaunay_mesh_criteria_2;
  // its default 0.125 is θ_min ≈ 20.7°).
  const double theta = options_.min_angle_deg * 3.14159265358979323846 / 180.0;
  const double shape = std::sin(theta) * std::sin(theta);
  double longest = 0.0;
  for (int i = 0; i < nb; ++i)
    longest =
        std::max(longest, (boundary.points.row((i + 1) % nb) - boundary.points.row(i)).norm());
  CGAL::Delaunay_mesher_no_edge_refinement_2<MeshCdt, OutlineSafeCriteria> mesher(
      cdt, OutlineSafeCriteria(shape, options_.size_factor * h, &boundary.points, 0.51 * longest));
  std::list<K::Point_2> no_seeds;
  mesher.set_seeds(no_seeds.begin(), no_seeds.end());  // domain = inside of the constraints
  mesher.refine_mesh();

  if (options_.lloyd_iterations > 0) {
    // Lloyd moves only vertices without incident constraints: pin each landmark by a
    // constraint edge to one neighbour (the edge is already in the triangulation).
    for (auto v : landmarks) {
      auto c = cdt.incident_vertices(v), done = c;
      do {
        if (!cdt.is_infinite(c)) {
          cdt.insert_constraint(v, c);
          break;
        }
      } while (++c != done);
    }
    CGAL::lloyd_optimize_mesh_2(cdt,
                                CGAL::parameters::max_iteration_number = options_.lloyd_iterations);
  }

  // Vertices: fixed points keep 1-based infos 1..nb+nl; Steiner points follow in lexicographic
  // (x, y) order, so the output does not depend on CGAL's container (memory) order.
  std::vector<MeshCdt::Vertex_handle> steiner;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    if (v->info().value == 0) steiner.push_back(v);
  std::sort(steiner.begin(), steiner.end(), [](MeshCdt::Vertex_handle a, MeshCdt::Vertex_handle b) {
    return a->point() < b->point();
  });
  int next = nb + nl + 1;
  for (auto v : steiner) v->info().value = next++;
  Points2 vertices(next - 1, 2);
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    vertices.row(v->info().value - 1) << v->point().x(), v->point().y();
  // Fixed points are exact copies of the input (CGAL stores the doubles given).
  for (int i = 0; i < nb; ++i) vertices.row(i) = boundary.points.row(i);
  for (int k = 0; k < nl; ++k) vertices.row(nb + k) = interior.row(k);

  std::vector<Eigen::Vector3i> faces;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain())
      faces.emplace_back(f->vertex(0)->info().value - 1, f->vertex(1)->info().value - 1,
                         f->vertex(2)->info().value - 1);
  // Canonical face order: rotate each face to start at its smallest index (keeps CCW), sort.
  for (auto& f : faces) {
    while (f[0] > f[1] || f[0] > f[2]) f = Eigen::Vector3i(f[1], f[2], f[0]);
  }
  std::sort(faces.begin(), faces.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  Eigen::Matrix<int, Eigen::Dynamic, 3> fm(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t t = 0; t < faces.size(); ++t) fm.row(static_cast<Eigen::Index>(t)) = faces[t];
  if (options_.split_pinned_faces) meshing::split_pinned_faces(vertices, fm, nb + nl);
  return meshing::finish_mesh(std::move(vertices), std::move(fm), nb, nl, 0);
}

}  // namespace fdaqc
