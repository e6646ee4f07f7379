// All-shift rigid table (docs/method.md §3.4).
#include "fdaqc/curve/rigid.h"

#include <cmath>
#include <string>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/fft.h"
#include "fdaqc/curve/warp.h"

namespace fdaqc {

namespace {

RigidShiftTable from_correlation(std::vector<Complex> c) {
  RigidShiftTable t;
  const int n = static_cast<int>(c.size());
  t.score.resize(n);
  t.theta.resize(n);
  for (int s = 0; s < n; ++s) {
    t.score[s] = std::abs(c[s]) / n;
    t.theta[s] = best_rotation(c[s]);
  }
  t.correlation = std::move(c);
  return t;
}

}  // namespace

int RigidShiftTable::best() const {
  int b = 0;
  for (int s = 1; s < size(); ++s)
    if (score[s] > score[b]) b = s;
  return b;
}

RigidShiftTable rigid_shift_table(const SrvfCurve& source, const SrvfCurve& target) {
  const std::size_t n = source.q_complex.size();
  if (n == 0 || n != target.q_complex.size())
    throw InputError("rigid_shift_table: source and target need the same non-zero size (" +
                     std::to_string(n) + " vs " + std::to_string(target.q_complex.size()) + ")");
  if (source.q_fft.size() != n || target.q_fft.size() != n)
    throw InputError("rigid_shift_table: missing FFT cache (use prepare_srvf_curve)");
  std::vector<Complex> prod(n);
  for (std::size_t f = 0; f < n; ++f) prod[f] = std::conj(source.q_fft[f]) * target.q_fft[f];
  return from_correlation(fft_inverse(prod));
}

RigidShiftTable rigid_shift_table_direct(const std::vector<Complex>& z1,
                                         const std::vector<Complex>& z2) {
  const std::size_t n = z1.size();
  if (n == 0 || n != z2.size())
    throw InputError("rigid_shift_table_direct: sizes differ or are zero");
  std::vector<Complex> c(n, 0.0);
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t k = 0; k < n; ++k) c[s] += z2[(k + s) % n] * std::conj(z1[k]);
  return from_correlation(std::move(c));
}

}  // namespace fdaqc
