#pragma once
// Beltrami coefficient of a piecewise-linear map (docs/method.md §5, paper §2.2 eq. beltramieqt):
// on each face, with the P1 gradients of the source face, f_z = (f_x - i f_y)/2,
// f_z̄ = (f_x + i f_y)/2, μ = f_z̄ / f_z.
#include "fdaqc/core/beltrami_field.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/mesh/geometry.h"

namespace fdaqc {

/// The one overlap test (docs/method.md §5), used both for counting and for truncating: a face is
/// flipped when |μ| ≥ 1 or μ is not finite (degenerate image).
/// |μ| ≥ 1 or non-finite. It runs on every face of every solve of the correction loop, so the
/// modulus (a hypot) is computed only where the squared modulus does not settle it: |μ|² < 0.999
/// implies |μ| < 1 whatever the rounding, and near 1 the test is the exact |μ| < 1 of the
/// solvers' check (a face with |μ|² < 1 can still have a rounded |μ| of 1).
inline bool is_flipped(const Complex& mu) { return !(std::norm(mu) < 0.999 || std::abs(mu) < 1.0); }

/// μ per face (#F) of the map source mesh → `mapped` (#V by 2). A face whose image is
/// degenerate (f_z = 0) gets a non-finite μ (counted as flipped by is_flipped). Throws
/// InputError if `mapped` has the wrong size or a source face has zero area.
BeltramiField beltrami_coefficient(const TriMesh& source, const Points2& mapped);

/// Same with precomputed source gradients (#F by 6, mesh/geometry.h); allocation-free apart from
/// resizing `mu` to #F.
void beltrami_coefficient(const FaceGradients& gradients,
                          const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces, const Points2& mapped,
                          BeltramiField& mu);

/// Summary of a μ field: flipped = faces with is_flipped(μ); max_abs over finite μ; mean_abs is
/// d_QC (d_qc() below).
struct BeltramiStats {
  int flipped = 0;
  double max_abs = 0.0;
  double mean_abs = 0.0;
};
BeltramiStats beltrami_stats(const BeltramiField& mu);

/// The interior distance of a map, d_QC = (1/|F|) Σ_T |μ(T)| over the faces of the source mesh
/// (paper §3.3, eq. dqc_bee; docs/method.md). The one definition used by the pairwise engine,
/// the map task and the `d_qc` metric plugin: a flipped face (|μ| ≥ 1) counts with its own |μ|,
/// a degenerate image (non-finite μ) counts as |μ| = 1, like a flip. 0 for an empty field.
double d_qc(const BeltramiField& mu);

}  // namespace fdaqc
