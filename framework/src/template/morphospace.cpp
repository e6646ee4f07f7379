// Tangent and Beltrami-coefficient PCA at the template (template/morphospace.h).
#include "fdaqc/template/morphospace.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"

namespace fdaqc {

Pca principal_components(const Eigen::MatrixXd& x, int max_components) {
  const Eigen::Index n = x.rows();
  if (n < 2) throw InputError("PCA: needs at least 2 observations, got " + std::to_string(n));
  if (!x.allFinite()) throw InputError("PCA: the data matrix has a non-finite entry");
  Pca p;
  p.center = x.colwise().mean().transpose();
  const Eigen::MatrixXd c = x.rowwise() - p.center.transpose();
  p.total_variance = c.squaredNorm() / static_cast<double>(n - 1);
  const Eigen::MatrixXd gram = c * c.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
  const Eigen::Index limit = std::min<Eigen::Index>(max_components, n - 1);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index j = n - 1; j >= 0 && static_cast<Eigen::Index>(keep.size()) < limit; --j) {
    const double variance = eig.eigenvalues()(j) / static_cast<double>(n - 1);
    if (variance > 1e-12 * std::max(p.total_variance, 1e-300)) keep.push_back(j);
  }
  const auto k = static_cast<Eigen::Index>(keep.size());
  p.scores.resize(n, k);
  p.loadings.resize(x.cols(), k);
  p.variance.resize(k);
  p.ratio.resize(k);
  for (Eigen::Index a = 0; a < k; ++a) {
    const double lambda = eig.eigenvalues()(keep[a]);
    Eigen::VectorXd u = eig.eigenvectors().col(keep[a]);
    // Score column = u·sqrt(λ); the loading is Cᵀu / sqrt(λ) (unit length).
    Eigen::Index at = 0;
    u.cwiseAbs().maxCoeff(&at);
    if (u(at) < 0) u = -u;
    p.scores.col(a) = u * std::sqrt(lambda);
    p.loadings.col(a) = c.transpose() * u / std::sqrt(lambda);
    p.variance(a) = lambda / static_cast<double>(n - 1);
    p.ratio(a) = p.total_variance > 0 ? p.variance(a) / p.total_variance : 0.0;
  }
  return p;
}

void MorphospaceOptions::validate() const {
  if (!(beta >= 0.0 && beta <= 1.0))
    throw InputError("template.beta: must lie in [0, 1], got " + std::to_string(beta));
  if (max_components < 1)
    throw InputError("template.components: must be >= 1, got " + std::to_string(max_components));
}

Eigen::MatrixXd Morphospace::joint_distances() const {
  const Eigen::Index n = joint_coords.rows();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      d(i, j) = d(j, i) = (joint_coords.row(i) - joint_coords.row(j)).norm();
  return d;
}

namespace {

double block_scale(const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd c = x.rowwise() - x.colwise().mean();
  const double s =
      std::sqrt(c.squaredNorm() / static_cast<double>(std::max<Eigen::Index>(1, x.rows() - 1)));
  return s > 1e-300 ? s : 1.0;
}

}  // namespace

Eigen::MatrixXd orbit_directions(const Points2& mean_q, int modes) {
  const Eigen::Index n = mean_q.rows();
  const int m = 2 + 2 * std::max(0, modes);
  Eigen::MatrixXd w(2 * n, m);
  // q̄' by periodic central differences of the cell values (cell centres t_i = (i + 1/2)/N).
  Points2 dq(n, 2);
  for (Eigen::Index i = 0; i < n; ++i)
    dq.row(i) = (mean_q.row((i + 1) % n) - mean_q.row((i + n - 1) % n)) * (0.5 * n);
  auto put = [&](int col, const Points2& x) {
    w.col(col).head(n) = x.col(0);
    w.col(col).tail(n) = x.col(1);
  };
  put(0, dq);  // f = 1: a shift of the start point
  Points2 rot(n, 2);
  rot.col(0) = -mean_q.col(1);
  rot.col(1) = mean_q.col(0);
  put(1, rot);
  for (int k = 1; k <= modes; ++k)
    for (int phase = 0; phase < 2; ++phase) {
      Points2 x(n, 2);
      for (Eigen::Index i = 0; i < n; ++i) {
        const double t = 2.0 * M_PI * k * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
        const double f = phase == 0 ? std::cos(t) : std::sin(t);
        const double df = 2.0 * M_PI * k * (phase == 0 ? -std::sin(t) : std::cos(t));
        x.row(i) = dq.row(i) * f + 0.5 * mean_q.row(i) * df;
      }
      put(2 * k + phase, x);
    }
  return w;
}

