// Template-based FDA-QC maps (template/template_maps.h).
#include "fdaqc/template/template_maps.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/stopwatch.h"
#include "fdaqc/pipeline/progress.h"

namespace fdaqc {

PreparedShape prepare_target(const Specimen& specimen, int n_samples, bool use_landmarks) {
  PreparedShape shape;
  shape.specimen = &specimen;
  try {
    shape.curve = prepare_srvf_curve(specimen.outline, n_samples);
  } catch (const InputError& e) {
    throw InputError("specimen '" + specimen.id + "': " + e.what());
  }
  shape.landmarks.resize(0, 2);
  if (use_landmarks && specimen.landmarks.size() > 0) {
    for (Eigen::Index k = 0; k < specimen.landmarks.size(); ++k) {
      const bool missing = k < static_cast<Eigen::Index>(specimen.landmarks.missing.size()) &&
                           specimen.landmarks.missing[static_cast<size_t>(k)];
      if (missing || !specimen.landmarks.points.row(k).allFinite())
        throw InputError("specimen '" + specimen.id + "': landmark " + std::to_string(k + 1) +
                         " is missing; a template map needs every landmark");
    }
    shape.landmarks = specimen.landmarks.points;
  }
  return shape;
}

namespace {

// Barycentric coordinates of p in triangle (a, b, c).
Eigen::Vector3d barycentric(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& p) {
  const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  if (std::abs(det) < 1e-300) return Eigen::Vector3d::Constant(-1e300);
  const double l1 = ((p - a).x() * (c - a).y() - (p - a).y() * (c - a).x()) / det;
  const double l2 = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / det;
  return {1.0 - l1 - l2, l1, l2};
}

// The point of the template mesh whose image under `mapped` is p: the face whose image contains
// p (the one with the largest smallest barycentric coordinate, so a point just outside every
// image, e.g. by a fold, goes to the nearest one).
Vec2 pull_back(const TriMesh& mesh, const Points2& mapped, const Vec2& p) {
  double best = -std::numeric_limits<double>::infinity();
  Vec2 out = Vec2::Zero();
  for (Eigen::Index f = 0; f < mesh.n_faces(); ++f) {
    const int i = mesh.faces(f, 0), j = mesh.faces(f, 1), k = mesh.faces(f, 2);
    const Eigen::Vector3d l = barycentric(mapped.row(i).transpose(), mapped.row(j).transpose(),
                                          mapped.row(k).transpose(), p);
    const double worst = l.minCoeff();
    if (worst > best) {
      best = worst;
      const Eigen::Vector3d c = l.cwiseMax(0.0) / l.cwiseMax(0.0).sum();
      out = c(0) * mesh.vertices.row(i).transpose() + c(1) * mesh.vertices.row(j).transpose() +
            c(2) * mesh.vertices.row(k).transpose();
      if (worst >= 0.0) break;
    }
  }
  return out;
}

}  // namespace

Points2 mean_landmarks(const Points2& mean_outline, const KarcherMean& mean,
                       const std::vector<PreparedShape>& shapes, const Mesher& mesher,
                       const BeltramiSolver& solver, int threads) {
  const int n = static_cast<int>(shapes.size());
  if (n == 0 || static_cast<int>(mean.shapes.size()) != n)
    throw InputError("mean landmarks: the Karcher mean does not belong to these shapes");
  const Eigen::Index l = shapes[0].landmarks.rows();
  for (int i = 0; i < n; ++i)
    if (shapes[i].landmarks.rows() != l || l == 0)
      throw InputError("specimen '" + shapes[i].specimen->id + "' has " +
                       std::to_string(shapes[i].landmarks.rows()) + " landmarks, specimen '" +
                       shapes[0].specimen->id + "' has " + std::to_string(l) +
                       ": a template needs the same landmarks on every specimen");
  ClosedCurve outline;
  outline.points = mean_outline;
  const MeshResult plain = mesher.mesh(outline, Points2(0, 2));
  std::vector<std::unique_ptr<LbsSystems>> systems(static_cast<size_t>(std::max(1, threads)));
  std::vector<Points2> pulled(static_cast<size_t>(n));
  const BeltramiField zero = BeltramiField::Zero(plain.mesh.n_faces());
  template_parallel_for(n, threads, [&](int i, int worker) {
    auto& sys = systems[static_cast<size_t>(worker)];
    if (!sys)
      sys = std::make_unique<LbsSystems>(plain.mesh, solver, plain.mesh.boundary_loop,
                                         std::vector<int>{});
    Points2 mapped;
    const Points2 targets = boundary_targets(mean.shapes[i].registration, shapes[i].curve);
    const Status status = sys->boundary_only().solve(zero, targets, mapped);
    if (status != Status::kSuccess)
      throw SolverError("mean landmarks: the boundary-only map onto specimen '" +
                        shapes[i].specimen->id + "' did not solve");
    Points2 p(l, 2);
    for (Eigen::Index k = 0; k < l; ++k)
      p.row(k) = pull_back(plain.mesh, mapped, shapes[i].landmarks.row(k).transpose()).transpose();
    pulled[static_cast<size_t>(i)] = p;
  });
  Points2 average = Points2::Zero(l, 2);
  for (const Points2& p : pulled) average += p / n;  // index order: thread-independent
  return average;
}

double landmark_change(const Points2& a, const Points2& b, double size) {
  if (a.rows() == 0 || a.rows() != b.rows() || !(size > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt((a - b).rowwise().squaredNorm().mean()) / size;
}

CollectionTemplate build_template(const std::vector<PreparedShape>& shapes,
                                  const CurveRegistrar& registrar, const Mesher& mesher,
                                  const BeltramiSolver& solver, KarcherOptions options,
                                  const TemplateLandmarkOptions& landmark_options) {
  std::vector<SrvfCurve> curves;
  curves.reserve(shapes.size());
  for (const PreparedShape& s : shapes) curves.push_back(s.curve);
  CollectionTemplate t;
  const bool landmarks = !shapes.empty() && shapes[0].landmarks.rows() > 0;
  // The mean landmarks iterate with the outline: pulled back onto every round's mean outline
  // through that round's registrations; the mean is converged when they also stop moving.
  Points2 current = landmark_options.previous;
  double size = 0.0;
  for (const PreparedShape& s : shapes) size += s.curve.length / static_cast<double>(shapes.size());
  if (landmarks) {
    options.companion_tolerance = landmark_options.tolerance;
    options.companion = [&](const KarcherIterate& it) {
      KarcherMean at;
      at.shapes = it.shapes;
      Points2 outline = it.mean.preshape.points * size;
      Vec2 centroid = Vec2::Zero();
      for (const PreparedShape& s : shapes)
        centroid += s.curve.centroid / static_cast<double>(shapes.size());
      outline.rowwise() += centroid.transpose();
      Points2 next = mean_landmarks(outline, at, shapes, mesher, solver, options.threads);
      const double change = landmark_change(next, current, size);
      if (landmark_options.on_update) landmark_options.on_update(current, next);
      current = std::move(next);
      return change;
    };
  }
  t.mean = karcher_mean(curves, registrar, options);
  t.specimen = std::make_unique<Specimen>();
  t.specimen->id = "template";
  t.specimen->source = "elastic Karcher mean";
  t.specimen->outline.points = t.mean.outline();
  if (landmarks) {
    // Those of the last round: at the mean returned, with its registrations.
    t.specimen->landmarks.points = current;
    t.specimen->landmarks.missing.assign(static_cast<size_t>(t.specimen->landmarks.size()), false);
  }
  // The template's samples are the mean's own (already arc-length samples): no resampling, so
  // sample i of the template is the point the Karcher registrations matched.
  t.shape.specimen = t.specimen.get();
  t.shape.curve = srvf_curve_from_samples(t.specimen->outline);
  t.shape.landmarks = landmarks ? t.specimen->landmarks.points : Points2(0, 2);
  const auto start = std::chrono::steady_clock::now();
  t.shape.mesh = mesher.mesh(t.shape.curve.original, t.shape.landmarks);
  t.shape.mesh_ms = ms_since(start);
  return t;
}

std::vector<TemplateMap> map_from_template(
    const CollectionTemplate& tmpl, const std::vector<PreparedShape>& shapes,
    const OverlapCorrector& corrector, const BeltramiSolver& solver, int threads,
    ProgressReporter* progress, const std::function<bool(int, TemplateMap&)>& reuse,
    const std::function<void(int, const TemplateMap&)>& on_map) {
  const int n = static_cast<int>(shapes.size());
  if (static_cast<int>(tmpl.mean.shapes.size()) != n)
    throw InputError("template maps: the template was built from " +
                     std::to_string(tmpl.mean.shapes.size()) + " shapes, " + std::to_string(n) +
                     " given");
  std::vector<TemplateMap> maps(static_cast<size_t>(n));
  std::vector<std::unique_ptr<LbsSystems>> systems(static_cast<size_t>(std::max(1, threads)));
  template_parallel_for(n, threads, [&](int i, int worker) {
    TemplateMap& m = maps[static_cast<size_t>(i)];
    m.registration = tmpl.mean.shapes[static_cast<size_t>(i)].registration;
    m.d_fda = m.registration.distance;
    if (reuse && reuse(i, m)) {
      if (progress) progress->advance();
      return;
    }
    auto& sys = systems[static_cast<size_t>(worker)];
    if (!sys) sys = std::make_unique<LbsSystems>(make_lbs_systems(tmpl.shape, solver));
    const auto start = std::chrono::steady_clock::now();
    const MapConstraints c = make_constraints(tmpl.shape, shapes[i], m.registration);
    m.map = corrector.correct(c, *sys);
    m.map_ms = ms_since(start);
    m.d_qc = m.map.mean_abs_mu;
    if (!std::isfinite(m.d_qc))
      throw SolverError("template map onto specimen '" + shapes[i].specimen->id +
                        "' gave a non-finite mean |mu|");
    if (on_map) on_map(i, m);
    if (progress) progress->advance();
  });
  return maps;
}

}  // namespace fdaqc
