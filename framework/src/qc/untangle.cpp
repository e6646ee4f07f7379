// Local untangling of the faces a correction loop leaves flipped (docs/qc.md,
// "laplacian_smooth: smooth μ, then untangle what is left").
#include "fdaqc/qc/untangle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"

namespace fdaqc {

namespace {

double image_area(const Points2& p, int a, int b, int c) {
  return 0.5 *
         ((p(b, 0) - p(a, 0)) * (p(c, 1) - p(a, 1)) - (p(c, 0) - p(a, 0)) * (p(b, 1) - p(a, 1)));
}

// One face of a free vertex's star, seen from that vertex: the image positions of the other
// two corners (b, c, in the face's CCW order after the vertex) and the inverse of the source
// edge matrix S = [B − P, C − P], so that the face's Jacobian is J = [b − p, c − p] · S⁻¹.
// w = S⁻ᵀ·(1, 1) is what moving the vertex does to J: dJ = −dp · wᵀ.
struct StarFace {
  Vec2 b, c;
  Eigen::Matrix2d s_inv;
  Vec2 w;
  double weight = 0.0;  // source area
};

// Untangling energy of one face (Escobar et al., simultaneous untangling and smoothing):
// |J|²_F / (2 h(σ)) with σ = det J and h(σ) = (σ + sqrt(σ² + 4δ²)) / 2, which stays finite for
// inverted faces (σ ≤ 0) when δ > 0 and grows without bound as σ → 0⁺ when δ = 0, so its
// minimisers are untangled and their faces shaped like the source faces. Adds the gradient in
// the vertex position to `grad` if given:
//   ∇ = A·(−J w / h + |J|² h'(σ) adj(J)ᵀ w / (2h²)),  h' = (1 + σ/√(σ² + 4δ²)) / 2.
double face_energy(const StarFace& f, const Vec2& p, double delta, Vec2* grad) {
  Eigen::Matrix2d e;
  e.col(0) = f.b - p;
  e.col(1) = f.c - p;
  const Eigen::Matrix2d j = e * f.s_inv;
  const double sigma = j.determinant();
  const double root = std::sqrt(sigma * sigma + 4.0 * delta * delta);
  const double h = 0.5 * (sigma + root);
  if (!(h > 0.0)) return std::numeric_limits<double>::infinity();
  const double norm2 = j.squaredNorm();
  if (grad) {
    const double dh = root > 0.0 ? 0.5 * (1.0 + sigma / root) : 1.0;
    Eigen::Matrix2d adj;
    adj << j(1, 1), -j(0, 1), -j(1, 0), j(0, 0);
    *grad += f.weight * (-(j * f.w) / h + norm2 * dh * (adj.transpose() * f.w) / (2.0 * h * h));
  }
  return f.weight * norm2 / (2.0 * h);
}

double star_energy(const std::vector<StarFace>& star, const Vec2& p, double delta,
                   Vec2* grad = nullptr) {
  if (grad) grad->setZero();
  double sum = 0.0;
  for (const StarFace& f : star) sum += face_energy(f, p, delta, grad);
  return sum;
}

// A few damped Newton steps on a vertex's star energy, from p0; the sweeps repeat, so each
// visit need not converge. The Hessian is a forward difference of the analytic gradient (two
// more star evaluations; the energy is smooth in p while the barrier δ > 0); where it is not
// positive definite (a non-convex part of an inverted star) the step is the steepest descent
// one, its length twice the last accepted step. Backtracking (Armijo) from the full step. A
// vertex that moved less than 1e-3 of its star's size is left for the next sweep.
Vec2 descend(const std::vector<StarFace>& faces, const Vec2& p0, double scale, double delta) {
  Vec2 p = p0, g;
  double energy = star_energy(faces, p, delta, &g);
  double trial = 0.5 * scale;  // steepest-descent step length
  const double h = 1e-6 * scale;
  for (int it = 0; it < 20 && std::isfinite(energy); ++it) {
    const double gn = g.norm();
    if (!(gn > 0.0) || !std::isfinite(gn)) break;
    Vec2 dir = -g / gn;  // unit length
    double length = trial;
    Vec2 gx, gy;
    if (std::isfinite(star_energy(faces, p + Vec2(h, 0.0), delta, &gx)) &&
        std::isfinite(star_energy(faces, p + Vec2(0.0, h), delta, &gy))) {
      Eigen::Matrix2d hess;
      hess.col(0) = (gx - g) / h;
      hess.col(1) = (gy - g) / h;
      hess = (0.5 * (hess + hess.transpose())).eval();
      if (hess(0, 0) > 0.0 && hess.determinant() > 0.0) {
        const Vec2 newton = -hess.inverse() * g;
        const double n = newton.norm();
        if (n > 0.0 && std::isfinite(n)) {
          dir = newton / n;
          length = std::min(n, 0.5 * scale);
        }
      }
    }
    const double slope = g.dot(dir);  // < 0
    bool moved = false;
    double t = length;
    for (int ls = 0; ls < 20; ++ls, t *= 0.5) {
      const Vec2 q = p + t * dir;
      const double e = star_energy(faces, q, delta);
      if (e < energy + 1e-4 * t * slope) {
        p = q;
        energy = star_energy(faces, p, delta, &g);
        moved = true;
        break;
      }
    }
    if (!moved || t < 1e-3 * scale) break;
    trial = std::min(0.5 * scale, 2.0 * t);
  }
  return p;
}

// What a free vertex's star looks like in the source mesh, seen from the vertex (fixed during
// one untangle_flipped_faces() call, so computed once per vertex).
struct StarGeometry {
  int b = 0, c = 0;  // the other two corners, in the face's CCW order after the vertex
  Eigen::Matrix2d s_inv;
  Vec2 w;
  double weight = 0.0;
};

// The state of one untangle_flipped_faces() call: the mesh's vertex stars, which vertices are
// fixed, the source areas, and the map being untangled.
class Untangler {
 public:
  Untangler(const TriMesh& mesh, const std::vector<int>& fixed, Points2& mapped)
      : mesh_(mesh), F_(mesh.faces), mapped_(mapped) {
    const Eigen::Index nv = mesh.n_vertices();
    star_.resize(static_cast<size_t>(nv));
    for (Eigen::Index t = 0; t < mesh.n_faces(); ++t)
      for (int k = 0; k < 3; ++k)
        star_[static_cast<size_t>(F_(t, k))].push_back(static_cast<int>(t));
    is_fixed_.assign(static_cast<size_t>(nv), 0);
    for (int v : fixed)
      if (v >= 0 && v < nv) is_fixed_[static_cast<size_t>(v)] = 1;
    source_area_ = signed_face_areas(mesh.vertices, F_);
    ring_of_.assign(static_cast<size_t>(nv), -1);
    geometry_.resize(static_cast<size_t>(nv));
  }

