// Template-based FDA-QC (template/*.h, docs/template.md): known answers for the elastic Karcher
// mean, the template maps and the morphospace.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>

#include "fdaqc/config/run_config.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/pipeline/morph_pair.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/template/karcher_mean.h"
#include "fdaqc/template/morphospace.h"
#include "fdaqc/template/template_maps.h"
#include "plugins/register_builtin.h"

namespace {

using fdaqc::Points2;

struct Plugins {
  fdaqc::LoadedConfig loaded = fdaqc::parse_run_config("", "<test>", ".", {});
  fdaqc::ResolvedPipeline p = fdaqc::resolve_pipeline(loaded, fdaqc::builtin_registries());
};

// A smooth, asymmetric closed curve r(t) = 1 + a2 cos 2t + a3 sin 3t, sampled at t = w(s_k) for
// M uniform s_k: w re-parameterises it (w(s) = s + c sin s keeps it monotone for |c| < 1).
fdaqc::ClosedCurve blob(double a2, double a3, int m = 400, double reparam = 0.0, int start = 0,
                        double angle = 0.0, double scale = 1.0, fdaqc::Vec2 shift = {0, 0}) {
  fdaqc::ClosedCurve c;
  c.points.resize(m, 2);
  for (int k = 0; k < m; ++k) {
    const double s = 2.0 * M_PI * ((k + start) % m) / m;
    const double t = s + reparam * std::sin(s);
    const double r = 1.0 + a2 * std::cos(2 * t) + a3 * std::sin(3 * t);
    const double x = r * std::cos(t), y = r * std::sin(t);
    c.points(k, 0) = scale * (std::cos(angle) * x - std::sin(angle) * y) + shift.x();
    c.points(k, 1) = scale * (std::sin(angle) * x + std::cos(angle) * y) + shift.y();
  }
  return c;
}

constexpr int kSamples = 100;

}  // namespace

TEST_CASE("the Karcher mean of similar, re-started, re-parameterised copies is the shape",
          "[template]") {
  Plugins plugins;
  const fdaqc::SrvfCurve shape = fdaqc::prepare_srvf_curve(blob(0.2, 0.1), kSamples);
  std::vector<fdaqc::SrvfCurve> copies;
  copies.push_back(
      fdaqc::prepare_srvf_curve(blob(0.2, 0.1, 400, 0.3, 37, 0.8, 2.5, {3, -1}), kSamples));
  copies.push_back(
      fdaqc::prepare_srvf_curve(blob(0.2, 0.1, 400, -0.2, 211, -1.9, 0.4, {-5, 2}), kSamples));
  copies.push_back(
      fdaqc::prepare_srvf_curve(blob(0.2, 0.1, 400, 0.1, 305, 2.7, 1.3, {0, 7}), kSamples));
  fdaqc::KarcherOptions options;
  const fdaqc::KarcherMean mean = fdaqc::karcher_mean(copies, *plugins.p.registrar, options);
  for (double g : mean.gradient_history) UNSCOPED_INFO("gradient " << g);
  CHECK(mean.converged);
  const double d = plugins.p.registrar->register_pair(mean.mean, shape).distance;
  INFO("d_FDA(mean, shape) = " << d << ", iterations " << mean.iterations << ", noise floor "
                               << mean.noise_floor);
  CHECK(d <= 1e-3);
  // The gradient's noise floor (the copies sampled half a sample later) is of the order of the
  // registrar's floor for one shape sampled at two start points, d_FDA ≈ 1.3e-3 at 100 samples
  // (measured 1.1e-3), far below the gradient of the first round.
  CHECK(mean.noise_floor > 0.0);
  CHECK(mean.noise_floor < 3e-3);
  // Collection size and position: the mean length and centroid of the copies.
  CHECK(mean.mean_length == Approx((copies[0].length + copies[1].length + copies[2].length) / 3));
}

