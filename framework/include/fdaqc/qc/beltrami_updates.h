#pragma once
// Building blocks of the μ-updates of the overlap correctors (paper §3.1, overlap correction;
// docs/qc.md "Overlap correction"): truncation of |μ| ≥ 1 and two smoothings of a Beltrami field.
#include "fdaqc/core/beltrami_field.h"
#include "fdaqc/core/tri_mesh.h"

namespace fdaqc {

/// Truncation 𝕀(μ) (paper §3.1, eq. truncation) with the one overlap test of docs/qc.md: faces
/// with is_flipped(μ) get δ·μ/|μ| (a non-finite μ, which has no argument, gets 0). With
/// `smooth`, every face's |μ| is then replaced by the mean |μ| over all faces keeping its
/// argument (faces with μ = 0 stay 0), the Teichmüller-like smoothing of the paper. `out` is
/// resized to #F (it may be `mu`). Needs 0 < δ < 1 (InputError otherwise).
void truncate_beltrami(const BeltramiField& mu, double delta, bool smooth, BeltramiField& out);

/// Laplacian smoothing of a Beltrami field on the mesh (the μ smoothing step of Lam and Lui's
/// QC landmark registration, QCLR; docs/qc.md "laplacian_smooth"): `passes` rounds of
/// face → vertex averaging weighted by face area, then vertex → face averaging (the mean of the
/// face's three corners). Each round is a convex average, so |μ| < 1 stays < 1, and a field that
/// is constant over the mesh is unchanged. Unlike the mean-|μ| step it blends the arguments of
/// neighbouring faces as well, so it removes the seams a folded map leaves in arg μ. Needs
/// `mu` finite with #F entries (InputError otherwise) and passes ≥ 0; `out` is resized to #F.
void smooth_beltrami_laplacian(const TriMesh& mesh, const BeltramiField& mu, int passes,
                               BeltramiField& out);

}  // namespace fdaqc
