// The μ-update building blocks of the overlap correctors (paper §3.1, overlap correction;
// docs/qc.md "Overlap correction").
#include "fdaqc/qc/beltrami_updates.h"

#include <cmath>
#include <string>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"
#include "fdaqc/qc/beltrami.h"

namespace fdaqc {

void truncate_beltrami(const BeltramiField& mu, double delta, bool smooth, BeltramiField& out) {
  if (!(delta > 0.0 && delta < 1.0))
    throw InputError("truncate_beltrami: delta must lie in (0, 1), got " + std::to_string(delta));
  out.resize(mu.size());
  // One modulus per face, and only where it is needed (a flipped face's argument; the moduli of
  // the mean-|μ| step, kept for its second pass): the flip test compares the squared modulus.
  thread_local Eigen::VectorXd modulus;
  if (smooth) modulus.resize(mu.size());
  double sum = 0.0;
  for (Eigen::Index t = 0; t < mu.size(); ++t) {
    Complex m = mu[t];
    if (is_flipped(m)) {
      const double a = std::abs(m);
      m = std::isfinite(a) ? delta * m / a : Complex(0.0, 0.0);
    }
    out[t] = m;
    if (smooth) {
      modulus[t] = std::abs(m);
      sum += modulus[t];
    }
  }
  if (!smooth || mu.size() == 0) return;
  const double mean = sum / static_cast<double>(mu.size());
  for (Eigen::Index t = 0; t < out.size(); ++t) {
    const double a = modulus[t];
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

}  // namespace fdaqc
