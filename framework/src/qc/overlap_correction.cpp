#include "fdaqc/qc/overlap_correction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/LU>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"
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

void smooth_beltrami_laplacian(const TriMesh& mesh, const BeltramiField& mu, int passes,
                               BeltramiField& out) {
  const Eigen::Index nf = mesh.n_faces();
  if (mu.size() != nf)
    throw InputError("smooth_beltrami_laplacian: " + std::to_string(mu.size()) +
                     " coefficients for " + std::to_string(nf) + " faces");
  if (passes < 0)
    throw InputError("smooth_beltrami_laplacian: passes must be >= 0, got " +
                     std::to_string(passes));
  if (!mu.allFinite()) throw InputError("smooth_beltrami_laplacian: a coefficient is not finite");
  out = mu;
  if (passes == 0 || nf == 0) return;
  const Eigen::VectorXd area = signed_face_areas(mesh.vertices, mesh.faces).cwiseAbs();
  Eigen::VectorXd vertex_weight = Eigen::VectorXd::Zero(mesh.n_vertices());
  for (Eigen::Index t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) vertex_weight[mesh.faces(t, k)] += area[t];
  BeltramiField at_vertex(mesh.n_vertices());
  for (int pass = 0; pass < passes; ++pass) {
    at_vertex.setZero();
    for (Eigen::Index t = 0; t < nf; ++t)
      for (int k = 0; k < 3; ++k) at_vertex[mesh.faces(t, k)] += area[t] * out[t];
    for (Eigen::Index v = 0; v < at_vertex.size(); ++v)
      if (vertex_weight[v] > 0.0) at_vertex[v] /= vertex_weight[v];
    for (Eigen::Index t = 0; t < nf; ++t)
      out[t] = (at_vertex[mesh.faces(t, 0)] + at_vertex[mesh.faces(t, 1)] +
                at_vertex[mesh.faces(t, 2)]) /
               3.0;
  }
}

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

}  // namespace

