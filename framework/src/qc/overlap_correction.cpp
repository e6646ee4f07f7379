#include "fdaqc/qc/overlap_correction.h"

#include <cmath>
#include <sstream>

#include "fdaqc/core/errors.h"
#include "fdaqc/qc/beltrami.h"

namespace fdaqc {

void truncate_beltrami(const BeltramiField& mu, double delta, bool smooth, BeltramiField& out) {
  if (!(delta > 0.0 && delta < 1.0))
    throw InputError("truncate_beltrami: delta must lie in (0, 1), got " + std::to_string(delta));
  out.resize(mu.size());
  double sum = 0.0;
  for (Eigen::Index t = 0; t < mu.size(); ++t) {
    Complex m = mu[t];
    if (is_flipped(m)) {
      const double a = std::abs(m);
      m = std::isfinite(a) ? delta * m / a : Complex(0.0, 0.0);
    }
    out[t] = m;
    sum += std::abs(m);
  }
  if (!smooth || mu.size() == 0) return;
  const double mean = sum / static_cast<double>(mu.size());
  for (Eigen::Index t = 0; t < out.size(); ++t) {
    const double a = std::abs(out[t]);
    if (a > 0.0) out[t] *= mean / a;
  }
}

Points2 stacked_targets(const MapConstraints& c) {
  if (static_cast<Eigen::Index>(c.boundary_vertices.size()) != c.boundary_targets.rows())
    throw InputError("MapConstraints: " + std::to_string(c.boundary_vertices.size()) +
                     " boundary vertices but " + std::to_string(c.boundary_targets.rows()) +
                     " boundary targets");
  if (static_cast<Eigen::Index>(c.landmark_vertices.size()) != c.landmark_targets.rows())
    throw InputError("MapConstraints: " + std::to_string(c.landmark_vertices.size()) +
                     " landmark vertices but " + std::to_string(c.landmark_targets.rows()) +
                     " landmark targets");
  Points2 v(c.boundary_targets.rows() + c.landmark_targets.rows(), 2);
  v.topRows(c.boundary_targets.rows()) = c.boundary_targets;
  v.bottomRows(c.landmark_targets.rows()) = c.landmark_targets;
  if (!v.allFinite()) throw InputError("MapConstraints: a target is not finite");
  return v;
}

void summarize_map(const MapConstraints& c, LbsSystems& systems, MapResult& r) {
  const TriMesh& mesh = systems.mesh();
  beltrami_coefficient(systems.gradients(), mesh.faces, r.mapped, r.mu);
  const BeltramiStats s = beltrami_stats(r.mu);
  r.flipped_faces = s.flipped;
  r.max_abs_mu = s.max_abs;
  r.mean_abs_mu = s.mean_abs;
  r.landmark_residuals.resize(static_cast<Eigen::Index>(c.landmark_vertices.size()));
  for (size_t k = 0; k < c.landmark_vertices.size(); ++k) {
    const auto ki = static_cast<Eigen::Index>(k);
    r.landmark_residuals[ki] =
        (r.mapped.row(c.landmark_vertices[k]) - c.landmark_targets.row(ki)).norm();
  }
  const std::vector<int>& loop =
      mesh.boundary_loop.empty() ? c.boundary_vertices : mesh.boundary_loop;
  Points2 image(static_cast<Eigen::Index>(loop.size()), 2);
  for (size_t k = 0; k < loop.size(); ++k)
    image.row(static_cast<Eigen::Index>(k)) = r.mapped.row(loop[k]);
  r.boundary_in_order = is_simple_ccw_polygon(image);
}

namespace {

CorrectionIteration log_entry(int iteration, const MapResult& r) {
  CorrectionIteration e;
  e.iteration = iteration;
  e.flipped_faces = r.flipped_faces;
  e.mean_abs_mu = r.mean_abs_mu;
  e.max_abs_mu = r.max_abs_mu;
  return e;
}

}  // namespace

MapResult correct_overlaps(const MapConstraints& c, LbsSystems& systems,
                           const CorrectionSettings& settings) {
  if (c.boundary_vertices != systems.boundary_vertices() ||
      c.landmark_vertices != systems.landmark_vertices())
    throw InputError(
        "correct_overlaps: the constraints' vertex sets differ from the prepared "
        "LbsSystems' (boundary then landmark vertices must match)");
  const Points2 values = stacked_targets(c);
  MapResult r;
  bool converged = true;
  BeltramiSystem& hard = systems.hard();
  const Eigen::Index nf = systems.mesh().n_faces();

  BeltramiField mu_solve = BeltramiField::Zero(nf);
  if (hard.solve(mu_solve, values, r.mapped) != Status::kSuccess) converged = false;
  summarize_map(c, systems, r);
  r.log.push_back(log_entry(0, r));

  if (r.flipped_faces == 0) {
    r.branch = "no_overlap";
  } else if (settings.max_iterations <= 0 && !settings.soft_fallback) {
    r.branch = "none";
  } else {
    for (int it = 1; it <= settings.max_iterations && r.flipped_faces > 0; ++it) {
      truncate_beltrami(r.mu, settings.delta, settings.smooth, mu_solve);
      if (hard.solve(mu_solve, values, r.mapped) != Status::kSuccess) converged = false;
      summarize_map(c, systems, r);
      r.iterations = it;
      r.log.push_back(log_entry(it, r));
    }
    if (r.flipped_faces == 0) {
      r.branch = "corrected";
    } else if (settings.soft_fallback && !c.landmark_vertices.empty()) {
      // Paper §3.1: relax to soft landmarks with the latest truncated μ of the last
      // landmark-matching map.
      truncate_beltrami(r.mu, settings.delta, settings.smooth, mu_solve);
      if (systems.boundary_only().solve(mu_solve, c.boundary_targets, r.mapped) != Status::kSuccess)
        converged = false;
      summarize_map(c, systems, r);
      r.log.push_back(log_entry(r.iterations + 1, r));
      r.branch = "fallback_soft_landmarks";
    } else {
      r.branch = "cap";
    }
  }

  std::ostringstream m;
  m << settings.name << ": " << r.branch << " after " << r.iterations << " iteration(s), "
    << r.flipped_faces << " flipped face(s)";
  if (r.branch == "fallback_soft_landmarks") {
    r.status = Status::kFallback;
    m << ", landmark residual max "
      << (r.landmark_residuals.size() ? r.landmark_residuals.maxCoeff() : 0.0) << " mean "
      << (r.landmark_residuals.size() ? r.landmark_residuals.mean() : 0.0);
  } else if (r.flipped_faces > 0) {
    r.status = Status::kNoConvergence;
  }
  if (!r.boundary_in_order) m << ", boundary image not a simple CCW loop";
  if (!converged) {
    if (r.status == Status::kSuccess) r.status = Status::kNoConvergence;
    m << ", an iterative solve did not reach its tolerance";
  }
  r.message = m.str();
  return r;
}

}  // namespace fdaqc
