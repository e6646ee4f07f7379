#include "fdaqc/qc/beltrami.h"

#include <cmath>
#include <limits>

#include "fdaqc/core/errors.h"

namespace fdaqc {

void beltrami_coefficient(const FaceGradients& g,
                          const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces, const Points2& mapped,
                          BeltramiField& mu) {
  mu.resize(faces.rows());
  for (Eigen::Index t = 0; t < faces.rows(); ++t) {
    Complex fx(0.0, 0.0), fy(0.0, 0.0);
    for (int a = 0; a < 3; ++a) {
      const Complex w(mapped(faces(t, a), 0), mapped(faces(t, a), 1));
      fx += g(t, a) * w;
      fy += g(t, 3 + a) * w;
    }
    const Complex i(0.0, 1.0);
    const Complex fz = 0.5 * (fx - i * fy);
    const Complex fzbar = 0.5 * (fx + i * fy);
    // f_z = 0: a degenerate image, counted as a flip. Set explicitly (no division by zero, so
    // the FP-trapping test main stays quiet).
    mu[t] = fz == Complex(0.0, 0.0) ? Complex(std::numeric_limits<double>::infinity(), 0.0)
                                    : fzbar / fz;
  }
}

BeltramiField beltrami_coefficient(const TriMesh& source, const Points2& mapped) {
  if (mapped.rows() != source.n_vertices())
    throw InputError("beltrami_coefficient: mapped has " + std::to_string(mapped.rows()) +
                     " rows, the mesh has " + std::to_string(source.n_vertices()) + " vertices");
  const FaceGradients g = p1_gradients(source.vertices, source.faces);
  BeltramiField mu;
  beltrami_coefficient(g, source.faces, mapped, mu);
  return mu;
}

BeltramiStats beltrami_stats(const BeltramiField& mu) {
  BeltramiStats s;
  double sum = 0.0;
  for (Eigen::Index t = 0; t < mu.size(); ++t) {
    const bool finite = std::isfinite(mu[t].real()) && std::isfinite(mu[t].imag());
    if (is_flipped(mu[t])) ++s.flipped;
    if (finite) {
      // The one modulus per face: it enters d_QC (paper eq. dqc) itself.
      const double a = std::abs(mu[t]);
      s.max_abs = std::max(s.max_abs, a);
      sum += a;
    } else {
      sum += 1.0;
    }
  }
  s.mean_abs = mu.size() > 0 ? sum / static_cast<double>(mu.size()) : 0.0;
  return s;
}

double d_qc(const BeltramiField& mu) { return beltrami_stats(mu).mean_abs; }

}  // namespace fdaqc