TEST_CASE("the Karcher mean of two shapes is the midpoint of their geodesic", "[template]") {
  Plugins plugins;
  const fdaqc::SrvfCurve a = fdaqc::prepare_srvf_curve(blob(0.25, 0.0), kSamples);
  const fdaqc::SrvfCurve b =
      fdaqc::prepare_srvf_curve(blob(0.0, 0.2, 400, 0.0, 50, 1.0, 3.0, {2, 2}), kSamples);
  const fdaqc::KarcherMean mean = fdaqc::karcher_mean({a, b}, *plugins.p.registrar);
  for (double g : mean.gradient_history) UNSCOPED_INFO("gradient " << g);
  // The DP registrations leave a gradient of a few 1e-3 here (their noise floor): the iteration
  // ends there, or when no step lowers the cost.
  INFO("noise floor " << mean.noise_floor << " gradient " << mean.gradient_norm);
  CHECK((mean.converged || mean.at_noise_floor || mean.stalled));
  CHECK(std::isfinite(mean.noise_floor));
  CHECK(mean.iterations >= 1);
  // The morph's boundary at τ = 0.5 (morph/boundary_path.h) of the registered pair a → b.
  const fdaqc::RegistrationResult r = plugins.p.registrar->register_pair(a, b);
  const fdaqc::BoundaryPath path(a, fdaqc::boundary_targets(r, b), r.rotation);
  const fdaqc::SrvfCurve mid =
      fdaqc::prepare_srvf_curve(fdaqc::ClosedCurve{path.at(0.5).points}, kSamples);
  const double d_mid = plugins.p.registrar->register_pair(mean.mean, mid).distance;
  const double d_a = plugins.p.registrar->register_pair(mean.mean, a).distance;
  const double d_b = plugins.p.registrar->register_pair(mean.mean, b).distance;
  INFO("theta " << path.angle() << " d(mean, mid) " << d_mid << " d(mean,a) " << d_a
                << " d(mean,b) " << d_b << " iterations " << mean.iterations);
  CHECK(d_mid <= 0.05 * path.angle());
  CHECK(d_a == Approx(d_b).margin(0.05 * path.angle()));
  CHECK(d_a + d_b == Approx(path.angle()).margin(0.05 * path.angle()));
}

TEST_CASE("the Karcher mean is the same for 1 and 2 threads", "[template]") {
  Plugins plugins;
  std::vector<fdaqc::SrvfCurve> shapes;
  for (int k = 0; k < 5; ++k)
    shapes.push_back(fdaqc::prepare_srvf_curve(
        blob(0.05 * k, 0.2 - 0.03 * k, 400, 0.0, 17 * k, 0.5 * k), kSamples));
  fdaqc::KarcherOptions one, two;
  two.threads = 2;
  const fdaqc::KarcherMean m1 = fdaqc::karcher_mean(shapes, *plugins.p.registrar, one);
  const fdaqc::KarcherMean m2 = fdaqc::karcher_mean(shapes, *plugins.p.registrar, two);
  CHECK(m1.iterations == m2.iterations);
  CHECK((m1.mean.q - m2.mean.q).cwiseAbs().maxCoeff() == 0.0);
  for (size_t i = 0; i < shapes.size(); ++i)
    CHECK((m1.shapes[i].velocity - m2.shapes[i].velocity).cwiseAbs().maxCoeff() == 0.0);
}

namespace {

// Specimens with the given outlines (ids s0, s1, ...), prepared as template-map targets.
struct Collection {
  std::vector<fdaqc::Specimen> specimens;
  std::vector<fdaqc::PreparedShape> shapes;
  explicit Collection(const std::vector<fdaqc::ClosedCurve>& outlines) {
    specimens.resize(outlines.size());
    for (size_t i = 0; i < outlines.size(); ++i) {
      specimens[i].id = "s" + std::to_string(i);
      specimens[i].outline = outlines[i];
    }
    for (const fdaqc::Specimen& s : specimens)
      shapes.push_back(fdaqc::prepare_target(s, kSamples, false));
  }
};

}  // namespace

TEST_CASE("template maps of similar copies are conformal (mean |mu| about 0)", "[template]") {
  Plugins plugins;
  const Collection c({blob(0.2, 0.1, 400, 0.0, 0, 0.0, 1.0),
                      blob(0.2, 0.1, 400, 0.0, 90, 1.2, 2.0, {4, 1}),
                      blob(0.2, 0.1, 400, 0.0, 250, -2.0, 0.7, {-3, 0})});
  const fdaqc::ResolvedPipeline& p = plugins.p;
  const fdaqc::CollectionTemplate t =
      fdaqc::build_template(c.shapes, *p.registrar, *p.mesher, *p.beltrami_solver, {});
  const std::vector<fdaqc::TemplateMap> maps =
      fdaqc::map_from_template(t, c.shapes, *p.overlap_corrector, *p.beltrami_solver, 1);
  REQUIRE(maps.size() == 3);
  for (const fdaqc::TemplateMap& m : maps) {
    INFO("d_FDA " << m.d_fda << " d_QC " << m.d_qc);
    CHECK(m.map.mu.size() == t.shape.mesh.mesh.n_faces());
    // The registrar's floor for one shape sampled at two start points (100 samples): ~1.3e-3.
    CHECK(m.d_fda < 5e-3);
    CHECK(m.d_qc < 0.01);
    CHECK(m.map.bijective());
  }
}

