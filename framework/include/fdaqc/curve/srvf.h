#pragma once
// The one SRVF discretisation of fdaqc (docs/method.md §1): a closed N-gon has a piecewise-constant
// SRVF on the cells [i/N, (i+1)/N): z_i = N·Δp_i / sqrt(|N·Δp_i|), Δp_i = p_{i+1} - p_i (mod N).
// <q1,q2> = (1/N) Σ z1_i·z2_i; ||q||² = length; reconstruction p_{i+1} = p_i + z_i|z_i|/N.
#include <vector>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/types.h"

namespace fdaqc {

/// SRVF cell values of a closed polygon (#N by 2).
Points2 srvf(const ClosedCurve& curve);
/// Inverse of srvf(): the polygon with first point `start` (#N by 2).
ClosedCurve reconstruct(const Points2& q, const Vec2& start = Vec2::Zero());
/// (1/N) Σ z1_i·z2_i; requires equal sizes (InputError otherwise).
double inner_product(const Points2& q1, const Points2& q2);
/// (1/N) Σ z_i|z_i|: zero exactly for closed polygons.
Vec2 closure_residual(const Points2& q);

/// Projects a piecewise-constant SRVF onto closed curves (Newton on the closure condition;
/// docs/method.md §3.6, fdasrsf's project_curve step 0.35-like damping). Returns the number of
/// iterations; throws SolverError if not closed to `tolerance` within `max_iterations`.
int project_to_closed(Points2& q, double tolerance = 1e-12, int max_iterations = 300);

/// A shape prepared for registration: resampled, translated to centroid 0, scaled to unit
/// length (pre-shape), its SRVF and cached values the registrars reuse across pairs.
struct SrvfCurve {
  ClosedCurve preshape;  ///< #N by 2, unit length, centroid at 0, CCW, arc-length samples
  Points2 q;             ///< #N by 2 SRVF of `preshape` (||q||² = 1)
  ClosedCurve original;  ///< the resampled curve in the input's own units
  /// The polygon `original` was sampled from (CCW, input units): sample j of `original` lies at
  /// its normalised arc parameter j/N. Registration re-samples it at continuous start offsets
  /// (docs/registration.md). For srvf_curve_from_samples() it is the samples themselves.
  ClosedCurve outline;
  double length = 0.0;             ///< perimeter of `original`
  Vec2 centroid = Vec2::Zero();    ///< vertex centroid removed from `original`
  std::vector<Complex> q_complex;  ///< z_i as complex numbers x + iy
  std::vector<Complex> q_fft;      ///< forward FFT of q_complex (cached for the rigid table)

  int size() const { return static_cast<int>(q.rows()); }
};

/// Resamples `curve` to `n_samples` points equally spaced in arc length (starting at its first
/// point), normalises and computes the SRVF. Throws InputError for n_samples < 16 or a
/// degenerate curve.
SrvfCurve prepare_srvf_curve(const ClosedCurve& curve, int n_samples);

/// As prepare_srvf_curve() but takes the samples as they are (no resampling; reversed to CCW
/// keeping the first point if needed): for curves that are already the samples wanted, e.g. a
/// rolled or transformed copy of another prepared shape. Throws InputError for fewer than 16
/// points, non-finite coordinates, zero area or zero length.
SrvfCurve srvf_curve_from_samples(const ClosedCurve& samples);

/// The shape re-prepared from its `outline` with the first sample at normalised arc parameter
/// `offset` (any real; wraps) and the same N: the target of a registration with a continuous
/// start point (RegistrationResult::shift). An integer offset k/N gives `shape`'s samples rolled
/// by k (up to rounding). Throws InputError as srvf_curve_from_samples().
SrvfCurve srvf_curve_at_offset(const SrvfCurve& shape, double offset);

}  // namespace fdaqc
