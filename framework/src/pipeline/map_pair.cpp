#include "fdaqc/pipeline/map_pair.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "fdaqc/core/errors.h"
#include "fdaqc/core/stopwatch.h"

namespace fdaqc {

PreparedShape prepare_shape(const Specimen& specimen, int n_samples, const Mesher& mesher,
                            bool use_landmarks) {
  PreparedShape shape;
  shape.specimen = &specimen;
  validate_outline(specimen.outline, "specimen '" + specimen.id + "'");
  shape.curve = prepare_srvf_curve(specimen.outline, n_samples);
  if (is_self_intersecting(shape.curve.original))
    throw InputError("specimen '" + specimen.id + "': outline is self-intersecting after " +
                     "resampling to " + std::to_string(n_samples) + " points");
  shape.landmarks.resize(0, 2);
  if (use_landmarks && specimen.landmarks.size() > 0) {
    for (Eigen::Index k = 0; k < specimen.landmarks.size(); ++k) {
      const bool missing = k < static_cast<Eigen::Index>(specimen.landmarks.missing.size()) &&
                           specimen.landmarks.missing[static_cast<size_t>(k)];
      if (missing || !specimen.landmarks.points.row(k).allFinite())
        throw InputError("specimen '" + specimen.id + "': landmark " + std::to_string(k + 1) +
                         " is missing; a QC map needs every landmark");
    }
    shape.landmarks = specimen.landmarks.points;
  }
  if (use_landmarks) shape.boundary_landmarks = boundary_arc_parameters(specimen, shape.curve);
  const auto start = std::chrono::steady_clock::now();
  try {
    shape.mesh = mesher.mesh(shape.curve.original, shape.landmarks);
  } catch (const InputError& e) {
    throw InputError("specimen '" + specimen.id + "': " + e.what());
  }
  const TriMesh& mesh = shape.mesh.mesh;
  // The QC map solves for the free vertices; a mesh made of fixed points only has none.
  const auto fixed =
      static_cast<Eigen::Index>(mesh.boundary_loop.size() + mesh.landmark_vertices.size());
  if (mesh.n_vertices() <= fixed) {
    const double area = std::abs(signed_area(shape.curve.original));
    const double len = perimeter(shape.curve.original);
    std::ostringstream msg;
    msg.precision(3);
    msg << "specimen '" << specimen.id << "': the outline is too thin to map at " << n_samples
        << " boundary samples: its mesh has no interior vertex (4*pi*area/perimeter^2 = "
        << 4.0 * M_PI * area / (len * len) << ", a sliver); use more dataset.n_samples";
    throw InputError(msg.str());
  }
  shape.mesh_ms = ms_since(start);
  return shape;
}

std::vector<double> boundary_arc_parameters(const Specimen& specimen, const SrvfCurve& curve) {
  std::vector<double> out;
  const Points2& b = specimen.boundary_landmarks;
  for (Eigen::Index k = 0; k < b.rows(); ++k)
    out.push_back(arc_parameter_of_point(
        curve.outline, b.row(k).transpose(), std::numeric_limits<double>::infinity(),
        "specimen '" + specimen.id + "': boundary landmark " + std::to_string(k + 1)));
  return out;
}

RegistrationResult register_specimens(const CurveRegistrar& registrar, const Specimen& source,
                                      const SrvfCurve& source_curve,
                                      const std::vector<double>& source_landmarks,
                                      const Specimen& target, const SrvfCurve& target_curve,
                                      const std::vector<double>& target_landmarks) {
  const std::string who = "registration of '" + source.id + "' onto '" + target.id + "'";
  if (source_landmarks.size() != target_landmarks.size())
    throw InputError(who + ": specimen '" + source.id + "' has " +
                     std::to_string(source_landmarks.size()) + " boundary landmarks but '" +
                     target.id + "' has " + std::to_string(target_landmarks.size()));
  if (source_landmarks.empty()) return registrar.register_pair(source_curve, target_curve);
  BoundaryLandmarks lm;
  lm.source = source_landmarks;
  lm.target = target_landmarks;
  return registrar.register_constrained(source_curve, target_curve, lm, who);
}

Points2 boundary_targets(const RegistrationResult& registration, const SrvfCurve& target) {
  const Eigen::VectorXd u = registration.correspondence_at_samples();
  const Points2& p = target.original.points;
  const Eigen::Index n = p.rows();
  Points2 out(u.size(), 2);
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    // The SRVF model puts target sample j at parameter j/N and is linear in between.
    const double x = u(i) * static_cast<double>(n);
    const double fl = std::floor(x);
    const double w = x - fl;
    const Eigen::Index j = static_cast<Eigen::Index>(fl) % n;
    out.row(i) = (1.0 - w) * p.row(j) + w * p.row((j + 1) % n);
  }
  return out;
}