  bool is_bad(Eigen::Index t) const {
    return !(image_area(mapped_, F_(t, 0), F_(t, 1), F_(t, 2)) > 0.0);
  }

  // The corners of the bad faces and every vertex up to `grow` rings around them
  // (breadth-first, in visiting order).
  std::vector<int> region(const std::vector<int>& bad_faces, int grow) {
    std::vector<int> region;
    for (int t : bad_faces)
      for (int k = 0; k < 3; ++k) visit(F_(t, k), 0, region);
    for (size_t head = 0; head < region.size(); ++head) {
      const int v = region[head];
      const int d = ring_of_[static_cast<size_t>(v)];
      if (d >= grow) continue;
      for (int t : star_[static_cast<size_t>(v)])
        for (int k = 0; k < 3; ++k) visit(F_(t, k), d + 1, region);
    }
    for (int v : region) ring_of_[static_cast<size_t>(v)] = -1;
    return region;
  }

  // δ from the worst face of the region (Escobar et al.): δ² = ε(ε − σ_min) while faces are
  // inverted or nearly so, 0 once every σ ≥ ε (σ = image area / source area = det J).
  double barrier_delta(const std::vector<int>& region, double eps) const {
    double sigma_min = std::numeric_limits<double>::infinity();
    for (int v : region)
      for (int t : star_[static_cast<size_t>(v)])
        sigma_min = std::min(sigma_min,
                             image_area(mapped_, F_(t, 0), F_(t, 1), F_(t, 2)) / source_area_[t]);
    return sigma_min < eps ? std::sqrt(eps * (eps - sigma_min)) : 0.0;
  }

  // Moves the free vertex v downhill on its star's untangling energy.
  void relax(int v, double delta, std::vector<StarFace>& faces) {
    if (is_fixed_[static_cast<size_t>(v)]) return;
    const std::vector<StarGeometry>& geometry = star_geometry(v);
    faces.resize(geometry.size());
    double scale = 0.0;
    const Vec2 p0 = mapped_.row(v).transpose();
    for (size_t k = 0; k < geometry.size(); ++k) {
      const StarGeometry& s = geometry[k];
      StarFace& f = faces[k];
      f.b = mapped_.row(s.b).transpose();
      f.c = mapped_.row(s.c).transpose();
      f.s_inv = s.s_inv;
      f.w = s.w;
      f.weight = s.weight;
      scale = std::max({scale, (f.b - p0).norm(), (f.c - p0).norm()});
    }
    if (faces.empty() || !(scale > 0.0)) return;
    mapped_.row(v) = descend(faces, p0, scale, delta).transpose();
  }