std::vector<Points2> horizontal_parts(const Points2& mean_q, const std::vector<Points2>& v,
                                      int modes) {
  const Eigen::Index n = mean_q.rows();
  if (modes <= 0) return v;
  const Eigen::MatrixXd w = orbit_directions(mean_q, modes);
  const Eigen::LDLT<Eigen::MatrixXd> gram(w.transpose() * w);
  std::vector<Points2> out;
  out.reserve(v.size());
  for (const Points2& x : v) {
    Eigen::VectorXd flat(2 * n);
    flat.head(n) = x.col(0);
    flat.tail(n) = x.col(1);
    flat -= w * gram.solve(w.transpose() * flat);
    Points2 h(n, 2);
    h.col(0) = flat.head(n);
    h.col(1) = flat.tail(n);
    out.push_back(h);
  }
  return out;
}

Morphospace build_morphospace(const CollectionTemplate& tmpl, const std::vector<TemplateMap>& maps,
                              const MorphospaceOptions& options) {
  options.validate();
  const int n = static_cast<int>(maps.size());
  if (n < 2) throw InputError("morphospace: needs at least 2 specimens, got " + std::to_string(n));
  if (static_cast<int>(tmpl.mean.shapes.size()) != n)
    throw InputError("morphospace: the template belongs to another collection");
  Morphospace s;
  s.beta = options.beta;
  const TriMesh& mesh = tmpl.shape.mesh.mesh;
  s.n_samples = tmpl.mean.mean.size();
  s.n_faces = static_cast<int>(mesh.n_faces());
  const int nn = s.n_samples, nf = s.n_faces;
  const Eigen::VectorXd areas = signed_face_areas(mesh.vertices, mesh.faces).cwiseAbs();
  s.face_weights = (areas / areas.sum()).cwiseSqrt();
  s.boundary_coords.resize(n, 2 * nn);
  s.interior_coords.resize(n, 2 * nf);
  const double root_n = std::sqrt(static_cast<double>(nn));
  std::vector<Points2> velocities;
  for (const ShootingVector& sv : tmpl.mean.shapes) velocities.push_back(sv.velocity);
  velocities = horizontal_parts(tmpl.mean.mean.q, velocities,
                                options.vertical_modes < 0 ? nn / 4 : options.vertical_modes);
  for (int i = 0; i < n; ++i) {
    const Points2& v = velocities[static_cast<size_t>(i)];
    s.boundary_coords.row(i).head(nn) = v.col(0).transpose() / root_n;
    s.boundary_coords.row(i).tail(nn) = v.col(1).transpose() / root_n;
    const BeltramiField& mu = maps[static_cast<size_t>(i)].map.mu;
    if (mu.size() != nf || !mu.allFinite())
      throw InputError("morphospace: the map of specimen " + std::to_string(i) +
                       " has no finite μ on every template face");
    s.interior_coords.row(i).head(nf) = mu.real().cwiseProduct(s.face_weights).transpose();
    s.interior_coords.row(i).tail(nf) = mu.imag().cwiseProduct(s.face_weights).transpose();
  }
  s.boundary_scale = block_scale(s.boundary_coords);
  s.interior_scale = block_scale(s.interior_coords);
  s.joint_coords.resize(n, 2 * nn + 2 * nf);
  s.joint_coords.leftCols(2 * nn) = std::sqrt(s.beta) / s.boundary_scale * s.boundary_coords;
  s.joint_coords.rightCols(2 * nf) = std::sqrt(1.0 - s.beta) / s.interior_scale * s.interior_coords;
  s.boundary = principal_components(s.boundary_coords, options.max_components);
  s.interior = principal_components(s.interior_coords, options.max_components);
  s.joint = principal_components(s.joint_coords, options.max_components);
  return s;
}

