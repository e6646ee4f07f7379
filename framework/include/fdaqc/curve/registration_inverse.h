#pragma once
// The registration of the reverse direction (docs/registration.md "One registration per unordered
// pair"): j → i derived from i → j. The correspondence u_ij(t) = (s + γ(t)) mod 1 is a monotone
// bijection of the circle, so j → i is its inverse u_ji = u_ij⁻¹ with the inverse rotation:
//
//   u_ji(t') = s' + γ'(t'),  s' = G⁻¹(-s) mod 1,  γ'(t') = G⁻¹(t' - s) - G⁻¹(-s),
//
// G the periodic extension of γ (G(x + 1) = G(x) + 1), θ' = -θ. The elastic objective is
// invariant under this change of variables, <q_i, R_θ (q_j∘G)√G'> = <q_j, R_-θ (q_i∘G⁻¹)√(G⁻¹)'>,
// so the pair has one distance d(i, j) = d(j, i).
#include "fdaqc/curve/registration_result.h"
#include "fdaqc/curve/srvf.h"

namespace fdaqc {

/// The registration target → source of `forward` (a source → target result): γ' sampled at the
/// N + 1 points k/N of the new source grid (the old target's samples), s' and θ' as above. The
/// inner product and distance are `forward`'s (the same correspondence; the model's value of a
/// pair, docs/registration.md), status is kept, dp_calls is 0 and `message` says it was derived.
///
/// γ' is linear between the new source samples; the exact inverse is linear between the images
/// of the forward warp's knots. They coincide when every knot of u_ij is a target sample (a DP
/// path at an integer start point: every path vertex is a grid point); otherwise γ' is the
/// inverse sampled at the samples, off by less than one sample between them.
///
/// Throws InputError unless forward.gamma has n_samples + 1 finite, non-decreasing values from
/// 0 to 1 and shift is finite.
RegistrationResult invert_registration(const RegistrationResult& forward);

/// The inner product of `result` (source → target) in the one SRVF model of the registrars
/// (docs/registration.md "Continuous start point"): the target re-sampled from its outline with
/// its first sample at `result.shift` (srvf_curve_at_offset()), the warp `result.gamma` on the
/// source grid, at `result.rotation`. Throws InputError for shapes of another size than the
/// result's.
double evaluate_registration(const RegistrationResult& result, const SrvfCurve& source,
                             const SrvfCurve& target);

}  // namespace fdaqc
