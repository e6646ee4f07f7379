#pragma once
// All-shift rigid table (docs/method.md §3.4): for every integer seed s,
//   c(s) = Σ_k z2[(k+s) mod N] · conj(z1[k]),   max_θ <q1, R_θ q2^(s)> = |c(s)|/N at θ_s = -arg
//   c(s),
// with R_θ z = e^{iθ} z applied to the target. One circular cross-correlation by FFT using the
// cached transforms in SrvfCurve (c = IFFT(conj(Z1)·Z2)), O(N log N), no per-shift SVD.
#include <vector>

#include "fdaqc/core/types.h"
#include "fdaqc/curve/srvf.h"

namespace fdaqc {

struct RigidShiftTable {
  std::vector<Complex> correlation;  ///< c(s), s = 0..N-1
  std::vector<double> score;         ///< |c(s)|/N: best rigid inner product at seed s
  std::vector<double> theta;         ///< θ_s = -arg c(s)

  int size() const { return static_cast<int>(score.size()); }
  /// Seed with the largest score (smallest index on ties).
  int best() const;
};

/// Table from the cached FFTs of prepared shapes. Throws InputError on a size mismatch or
/// missing FFT cache.
RigidShiftTable rigid_shift_table(const SrvfCurve& source, const SrvfCurve& target);
/// The same table by the O(N²) direct sum (reference for tests; any equal-size cell lists).
RigidShiftTable rigid_shift_table_direct(const std::vector<Complex>& z1,
                                         const std::vector<Complex>& z2);

}  // namespace fdaqc