int untangle_flipped_faces(const TriMesh& mesh, const std::vector<int>& fixed, int rounds,
                           Points2& mapped) {
  const Eigen::Index nv = mesh.n_vertices();
  const Eigen::Index nf = mesh.n_faces();
  if (mapped.rows() != nv || mapped.cols() != 2)
    throw InputError("untangle_flipped_faces: " + std::to_string(mapped.rows()) +
                     " mapped vertices for a mesh of " + std::to_string(nv));
  const auto& F = mesh.faces;
  auto is_bad = [&](Eigen::Index t) {
    return !(image_area(mapped, F(t, 0), F(t, 1), F(t, 2)) > 0.0);
  };
  std::vector<int> bad_faces;
  for (Eigen::Index t = 0; t < nf; ++t)
    if (is_bad(t)) bad_faces.push_back(static_cast<int>(t));
  if (bad_faces.empty() || rounds <= 0) return static_cast<int>(bad_faces.size());

  std::vector<std::vector<int>> star(static_cast<size_t>(nv));  // faces around each vertex
  for (Eigen::Index t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) star[static_cast<size_t>(F(t, k))].push_back(static_cast<int>(t));
  std::vector<char> is_fixed(static_cast<size_t>(nv), 0);
  for (int v : fixed)
    if (v >= 0 && v < nv) is_fixed[static_cast<size_t>(v)] = 1;
  const Eigen::VectorXd source_area = signed_face_areas(mesh.vertices, F);

  // The region grows by one ring when a sweep makes no progress, up to kMaxRings rings around
  // the bad faces; the work per sweep stays proportional to the region, not to the mesh.
  constexpr int kMaxRings = 50;
  constexpr double kEps = 1e-3;
  std::vector<int> ring_of(static_cast<size_t>(nv), -1);
  int grow = 1;
  for (int round = 0; round < rounds && !bad_faces.empty(); ++round) {
    // Breadth-first from the corners of the bad faces.
    std::vector<int> region;
    for (int t : bad_faces)
      for (int k = 0; k < 3; ++k) {
        const int v = F(t, k);
        if (ring_of[static_cast<size_t>(v)] < 0) {
          ring_of[static_cast<size_t>(v)] = 0;
          region.push_back(v);
        }
      }
    for (size_t head = 0; head < region.size(); ++head) {
      const int v = region[head];
      const int d = ring_of[static_cast<size_t>(v)];
      if (d >= grow) continue;
      for (int t : star[static_cast<size_t>(v)])
        for (int k = 0; k < 3; ++k) {
          const int u = F(t, k);
          if (ring_of[static_cast<size_t>(u)] < 0) {
            ring_of[static_cast<size_t>(u)] = d + 1;
            region.push_back(u);
          }
        }
    }
    for (int v : region) ring_of[static_cast<size_t>(v)] = -1;

    // δ from the worst face of the region (Escobar et al.): δ² = ε(ε − σ_min) while faces are
    // inverted or nearly so, 0 once every σ ≥ ε (σ = image area / source area = det J).
    double sigma_min = std::numeric_limits<double>::infinity();
    for (int v : region)
      for (int t : star[static_cast<size_t>(v)])
        sigma_min =
            std::min(sigma_min, image_area(mapped, F(t, 0), F(t, 1), F(t, 2)) / source_area[t]);
    const double delta = sigma_min < kEps ? std::sqrt(kEps * (kEps - sigma_min)) : 0.0;

    std::vector<StarFace> faces;
    for (int v : region) {
      if (is_fixed[static_cast<size_t>(v)]) continue;
      faces.clear();
      double scale = 0.0;
      const Vec2 p0 = mapped.row(v).transpose();
      for (int t : star[static_cast<size_t>(v)]) {
        int k = 0;
        while (F(t, k) != v) ++k;
        const int ib = F(t, (k + 1) % 3), ic = F(t, (k + 2) % 3);
        StarFace f;
        f.b = mapped.row(ib).transpose();
        f.c = mapped.row(ic).transpose();
        Eigen::Matrix2d s;
        s.col(0) = (mesh.vertices.row(ib) - mesh.vertices.row(v)).transpose();
        s.col(1) = (mesh.vertices.row(ic) - mesh.vertices.row(v)).transpose();
        f.s_inv = s.inverse();
        f.w = f.s_inv.transpose() * Vec2(1.0, 1.0);
        f.weight = std::abs(source_area[t]);
        scale = std::max({scale, (f.b - p0).norm(), (f.c - p0).norm()});
        faces.push_back(f);
      }
      if (faces.empty() || !(scale > 0.0)) continue;
      // A few steps of gradient descent with backtracking on the vertex's star energy; the
      // sweeps repeat, so each visit need not converge.
      Vec2 p = p0, g;
      double energy = star_energy(faces, p, delta, &g);
      for (int it = 0; it < 20 && std::isfinite(energy); ++it) {
        const double gn = g.norm();
        if (!(gn > 0.0) || !std::isfinite(gn)) break;
        double step = 0.5 * scale / gn;
        bool moved = false;
        for (int ls = 0; ls < 20; ++ls, step *= 0.5) {
          const Vec2 q = p - step * g;
          const double e = star_energy(faces, q, delta);
          if (e < energy - 1e-4 * step * gn * gn) {
            p = q;
            energy = star_energy(faces, p, delta, &g);
            moved = true;
            break;
          }
        }
        if (!moved) break;
      }
      mapped.row(v) = p.transpose();
    }
    // Only faces around the region can have changed.
    std::vector<int> now;
    for (int v : region)
      for (int t : star[static_cast<size_t>(v)])
        if (is_bad(t)) now.push_back(t);
    std::sort(now.begin(), now.end());
    now.erase(std::unique(now.begin(), now.end()), now.end());
    if (now.size() >= bad_faces.size()) {
      if (++grow > kMaxRings) {
        bad_faces.swap(now);
        break;  // the region is as large as it gets and nothing improves
      }
    }
    bad_faces.swap(now);
  }
  return static_cast<int>(bad_faces.size());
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

// The next coefficient to solve with: truncation, then the settings' smoothing.
void next_beltrami(const TriMesh& mesh, const BeltramiField& mu, const CorrectionSettings& s,
                   BeltramiField& scratch, BeltramiField& out) {
  if (s.laplacian_passes > 0) {
    truncate_beltrami(mu, s.delta, false, scratch);
    smooth_beltrami_laplacian(mesh, scratch, s.laplacian_passes, out);
  } else {
    truncate_beltrami(mu, s.delta, s.smooth, out);
  }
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
  BeltramiField scratch;
  if (hard.solve(mu_solve, values, r.mapped) != Status::kSuccess) converged = false;
  summarize_map(c, systems, r);
  r.log.push_back(log_entry(0, r));

  if (r.flipped_faces == 0) {
    r.branch = "no_overlap";
  } else if (settings.max_iterations <= 0 && !settings.soft_fallback) {
    r.branch = "none";
  } else {
    int fewest = r.flipped_faces;
    int since_fewer = 0;
    for (int it = 1; it <= settings.max_iterations && r.flipped_faces > 0; ++it) {
      next_beltrami(systems.mesh(), r.mu, settings, scratch, mu_solve);
      if (hard.solve(mu_solve, values, r.mapped) != Status::kSuccess) converged = false;
      summarize_map(c, systems, r);
      r.iterations = it;
      r.log.push_back(log_entry(it, r));
      if (r.flipped_faces < fewest) {
        fewest = r.flipped_faces;
        since_fewer = 0;
      } else if (settings.stall_iterations > 0 && ++since_fewer >= settings.stall_iterations) {
        break;  // stalled: leave the rest to untangling or the fallback
      }
    }
    bool untangled = false;
    if (r.flipped_faces > 0 && settings.untangle_rounds > 0) {
      std::vector<int> fixed = c.boundary_vertices;
      fixed.insert(fixed.end(), c.landmark_vertices.begin(), c.landmark_vertices.end());
      Points2 candidate = r.mapped;
      if (untangle_flipped_faces(systems.mesh(), fixed, settings.untangle_rounds, candidate) == 0) {
        MapResult u = r;
        u.mapped = candidate;
        summarize_map(c, systems, u);
        if (u.flipped_faces == 0) {
          r = std::move(u);
          r.log.push_back(log_entry(r.iterations + 1, r));
          untangled = true;
        }
      }
    }
    if (untangled) {
      r.branch = "untangled";
    } else if (r.flipped_faces == 0) {
      r.branch = "corrected";
    } else if (settings.soft_fallback && !c.landmark_vertices.empty()) {
      // Paper §3.1: relax to soft landmarks with the latest truncated μ of the last
      // landmark-matching map.
      next_beltrami(systems.mesh(), r.mu, settings, scratch, mu_solve);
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
