// FDA-QC morph frames and growth fields (morph/morph.h).
#include "fdaqc/morph/morph.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"
#include "fdaqc/qc/beltrami.h"
#include "fdaqc/qc/overlap_correction.h"

namespace fdaqc {

void MorphOptions::validate() const {
  if (steps < 1) throw InputError("morph: steps must be at least 1, got " + std::to_string(steps));
  if (!(truncate_to > 0.0 && truncate_to < 1.0))
    throw InputError("morph: truncate_to must lie in (0, 1), got " + std::to_string(truncate_to));
  if (!(boundary.closure_tolerance > 0.0) || boundary.closure_max_iterations < 1)
    throw InputError("morph: closure_tolerance must be > 0 and closure_max_iterations >= 1");
  if (untangle_rounds < 0)
    throw InputError("morph: untangle_rounds must be >= 0, got " + std::to_string(untangle_rounds));
}

bool MorphResult::bijective() const {
  for (const MorphFrame& f : frames)
    if (f.flipped_faces > 0 || !f.boundary_in_order) return false;
  return true;
}

MorphTransition growth_fields(const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces,
                              const Points2& from, const Points2& to) {
  if (from.rows() != to.rows())
    throw InputError("growth_fields: " + std::to_string(from.rows()) + " and " +
                     std::to_string(to.rows()) + " vertex positions");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MorphTransition t;
  t.area_change.resize(faces.rows());
  t.rotation_change.resize(faces.rows());
  double weight = 0.0, weighted = 0.0, rot_weight = 0.0, rot_sum = 0.0;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
    if (a < 0 || b < 0 || c < 0 || a >= from.rows() || b >= from.rows() || c >= from.rows())
      throw InputError("growth_fields: face " + std::to_string(f) + " has a bad vertex index");
    // Edge matrices E = [p_b - p_a, p_c - p_a] of the triangle before and after the step;
    // J = E_to · E_from⁻¹ is the affine map of one onto the other.
    Eigen::Matrix2d e0, e1;
    e0.col(0) = (from.row(b) - from.row(a)).transpose();
    e0.col(1) = (from.row(c) - from.row(a)).transpose();
    e1.col(0) = (to.row(b) - to.row(a)).transpose();
    e1.col(1) = (to.row(c) - to.row(a)).transpose();
    const double d0 = e0.determinant();
    if (!(std::abs(d0) > 0.0) || !std::isfinite(d0)) {
      t.area_change(f) = nan;
      t.rotation_change(f) = nan;
      ++t.inverted_faces;
      continue;
    }
    const Eigen::Matrix2d j = e1 * e0.inverse();
    const double det = j.determinant();
    t.area_change(f) = det;
    const double w = std::abs(0.5 * d0);
    weight += w;
    weighted += w * det;
    if (!(det > 0.0) || !std::isfinite(det)) {
      t.rotation_change(f) = nan;
      ++t.inverted_faces;
      continue;
    }
    // Polar decomposition J = R S of a 2×2 matrix with det J > 0: R is the rotation by
    // atan2(J21 - J12, J11 + J22) (J = [[a, b], [c, d]] = R S with S = Rᵀ J symmetric iff
    // sin φ (a + d) = cos φ (c - b)).
    const double phi = std::atan2(j(1, 0) - j(0, 1), j(0, 0) + j(1, 1));
    t.rotation_change(f) = phi;
    rot_weight += w;
    rot_sum += w * std::abs(phi);
  }
  t.weighted_area_change = weight > 0.0 ? weighted / weight : nan;
  t.mean_abs_rotation = rot_weight > 0.0 ? rot_sum / rot_weight : nan;
  return t;
}

namespace {

double shoelace(const Points2& p) {
  ClosedCurve c;
  c.points = p;
  return signed_area(c);
}

}  // namespace

