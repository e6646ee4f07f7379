// FFTW3 wrapper (see fdaqc/curve/fft.h).
#include "fdaqc/curve/fft.h"

#include <fftw3.h>

#include <map>
#include <mutex>
#include <utility>

#include "fdaqc/core/errors.h"

namespace fdaqc {

namespace {

std::mutex& plan_mutex() {
  static std::mutex m;
  return m;
}

// One plan per (size, direction), kept for the life of the process. FFTW_UNALIGNED lets the
// plan run on any std::vector<std::complex<double>> buffer (layout-compatible with fftw_complex).
fftw_plan plan_for(int n, int sign) {
  std::lock_guard<std::mutex> lock(plan_mutex());
  static std::map<std::pair<int, int>, fftw_plan> plans;
  auto it = plans.find({n, sign});
  if (it != plans.end()) return it->second;
  std::vector<Complex> a(n), b(n);
  fftw_plan p = fftw_plan_dft_1d(n, reinterpret_cast<fftw_complex*>(a.data()),
                                 reinterpret_cast<fftw_complex*>(b.data()), sign,
                                 FFTW_ESTIMATE | FFTW_UNALIGNED);
  if (!p) throw SolverError("FFTW could not create a plan of size " + std::to_string(n));
  plans.emplace(std::make_pair(n, sign), p);
  return p;
}

std::vector<Complex> run(const std::vector<Complex>& x, int sign) {
  if (x.empty()) throw InputError("fft: empty input");
  const int n = static_cast<int>(x.size());
  fftw_plan p = plan_for(n, sign);
  std::vector<Complex> in = x, out(n);
  fftw_execute_dft(p, reinterpret_cast<fftw_complex*>(in.data()),
                   reinterpret_cast<fftw_complex*>(out.data()));
  return out;
}

}  // namespace

std::vector<Complex> fft_forward(const std::vector<Complex>& x) { return run(x, FFTW_FORWARD); }

std::vector<Complex> fft_inverse(const std::vector<Complex>& x) {
  std::vector<Complex> y = run(x, FFTW_BACKWARD);
  const double inv = 1.0 / static_cast<double>(y.size());
  for (auto& v : y) v *= inv;
  return y;
}

}  // namespace fdaqc