  // The bad faces around the region (only those can have changed), sorted and unique.
  std::vector<int> bad_faces_around(const std::vector<int>& region) const {
    std::vector<int> now;
    for (int v : region)
      for (int t : star_[static_cast<size_t>(v)])
        if (is_bad(t)) now.push_back(t);
    std::sort(now.begin(), now.end());
    now.erase(std::unique(now.begin(), now.end()), now.end());
    return now;
  }

 private:
  const std::vector<StarGeometry>& star_geometry(int v) {
    std::vector<StarGeometry>& g = geometry_[static_cast<size_t>(v)];
    if (!g.empty() || star_[static_cast<size_t>(v)].empty()) return g;
    for (int t : star_[static_cast<size_t>(v)]) {
      int k = 0;
      while (F_(t, k) != v) ++k;
      StarGeometry s;
      s.b = F_(t, (k + 1) % 3);
      s.c = F_(t, (k + 2) % 3);
      Eigen::Matrix2d e;
      e.col(0) = (mesh_.vertices.row(s.b) - mesh_.vertices.row(v)).transpose();
      e.col(1) = (mesh_.vertices.row(s.c) - mesh_.vertices.row(v)).transpose();
      s.s_inv = e.inverse();
      s.w = s.s_inv.transpose() * Vec2(1.0, 1.0);
      s.weight = std::abs(source_area_[t]);
      g.push_back(s);
    }
    return g;
  }

  void visit(int u, int ring, std::vector<int>& region) {
    if (ring_of_[static_cast<size_t>(u)] >= 0) return;
    ring_of_[static_cast<size_t>(u)] = ring;
    region.push_back(u);
  }

  const TriMesh& mesh_;
  const Eigen::Matrix<int, Eigen::Dynamic, 3>& F_;
  Points2& mapped_;
  std::vector<std::vector<int>> star_;  // faces around each vertex
  std::vector<char> is_fixed_;
  Eigen::VectorXd source_area_;
  std::vector<int> ring_of_;                         // -1 outside the region being built
  std::vector<std::vector<StarGeometry>> geometry_;  // filled on a vertex's first visit
};

}  // namespace

int untangle_flipped_faces(const TriMesh& mesh, const std::vector<int>& fixed, int rounds,
                           Points2& mapped) {
  if (mapped.rows() != mesh.n_vertices() || mapped.cols() != 2)
    throw InputError("untangle_flipped_faces: " + std::to_string(mapped.rows()) +
                     " mapped vertices for a mesh of " + std::to_string(mesh.n_vertices()));
  Untangler u(mesh, fixed, mapped);
  std::vector<int> bad_faces;
  for (Eigen::Index t = 0; t < mesh.n_faces(); ++t)
    if (u.is_bad(t)) bad_faces.push_back(static_cast<int>(t));
  if (bad_faces.empty() || rounds <= 0) return static_cast<int>(bad_faces.size());

  // The region grows by one ring when a sweep makes no progress, up to kMaxRings rings around
  // the bad faces; the work per sweep stays proportional to the region, not to the mesh.
  constexpr int kMaxRings = 50;
  constexpr double kEps = 1e-3;
  constexpr int kSmoothingSweeps = 3;
  int grow = 1;
  std::vector<StarFace> faces;
  std::vector<int> region;
  for (int round = 0; round < rounds && !bad_faces.empty(); ++round) {
    region = u.region(bad_faces, grow);
    const double delta = u.barrier_delta(region, kEps);
    for (int v : region) u.relax(v, delta, faces);
    std::vector<int> now = u.bad_faces_around(region);
    if (now.size() >= bad_faces.size() && ++grow > kMaxRings) {
      bad_faces.swap(now);
      break;  // the region is as large as it gets and nothing improves
    }
    bad_faces.swap(now);
  }
  if (bad_faces.empty()) {
    // Untangled: smooth the last region with the pure shape energy (δ = 0, infinite on an
    // inverted face, so no face can fold again), which lowers |J|²/(2 det J) = (1 + |μ|²) /
    // (1 − |μ|²) face by face, i.e. the map's distortion, where untangling moved vertices.
    const Points2 untangled = mapped;
    for (int sweep = 0; sweep < kSmoothingSweeps; ++sweep)
      for (int v : region) u.relax(v, 0.0, faces);
    if (!u.bad_faces_around(region).empty()) mapped = untangled;
  }
  return static_cast<int>(bad_faces.size());
}

}  // namespace fdaqc