MapConstraints make_constraints(const PreparedShape& source, const PreparedShape& target,
                                const RegistrationResult& registration) {
  MapConstraints c;
  c.boundary_vertices = source.mesh.mesh.boundary_loop;
  c.boundary_targets = boundary_targets(registration, target.curve);
  if (static_cast<Eigen::Index>(c.boundary_vertices.size()) != c.boundary_targets.rows())
    throw InputError("specimen '" + source.specimen->id +
                     "': mesh boundary and outline samples differ in number");
  if (source.landmarks.rows() != target.landmarks.rows())
    throw InputError("specimens '" + source.specimen->id + "' and '" + target.specimen->id +
                     "' have " + std::to_string(source.landmarks.rows()) + " and " +
                     std::to_string(target.landmarks.rows()) + " landmarks");
  c.landmark_vertices = source.mesh.mesh.landmark_vertices;
  c.landmark_targets = target.landmarks;
  return c;
}

PairMapping map_registered_pair(const PreparedShape& source, const PreparedShape& target,
                                RegistrationResult registration, const OverlapCorrector& corrector,
                                LbsSystems& systems) {
  PairMapping out;
  out.registration = std::move(registration);
  if (!std::isfinite(out.registration.distance))
    throw SolverError("registration of '" + source.specimen->id + "' onto '" + target.specimen->id +
                      "' gave a non-finite distance");
  const auto start = std::chrono::steady_clock::now();
  const MapConstraints constraints = make_constraints(source, target, out.registration);
  out.map = corrector.correct(constraints, systems);
  out.timings.map_ms = ms_since(start);
  if (!std::isfinite(out.map.mean_abs_mu))
    throw SolverError("QC map of '" + source.specimen->id + "' onto '" + target.specimen->id +
                      "' gave a non-finite mean |mu|");
  return out;
}

LbsSystems make_lbs_systems(const PreparedShape& source, const BeltramiSolver& solver) {
  return LbsSystems(source.mesh.mesh, solver, source.mesh.mesh.boundary_loop,
                    source.mesh.mesh.landmark_vertices);
}

RegistrationResult register_prepared(const PreparedShape& source, const PreparedShape& target,
                                     const CurveRegistrar& registrar) {
  // Without boundary landmarks the specimens are not looked at (only named in errors).
  if (source.boundary_landmarks.empty() && target.boundary_landmarks.empty())
    return registrar.register_pair(source.curve, target.curve);
  return register_specimens(registrar, *source.specimen, source.curve, source.boundary_landmarks,
                            *target.specimen, target.curve, target.boundary_landmarks);
}

PairMapping map_pair(const PreparedShape& source, const PreparedShape& target,
                     const CurveRegistrar& registrar, const OverlapCorrector& corrector,
                     LbsSystems& systems) {
  PairMapping out;
  auto start = std::chrono::steady_clock::now();
  out.registration = register_prepared(source, target, registrar);
  out.timings.registration_ms = ms_since(start);
  if (!std::isfinite(out.registration.distance))
    throw SolverError("registration of '" + source.specimen->id + "' onto '" + target.specimen->id +
                      "' gave a non-finite distance");
  start = std::chrono::steady_clock::now();
  const MapConstraints constraints = make_constraints(source, target, out.registration);
  out.map = corrector.correct(constraints, systems);
  out.timings.map_ms = ms_since(start);
  if (!std::isfinite(out.map.mean_abs_mu))
    throw SolverError("QC map of '" + source.specimen->id + "' onto '" + target.specimen->id +
                      "' gave a non-finite mean |mu|");
  return out;
}

}  // namespace fdaqc
