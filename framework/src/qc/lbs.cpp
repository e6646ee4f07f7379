#include "fdaqc/qc/lbs.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "fdaqc/core/errors.h"

namespace fdaqc {

BeltramiTensor beltrami_tensor(const Complex& mu) {
  const double rho = mu.real(), tau = mu.imag();
  const double denom = 1.0 - (rho * rho + tau * tau);
  BeltramiTensor t;
  t.a1 = ((rho - 1.0) * (rho - 1.0) + tau * tau) / denom;
  t.a2 = -2.0 * tau / denom;
  t.a3 = ((rho + 1.0) * (rho + 1.0) + tau * tau) / denom;
  return t;
}

void check_beltrami_field(const BeltramiField& mu, Eigen::Index n_faces, const char* who) {
  if (mu.size() != n_faces) {
    std::ostringstream s;
    s << who << ": mu has " << mu.size() << " entries, the mesh has " << n_faces << " faces";
    throw InputError(s.str());
  }
  // |μ|² < 1 (no modulus, so no hypot per face and solve; NaN fails it as it should).
  for (Eigen::Index t = 0; t < mu.size(); ++t)
    if (!(std::norm(mu[t]) < 1.0)) {
      std::ostringstream s;
      s << who << ": |mu| must be < 1 on every face; face " << t << " has mu = " << mu[t];
      throw InputError(s.str());
    }
}

void check_constrained_vertices(const std::vector<int>& c, Eigen::Index nv, const char* who) {
  if (c.size() < 3)
    throw InputError(std::string(who) + ": need at least 3 constrained vertices, got " +
                     std::to_string(c.size()));
  std::vector<char> seen(static_cast<size_t>(nv), 0);
  for (size_t k = 0; k < c.size(); ++k) {
    if (c[k] < 0 || c[k] >= nv)
      throw InputError(std::string(who) + ": constrained vertex " + std::to_string(k) + " = " +
                       std::to_string(c[k]) + " is outside [0, " + std::to_string(nv) + ")");
    if (seen[c[k]])
      throw InputError(std::string(who) + ": vertex " + std::to_string(c[k]) +
                       " is constrained twice");
    seen[c[k]] = 1;
  }
  if (static_cast<Eigen::Index>(c.size()) >= nv)
    throw InputError(std::string(who) + ": every vertex is constrained; nothing to solve");
}

namespace {

// Element stiffness of face t for tensor A: K_ab = |T| ∇φ_a·A∇φ_b.
inline void element_stiffness(const FaceGradients& g, Eigen::Index t, double area,
                              const BeltramiTensor& A, double k[9]) {
  for (int a = 0; a < 3; ++a) {
    const double ax = A.a1 * g(t, a) + A.a2 * g(t, 3 + a);
    const double ay = A.a2 * g(t, a) + A.a3 * g(t, 3 + a);
    for (int b = 0; b < 3; ++b) k[a * 3 + b] = area * (ax * g(t, b) + ay * g(t, 3 + b));
  }
}

}  // namespace

Eigen::SparseMatrix<double> lbs_stiffness(const TriMesh& mesh, const BeltramiField& mu) {
  check_beltrami_field(mu, mesh.n_faces(), "lbs_stiffness");
  Eigen::VectorXd areas;
  const FaceGradients g = p1_gradients(mesh.vertices, mesh.faces, &areas);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(mesh.n_faces()) * 9);
  for (Eigen::Index t = 0; t < mesh.n_faces(); ++t) {
    double k[9];
    element_stiffness(g, t, std::abs(areas[t]), beltrami_tensor(mu[t]), k);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        trip.emplace_back(mesh.faces(t, a), mesh.faces(t, b), k[a * 3 + b]);
  }
  Eigen::SparseMatrix<double> K(mesh.n_vertices(), mesh.n_vertices());
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

Eigen::SparseMatrix<double> cotangent_laplacian(const TriMesh& mesh) {
  std::vector<Eigen::Triplet<double>> trip;
  for (Eigen::Index t = 0; t < mesh.n_faces(); ++t)
    for (int a = 0; a < 3; ++a) {
      const int i = mesh.faces(t, (a + 1) % 3), j = mesh.faces(t, (a + 2) % 3);
      const Vec2 p = mesh.vertices.row(mesh.faces(t, a));
      const Vec2 e1 = Vec2(mesh.vertices.row(i)) - p, e2 = Vec2(mesh.vertices.row(j)) - p;
      const double cot = e1.dot(e2) / std::abs(e1.x() * e2.y() - e1.y() * e2.x());
      const double w = 0.5 * cot;
      trip.emplace_back(i, j, -w);
      trip.emplace_back(j, i, -w);
      trip.emplace_back(i, i, w);
      trip.emplace_back(j, j, w);
    }
  Eigen::SparseMatrix<double> L(mesh.n_vertices(), mesh.n_vertices());
  L.setFromTriplets(trip.begin(), trip.end());
  return L;
}

LbsAssembly::LbsAssembly(const TriMesh& mesh, const std::vector<int>& constrained,
                         const std::vector<int>& free_order)
    : n_vertices_(mesh.n_vertices()), faces_(mesh.faces), constrained_(constrained) {
  check_constrained_vertices(constrained, mesh.n_vertices(), "LbsAssembly");
  for (Eigen::Index t = 0; t < mesh.n_faces(); ++t)
    for (int a = 0; a < 3; ++a)
      if (mesh.faces(t, a) < 0 || mesh.faces(t, a) >= mesh.n_vertices())
        throw InputError("LbsAssembly: face " + std::to_string(t) + " has a bad vertex index");
  gradients_ = p1_gradients(mesh.vertices, mesh.faces, &areas_);
  areas_ = areas_.cwiseAbs();

  // slot[v] ≥ 0: free index; ≤ -2: constrained index -(slot+2).
  std::vector<int> slot(static_cast<size_t>(n_vertices_), 0);
  for (size_t k = 0; k < constrained.size(); ++k) slot[constrained[k]] = -static_cast<int>(k) - 2;
  for (int v = 0; v < n_vertices_; ++v)
    if (slot[v] >= 0) {
      slot[v] = static_cast<int>(free_.size());
      free_.push_back(v);
    }
  const std::vector<int> increasing = slot;  // free index in increasing vertex order
  if (!free_order.empty()) {
    const std::string what = "LbsAssembly: free_order must be a permutation of the " +
                             std::to_string(free_.size()) + " free vertices";
    if (free_order.size() != free_.size()) throw InputError(what);
    std::vector<int> ordered(free_.size());
    std::vector<bool> seen(free_.size(), false);
    for (size_t k = 0; k < free_order.size(); ++k) {
      const int old = free_order[k];
      if (old < 0 || old >= static_cast<int>(free_.size()) || seen[static_cast<size_t>(old)])
        throw InputError(what);
      seen[static_cast<size_t>(old)] = true;
      ordered[k] = free_[static_cast<size_t>(old)];
      slot[ordered[k]] = static_cast<int>(k);
    }
    free_ = std::move(ordered);
  }
  const Eigen::Index ni = n_free(), nc = n_constrained();

  std::vector<Eigen::Triplet<double>> tii, tic;
  tii.reserve(static_cast<size_t>(faces_.rows()) * 9);
  tic.reserve(static_cast<size_t>(faces_.rows()) * 6);
  for (Eigen::Index t = 0; t < faces_.rows(); ++t)
    for (int a = 0; a < 3; ++a) {
      const int ra = slot[faces_(t, a)];
      if (ra < 0) continue;
      for (int b = 0; b < 3; ++b) {
        const int cb = slot[faces_(t, b)];
        if (cb >= 0)
          tii.emplace_back(ra, cb, 1.0);
        else
          tic.emplace_back(ra, -(cb + 2), 1.0);
      }
    }
  kii_.resize(ni, ni);
  kii_.setFromTriplets(tii.begin(), tii.end());
  kii_.makeCompressed();
  kic_.resize(ni, nc);
  kic_.setFromTriplets(tic.begin(), tic.end());
  kic_.makeCompressed();

  auto find = [](const Eigen::SparseMatrix<double>& m, int row, int col) {
    const int* begin = m.innerIndexPtr() + m.outerIndexPtr()[col];
    const int* end = m.innerIndexPtr() + m.outerIndexPtr()[col + 1];
    const int* it = std::lower_bound(begin, end, row);
    return static_cast<int>(it - m.innerIndexPtr());
  };
  dest_.resize(faces_.rows(), 9);
  // The element matrix is symmetric only to rounding (k_ab and k_ba are summed in different
  // orders). A direct solver reads one triangle; with free_order, every K_II entry (both
  // triangles) takes the element entries of the triangle i ≤ j of the increasing numbering, so
  // the triangle a solver reads holds exactly the values the unpermuted upper triangle holds.
  if (!free_order.empty()) take_.resize(static_cast<size_t>(faces_.rows()) * 9);
  for (Eigen::Index t = 0; t < faces_.rows(); ++t)
    for (int a = 0; a < 3; ++a) {
      const int ra = slot[faces_(t, a)];
      for (int b = 0; b < 3; ++b) {
        const int cb = slot[faces_(t, b)];
        int d = -1;
        if (ra >= 0) d = cb >= 0 ? find(kii_, ra, cb) : -(find(kic_, ra, -(cb + 2)) + 2);
        dest_(t, a * 3 + b) = d;
        if (!take_.empty()) {
          const bool upper = cb < 0 || increasing[faces_(t, a)] <= increasing[faces_(t, b)];
          take_[static_cast<size_t>(t) * 9 + a * 3 + b] =
              static_cast<unsigned char>(upper ? a * 3 + b : b * 3 + a);
        }
      }
    }
  refill_zero();
}

template <class TensorOf>
void LbsAssembly::fill(TensorOf tensor) {
  double* vii = kii_.valuePtr();
  double* vic = kic_.valuePtr();
  std::fill(vii, vii + kii_.nonZeros(), 0.0);
  std::fill(vic, vic + kic_.nonZeros(), 0.0);
  for (Eigen::Index t = 0; t < faces_.rows(); ++t) {
    double k[9];
    element_stiffness(gradients_, t, areas_[t], tensor(t), k);
    const unsigned char* take = take_.empty() ? nullptr : &take_[static_cast<size_t>(t) * 9];
    for (int e = 0; e < 9; ++e) {
      const int d = dest_(t, e);
      if (d >= 0)
        vii[d] += k[take ? take[e] : e];
      else if (d <= -2)
        vic[-(d + 2)] += k[e];
    }
  }
}

void LbsAssembly::refill(const BeltramiField& mu) {
  check_beltrami_field(mu, faces_.rows(), "LbsAssembly::refill");
  fill([&](Eigen::Index t) { return beltrami_tensor(mu[t]); });
}

void LbsAssembly::refill_zero() {
  fill([](Eigen::Index) { return BeltramiTensor{}; });
}

void LbsAssembly::right_hand_side(const Points2& g,
                                  Eigen::Matrix<double, Eigen::Dynamic, 2>& rhs) const {
  if (g.rows() != n_constrained())
    throw InputError("LBS: constrained_values has " + std::to_string(g.rows()) +
                     " rows, expected " + std::to_string(n_constrained()));
  if (!g.allFinite()) throw InputError("LBS: constrained_values contain a non-finite value");
  rhs.resize(n_free(), 2);
  rhs.noalias() = kic_ * g;
  rhs = -rhs;
}

void LbsAssembly::scatter(const Eigen::Matrix<double, Eigen::Dynamic, 2>& x, const Points2& g,
                          Points2& mapped) const {
  mapped.resize(n_vertices_, 2);
  for (size_t k = 0; k < free_.size(); ++k)
    mapped.row(free_[k]) = x.row(static_cast<Eigen::Index>(k));
  for (size_t k = 0; k < constrained_.size(); ++k)
    mapped.row(constrained_[k]) = g.row(static_cast<Eigen::Index>(k));
}

}  // namespace fdaqc