MorphPoint morph_point(const Morphospace& space, const Eigen::VectorXd& coords) {
  const int nn = space.n_samples, nf = space.n_faces;
  if (coords.size() != 2 * nn + 2 * nf)
    throw InputError("morphospace point: " + std::to_string(coords.size()) +
                     " coordinates, expected " + std::to_string(2 * nn + 2 * nf));
  Eigen::VectorXd b = space.boundary_coords.colwise().mean().transpose();
  Eigen::VectorXd m = space.interior_coords.colwise().mean().transpose();
  if (space.beta > 0.0) b = coords.head(2 * nn) * space.boundary_scale / std::sqrt(space.beta);
  if (space.beta < 1.0)
    m = coords.tail(2 * nf) * space.interior_scale / std::sqrt(1.0 - space.beta);
  MorphPoint p;
  const double root_n = std::sqrt(static_cast<double>(nn));
  p.velocity.resize(nn, 2);
  p.velocity.col(0) = b.head(nn) * root_n;
  p.velocity.col(1) = b.tail(nn) * root_n;
  p.mu.resize(nf);
  for (int f = 0; f < nf; ++f)
    p.mu(f) = std::complex<double>(m(f), m(nf + f)) / space.face_weights(f);
  return p;
}

MorphPoint along_component(const Morphospace& space, int pc, double sd) {
  if (pc < 0 || pc >= space.joint.loadings.cols())
    throw InputError("morphospace: component " + std::to_string(pc + 1) + " of " +
                     std::to_string(space.joint.loadings.cols()));
  const Eigen::VectorXd x =
      space.joint.center + sd * std::sqrt(space.joint.variance(pc)) * space.joint.loadings.col(pc);
  return morph_point(space, x);
}

MorphPoint group_mean(const Morphospace& space, const std::vector<int>& members) {
  if (members.empty()) throw InputError("morphospace: a group mean of no specimen");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(space.joint_coords.cols());
  for (int i : members) {
    if (i < 0 || i >= space.joint_coords.rows())
      throw InputError("morphospace: specimen index " + std::to_string(i) + " out of range");
    x += space.joint_coords.row(i).transpose() / static_cast<double>(members.size());
  }
  return morph_point(space, x);
}

ReconstructedShape reconstruct_shape(const CollectionTemplate& tmpl, const MorphPoint& point,
                                     LbsSystems& systems) {
  ReconstructedShape r;
  const KarcherMean& mean = tmpl.mean;
  const Points2 pre = preshape_polygon(exponential_map(mean.mean.q, point.velocity));
  r.boundary = pre * mean.mean_length;
  r.boundary.rowwise() += mean.mean_centroid.transpose();
  r.mu = point.mu;
  for (Eigen::Index f = 0; f < r.mu.size(); ++f) {
    const double a = std::abs(r.mu(f));
    if (!std::isfinite(a)) {
      r.mu(f) = 0.0;
      ++r.truncated_faces;
    } else if (a > 0.9) {
      r.mu(f) *= 0.9 / a;  // as the morph truncates a μ it cannot scale (docs/method.md §6)
      ++r.truncated_faces;
    }
  }
  r.status = systems.boundary_only().solve(r.mu, r.boundary, r.vertices);
  const TriMesh& mesh = tmpl.shape.mesh.mesh;
  r.landmarks.resize(static_cast<Eigen::Index>(mesh.landmark_vertices.size()), 2);
  for (size_t k = 0; k < mesh.landmark_vertices.size(); ++k)
    r.landmarks.row(static_cast<Eigen::Index>(k)) = r.vertices.row(mesh.landmark_vertices[k]);
  return r;
}

}  // namespace fdaqc