MorphResult morph_frames(const TriMesh& mesh, const BeltramiField& mu, const BoundaryPath& path,
                         LbsSystems& systems, const MorphOptions& options) {
  options.validate();
  if (mu.size() != mesh.n_faces())
    throw InputError("morph: mu has " + std::to_string(mu.size()) + " values for " +
                     std::to_string(mesh.n_faces()) + " faces");
  if (static_cast<Eigen::Index>(mesh.boundary_loop.size()) != path.size())
    throw InputError("morph: the mesh boundary has " + std::to_string(mesh.boundary_loop.size()) +
                     " vertices but the boundary path " + std::to_string(path.size()) + " samples");
  if (&systems.mesh() != &mesh || systems.boundary_vertices() != mesh.boundary_loop)
    throw InputError(
        "morph: the LBS systems must belong to this mesh with its boundary loop as "
        "boundary vertices (make_lbs_systems)");

  MorphResult out;
  out.geodesic_angle = path.angle();
  // The map's μ, truncated where it cannot be scaled (flipped faces of the map).
  BeltramiField base = mu;
  for (Eigen::Index f = 0; f < base.size(); ++f) {
    if (!is_flipped(base(f))) continue;
    const double a = std::abs(base(f));
    base(f) = std::isfinite(a) ? options.truncate_to * base(f) / a : Complex(0.0, 0.0);
    ++out.truncated_faces;
  }
  if (out.truncated_faces > 0) {
    out.status = Status::kFallback;
    out.message = std::to_string(out.truncated_faces) +
                  " faces of the map are flipped; their mu was truncated, so tau = 1 does not "
                  "reproduce the map";
  }

  BeltramiSystem& system = systems.boundary_only();
  const FaceGradients& gradients = systems.gradients();
  const int k_steps = options.steps;
  BeltramiField mu_tau(base.size());
  out.frames.reserve(static_cast<size_t>(k_steps) + 1);
  for (int k = 0; k <= k_steps; ++k) {
    MorphFrame frame;
    frame.tau = static_cast<double>(k) / static_cast<double>(k_steps);
    const BoundaryFrame b = path.at(frame.tau);
    frame.boundary = b.points;
    frame.closure_iterations = b.closure_iterations;
    frame.closure_residual = b.closure_residual;
    mu_tau = frame.tau * base;
    frame.solve_status = system.solve(mu_tau, frame.boundary, frame.vertices);
    if (frame.solve_status != Status::kSuccess && out.status == Status::kSuccess) {
      out.status = frame.solve_status;
      out.message = "the LBS solve at tau = " + std::to_string(frame.tau) + " returned " +
                    to_string(frame.solve_status);
    }
    beltrami_coefficient(gradients, mesh.faces, frame.vertices, frame.mu);
    frame.flipped_faces = beltrami_stats(frame.mu).flipped;
    if (frame.flipped_faces > 0 && k > 0 && k < k_steps && options.untangle_rounds > 0) {
      Points2 candidate = frame.vertices;
      if (untangle_flipped_faces(mesh, mesh.boundary_loop, options.untangle_rounds, candidate) ==
          0) {
        BeltramiField mu_candidate;
        beltrami_coefficient(gradients, mesh.faces, candidate, mu_candidate);
        if (beltrami_stats(mu_candidate).flipped == 0) {
          frame.untangled_faces = frame.flipped_faces;
          frame.flipped_faces = 0;
          frame.vertices = std::move(candidate);
          frame.mu = std::move(mu_candidate);
        }
      }
    }
    frame.boundary_in_order = is_simple_ccw_polygon(frame.boundary);
    frame.area = signed_face_areas(frame.vertices, mesh.faces).sum();
    out.frames.push_back(std::move(frame));
  }
  out.transitions.reserve(static_cast<size_t>(k_steps));
  for (int k = 0; k < k_steps; ++k) {
    const MorphFrame& a = out.frames[static_cast<size_t>(k)];
    const MorphFrame& b = out.frames[static_cast<size_t>(k) + 1];
    MorphTransition t = growth_fields(mesh.faces, a.vertices, b.vertices);
    t.from = k;
    t.to = k + 1;
    t.outline_area_ratio = shoelace(b.boundary) / shoelace(a.boundary);
    out.transitions.push_back(std::move(t));
  }
  return out;
}

}  // namespace fdaqc