TEST_CASE("a family varying along one mode has one dominant principal component", "[template]") {
  Plugins plugins;
  std::vector<fdaqc::ClosedCurve> outlines;
  for (int k = 0; k < 7; ++k)
    outlines.push_back(blob(0.03 * k, 0.1, 400, 0.0, 13 * k, 0.3 * k, 1.0 + 0.1 * k));
  const Collection c(outlines);
  const fdaqc::ResolvedPipeline& p = plugins.p;
  const fdaqc::CollectionTemplate t =
      fdaqc::build_template(c.shapes, *p.registrar, *p.mesher, *p.beltrami_solver, {});
  const std::vector<fdaqc::TemplateMap> maps =
      fdaqc::map_from_template(t, c.shapes, *p.overlap_corrector, *p.beltrami_solver, 2);
  const fdaqc::Morphospace space = fdaqc::build_morphospace(t, maps, {});
  INFO("boundary PC1 " << space.boundary.ratio(0) << " interior PC1 " << space.interior.ratio(0)
                       << " joint PC1 " << space.joint.ratio(0));
  CHECK(space.boundary.ratio(0) >= 0.95);
  CHECK(space.interior.ratio(0) >= 0.95);
  CHECK(space.joint.ratio(0) >= 0.95);
  // PC1 scores are monotone in the mode parameter (up to the sign of the component).
  const Eigen::VectorXd s = space.joint.scores.col(0);
  const double sign = s(6) > s(0) ? 1.0 : -1.0;
  for (int k = 1; k < 7; ++k) CHECK(sign * s(k) > sign * s(k - 1));
  // The mean moved by 0 sd is the template itself.
  fdaqc::LbsSystems systems = fdaqc::make_lbs_systems(t.shape, *p.beltrami_solver);
  const fdaqc::ReconstructedShape r0 =
      fdaqc::reconstruct_shape(t, fdaqc::along_component(space, 0, 0.0), systems);
  CHECK(r0.status == fdaqc::Status::kSuccess);
}

TEST_CASE("principal components of a known matrix", "[template]") {
  // Points on a line through (1, 2) along (3, 4)/5 plus nothing else: one component, the line.
  Eigen::MatrixXd x(4, 2);
  for (int i = 0; i < 4; ++i) x.row(i) << 1 + 0.6 * (i - 1.5), 2 + 0.8 * (i - 1.5);
  const fdaqc::Pca p = fdaqc::principal_components(x, 5);
  REQUIRE(p.variance.size() == 1);
  CHECK(p.ratio(0) == Approx(1.0));
  CHECK(std::abs(p.loadings(0, 0)) == Approx(0.6));
  CHECK(std::abs(p.loadings(1, 0)) == Approx(0.8));
  CHECK(p.variance(0) == Approx((1.5 * 1.5 * 2 + 0.5 * 0.5 * 2) / 3.0));
  CHECK_THROWS_AS(fdaqc::principal_components(Eigen::MatrixXd(1, 3), 2), fdaqc::InputError);
}

namespace {

// Least-squares similarity z ↦ a z + b (complex a) taking `from` onto `to` (rows matched).
Points2 apply_fitted_similarity(const Points2& from, const Points2& to, const Points2& points) {
  using C = std::complex<double>;
  C mf = 0, mt = 0;
  for (Eigen::Index i = 0; i < from.rows(); ++i) {
    mf += C(from(i, 0), from(i, 1)) / static_cast<double>(from.rows());
    mt += C(to(i, 0), to(i, 1)) / static_cast<double>(to.rows());
  }
  C num = 0;
  double den = 0;
  for (Eigen::Index i = 0; i < from.rows(); ++i) {
    const C f = C(from(i, 0), from(i, 1)) - mf, t = C(to(i, 0), to(i, 1)) - mt;
    num += std::conj(f) * t;
    den += std::norm(f);
  }
  const C a = num / den;
  Points2 out(points.rows(), 2);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const C z = a * (C(points(i, 0), points(i, 1)) - mf) + mt;
    out.row(i) << z.real(), z.imag();
  }
  return out;
}

}  // namespace

TEST_CASE("the mean landmarks of similar copies of a landmarked shape are its landmarks",
          "[template]") {
  Plugins plugins;
  const fdaqc::ResolvedPipeline& p = plugins.p;
  // Landmarks inside blob(0.2, 0.1) (its radius is at least 0.7), carried with every copy.
  Points2 landmarks(4, 2);
  landmarks << 0.3, 0.1, -0.25, 0.3, 0.05, -0.4, -0.35, -0.2;
  struct Copy {
    double reparam, angle, scale;
    fdaqc::Vec2 shift;
    int start;
  };
  const std::vector<Copy> copies = {{0.0, 0.0, 1.0, {0, 0}, 0},
                                    {0.25, 1.1, 2.0, {4, 1}, 90},
                                    {-0.2, -2.0, 0.7, {-3, 0}, 250},
                                    {0.1, 2.9, 1.4, {1, -6}, 333}};
  std::vector<fdaqc::Specimen> specimens(copies.size());
  for (size_t k = 0; k < copies.size(); ++k) {
    const Copy& c = copies[k];
    specimens[k].id = "c" + std::to_string(k);
    specimens[k].outline = blob(0.2, 0.1, 400, c.reparam, c.start, c.angle, c.scale, c.shift);
    Points2 lm(landmarks.rows(), 2);
    for (Eigen::Index i = 0; i < landmarks.rows(); ++i) {
      const double x = landmarks(i, 0), y = landmarks(i, 1);
      lm(i, 0) = c.scale * (std::cos(c.angle) * x - std::sin(c.angle) * y) + c.shift.x();
      lm(i, 1) = c.scale * (std::sin(c.angle) * x + std::cos(c.angle) * y) + c.shift.y();
    }
    specimens[k].landmarks.points = lm;
    specimens[k].landmarks.missing.assign(static_cast<size_t>(lm.rows()), false);
  }
  std::vector<fdaqc::PreparedShape> shapes;
  for (const fdaqc::Specimen& s : specimens)
    shapes.push_back(fdaqc::prepare_target(s, kSamples, true));
  std::vector<fdaqc::Points2> per_round;
  fdaqc::TemplateLandmarkOptions lk;
  lk.on_update = [&](const Points2&, const Points2& now) { per_round.push_back(now); };
  const fdaqc::CollectionTemplate t =
      fdaqc::build_template(shapes, *p.registrar, *p.mesher, *p.beltrami_solver, {}, lk);
  const Points2& mean_lm = t.specimen->landmarks.points;
  REQUIRE(mean_lm.rows() == landmarks.rows());
  // Iterated with the outline: re-computed at every round's mean (the first round and at least
  // one update), and the last change is below the tolerance.
  CHECK(per_round.size() == t.mean.rounds.size());
  CHECK(per_round.size() >= 2);
  CHECK(t.mean.converged);
  CHECK(t.mean.rounds.back().companion_change < lk.tolerance);
  // The expected landmarks: the original's, carried by the similarity that takes the original
  // outline onto the template (fitted to the points the registration matches).
  const fdaqc::SrvfCurve original = fdaqc::prepare_srvf_curve(blob(0.2, 0.1), kSamples);
  const fdaqc::RegistrationResult r = p.registrar->register_pair(t.shape.curve, original);
  const Points2 expected = apply_fitted_similarity(fdaqc::boundary_targets(r, original),
                                                   t.specimen->outline.points, landmarks);
  const double error = fdaqc::landmark_change(mean_lm, expected, t.mean.mean_length);
  INFO("RMS landmark error / mean perimeter " << error << ", d_FDA " << r.distance);
  // A similarity is harmonic and the P1 boundary-only map reproduces it exactly up to how far
  // the matched boundary points are from a similarity image of the template's samples: the
  // registration's error (d_FDA ≈ 8e-4 here, a parameter error of a fraction of a sample) and the
  // chord error of 100 samples (h² κ / 8 ≈ 4e-4 of the perimeter at most). Measured: 1.2e-5.
  CHECK(error < 2e-4);
}

TEST_CASE("the Karcher gradient removes re-parameterisations and keeps shape changes",
          "[template]") {
  // blob(a2, a3, N, c) samples r(t) at t = s + c sin s: changing c re-parameterises the curve,
  // changing a2 changes its shape. Both SRVFs sampled as they are (unit length).
  const double eps = 1e-4;
  auto q = [&](double a2, double c) {
    return fdaqc::srvf_curve_from_samples(blob(a2, 0.1, kSamples, c)).q;
  };
  const Points2 q0 = q(0.2, 0.1);
  const Points2 reparam = (q(0.2, 0.1 + eps) - q0) / eps;
  const Points2 shape = (q(0.2 + eps, 0.1) - q0) / eps;
  const Points2 g_reparam = fdaqc::karcher_gradient(q0, reparam, kSamples / 4);
  const Points2 g_shape = fdaqc::karcher_gradient(q0, shape, kSamples / 4);
  const double n_reparam = std::sqrt(fdaqc::inner_product(reparam, reparam));
  const double n_shape = std::sqrt(fdaqc::inner_product(shape, shape));
  const double left_reparam = std::sqrt(fdaqc::inner_product(g_reparam, g_reparam)) / n_reparam;
  const double left_shape = std::sqrt(fdaqc::inner_product(g_shape, g_shape)) / n_shape;
  INFO("re-parameterisation: " << left_reparam
                               << " of its norm left; shape change: " << left_shape);
  CHECK(left_reparam < 0.02);
  CHECK(left_shape > 0.5);
  // The gradient is tangent to the sphere at q0.
  CHECK(std::abs(fdaqc::inner_product(g_shape, q0)) < 1e-9 * n_shape);
}
