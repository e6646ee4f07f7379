// DP kernel (SPEC §3.3); the math of the taps is in fdaqc/curve/dp.h.
#include "fdaqc/curve/dp.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "fdaqc/core/errors.h"

namespace fdaqc {

namespace {

constexpr float kUnreached = -1e30f;

#if defined(__x86_64__) && defined(__GNUC__)
#define FDAQC_DP_X86 1
#define FDAQC_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define FDAQC_ALWAYS_INLINE inline
#endif

// Vectors of 8 floats / int32 (GCC vector extensions: one AVX register in the AVX2 build, two
// SSE registers in the default build).
typedef float V8f __attribute__((vector_size(32)));
typedef std::int32_t V8i __attribute__((vector_size(32)));
FDAQC_ALWAYS_INLINE V8f load8(const float* p) {
  V8f v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
FDAQC_ALWAYS_INLINE void store8(float* p, V8f v) { __builtin_memcpy(p, &v, sizeof v); }
FDAQC_ALWAYS_INLINE V8i load8i(const std::int32_t* p) {
  V8i v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
FDAQC_ALWAYS_INLINE void store8i(std::int32_t* p, V8i v) { __builtin_memcpy(p, &v, sizeof v); }

// Row-by-row DP: row i depends only on rows i-M..i-1, so for a fixed step a block of 16
// consecutive columns is two vector accumulators that take the a+b-1 taps (register blocking:
// one load per tap and vector, no store until the compare). Blocks may run past the last
// column of the row into padding; those cells are reset after the row. `gram` is padded to
// row stride ldg ≥ N+16 (zero columns), `table` rows have stride ldt ≥ N+17.
FDAQC_ALWAYS_INLINE void dp_rows_impl(const float* __restrict gram, int n, int ldg, const int* lo,
                                      const int* hi, const DpStep* steps, int n_steps,
                                      const DpTap* taps, float* __restrict table, int ldt,
                                      std::uint8_t* __restrict arg,
                                      std::int32_t* __restrict argrow) {
  for (int j = 0; j < ldt; ++j) table[j] = kUnreached;
  table[0] = 0.0f;
  for (int i = 1; i <= n; ++i) {
    float* __restrict best = table + static_cast<std::ptrdiff_t>(i) * ldt;
    for (int j = 0; j < ldt; ++j) {
      best[j] = kUnreached;
      argrow[j] = 0;
    }
    const int row_lo = lo ? lo[i] : 0;
    const int row_hi = hi ? hi[i] : n;
    for (int s = 0; s < n_steps; ++s) {
      const int a = steps[s].a, b = steps[s].b;
      if (a > i) continue;
      const int r0 = i - a;
      const int jlo = b > row_lo ? b : row_lo;
      if (jlo > row_hi) continue;
      const float* prev = table + static_cast<std::ptrdiff_t>(r0) * ldt;
      const DpTap* t = taps + steps[s].first_tap;
      const int nt = steps[s].n_taps;
      const V8i sv = {s, s, s, s, s, s, s, s};
      for (int j0 = jlo; j0 <= row_hi; j0 += 16) {
        V8f acc0 = load8(prev + (j0 - b));
        V8f acc1 = load8(prev + (j0 - b + 8));
        for (int p = 0; p < nt; ++p) {
          const float* g =
              gram + static_cast<std::ptrdiff_t>(r0 + t[p].dk) * ldg + (j0 + t[p].dl - b);
          const float w = t[p].w;
          acc0 += w * load8(g);
          acc1 += w * load8(g + 8);
        }
        const V8f b0 = load8(best + j0), b1 = load8(best + j0 + 8);
        const V8i m0 = acc0 > b0, m1 = acc1 > b1;
        store8(best + j0, m0 ? acc0 : b0);
        store8(best + j0 + 8, m1 ? acc1 : b1);
        store8i(argrow + j0, m0 ? sv : load8i(argrow + j0));
        store8i(argrow + j0 + 8, m1 ? sv : load8i(argrow + j0 + 8));
      }
    }
    for (int j = row_hi + 1; j < ldt; ++j) best[j] = kUnreached;
    std::uint8_t* __restrict arow = arg + static_cast<std::ptrdiff_t>(i) * (n + 1);
    for (int j = 0; j <= n; ++j) arow[j] = static_cast<std::uint8_t>(argrow[j]);
  }
}

#define FDAQC_DP_ARGS                                                                              \
  const float *__restrict gram, int n, int ldg, const int *lo, const int *hi, const DpStep *steps, \
      int n_steps, const DpTap *taps, float *__restrict table, int ldt,                            \
      std::uint8_t *__restrict arg, std::int32_t *__restrict argrow
#define FDAQC_DP_PASS gram, n, ldg, lo, hi, steps, n_steps, taps, table, ldt, arg, argrow

void dp_rows_default(FDAQC_DP_ARGS) { dp_rows_impl(FDAQC_DP_PASS); }
#ifdef FDAQC_DP_X86
// The same kernel compiled for AVX2 (8 floats per vector), chosen at run time: the build does
// not assume -march=native (FDAQC_NATIVE is off by default).
__attribute__((target("avx2,fma"))) void dp_rows_avx2(FDAQC_DP_ARGS) {
  dp_rows_impl(FDAQC_DP_PASS);
}
#endif

void dp_rows(FDAQC_DP_ARGS) {
#ifdef FDAQC_DP_X86
  static const bool has_avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (has_avx2) return dp_rows_avx2(FDAQC_DP_PASS);
#endif
  dp_rows_default(FDAQC_DP_PASS);
}

}  // namespace

DpKernel::DpKernel(int max_step) : max_step_(max_step) {
  if (max_step < 1 || max_step > 20)
    throw InputError("DpKernel: max_step must be in [1, 20], got " + std::to_string(max_step));
  for (int a = 1; a <= max_step; ++a) {
    for (int b = 1; b <= max_step; ++b) {
      if (std::gcd(a, b) != 1) continue;
      DpStep st;
      st.a = a;
      st.b = b;
      st.first_tap = static_cast<int>(taps_.size());
      // Breakpoints λ = m/a, n/b in (0,1), distinct because gcd(a,b) = 1.
      std::vector<double> lam{0.0, 1.0};
      for (int m = 1; m < a; ++m) lam.push_back(static_cast<double>(m) / a);
      for (int m = 1; m < b; ++m) lam.push_back(static_cast<double>(m) / b);
      std::sort(lam.begin(), lam.end());
      const double scale = std::sqrt(static_cast<double>(a) * b);
      for (std::size_t p = 0; p + 1 < lam.size(); ++p) {
        const double mid = 0.5 * (lam[p] + lam[p + 1]);
        DpTap tap;
        tap.dk = static_cast<int>(std::floor(a * mid));
        tap.dl = static_cast<int>(std::floor(b * mid));
        tap.w = static_cast<float>(scale * (lam[p + 1] - lam[p]));
        taps_.push_back(tap);
      }
      st.n_taps = static_cast<int>(taps_.size()) - st.first_tap;
      steps_.push_back(st);
    }
  }
}

bool DpKernel::solve(const float* gram, int n, int ld, const DpBand* band, DpWorkspace& ws,
                     DpPath& path) const {
  if (n < 2) throw InputError("DpKernel::solve: N must be >= 2, got " + std::to_string(n));
  if (ld < n) throw InputError("DpKernel::solve: row stride smaller than N");
  if (band &&
      (static_cast<int>(band->lo.size()) != n + 1 || static_cast<int>(band->hi.size()) != n + 1))
    throw InputError("DpKernel::solve: band must have N+1 rows");
  // Padded copies: gram rows of stride ldg (zero columns past N), table rows of stride ldt.
  const int ldg = n + 16;
  const int ldt = n + 1 + 16;
  const std::size_t gsize = static_cast<std::size_t>(n) * ldg;
  if (ws.gram.size() < gsize) ws.gram.assign(gsize, 0.0f);
  for (int k = 0; k < n; ++k) {
    float* dst = ws.gram.data() + static_cast<std::size_t>(k) * ldg;
    std::copy(gram + static_cast<std::size_t>(k) * ld, gram + static_cast<std::size_t>(k) * ld + n,
              dst);
    std::fill(dst + n, dst + ldg, 0.0f);
  }
  const std::size_t tsize = static_cast<std::size_t>(n + 1) * ldt;
  if (ws.table.size() < tsize) ws.table.resize(tsize);
  const std::size_t cells = static_cast<std::size_t>(n + 1) * (n + 1);
  if (ws.arg.size() < cells) ws.arg.resize(cells);
  if (ws.argrow.size() < static_cast<std::size_t>(ldt)) ws.argrow.resize(ldt);
  dp_rows(ws.gram.data(), n, ldg, band ? band->lo.data() : nullptr,
          band ? band->hi.data() : nullptr, steps_.data(), static_cast<int>(steps_.size()),
          taps_.data(), ws.table.data(), ldt, ws.arg.data(), ws.argrow.data());
  const float final_value = ws.table[static_cast<std::size_t>(n) * ldt + n];
  if (!(final_value > 0.5f * kUnreached)) return false;
  path.i.clear();
  path.j.clear();
  int i = n, j = n;
  while (i > 0 || j > 0) {
    path.i.push_back(i);
    path.j.push_back(j);
    const DpStep& st = steps_[ws.arg[static_cast<std::size_t>(i) * (n + 1) + j]];
    i -= st.a;
    j -= st.b;
    if (i < 0 || j < 0) throw SolverError("DpKernel::solve: broken back-pointer chain");
  }
  path.i.push_back(0);
  path.j.push_back(0);
  std::reverse(path.i.begin(), path.i.end());
  std::reverse(path.j.begin(), path.j.end());
  path.score = final_value;
  return true;
}

Eigen::VectorXd path_to_gamma(const DpPath& path, int n) {
  if (path.i.size() < 2 || path.i.front() != 0 || path.i.back() != n || path.j.back() != n)
    throw InputError("path_to_gamma: path must run from (0,0) to (N,N)");
  Eigen::VectorXd g(n + 1);
  for (std::size_t m = 0; m + 1 < path.i.size(); ++m) {
    const int i0 = path.i[m], i1 = path.i[m + 1];
    const int j0 = path.j[m], j1 = path.j[m + 1];
    for (int i = i0; i < i1; ++i)
      g[i] = (j0 + static_cast<double>(j1 - j0) * (i - i0) / (i1 - i0)) / n;
  }
  g[n] = 1.0;
  g[0] = 0.0;
  return g;
}

DpBand band_around(const Eigen::VectorXd& gamma, int delta, int half_width) {
  const int n = static_cast<int>(gamma.size()) - 1;
  if (n < 2) throw InputError("band_around: gamma needs at least 3 samples");
  DpBand band;
  band.lo.resize(n + 1);
  band.hi.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double c = n * gamma[i] - delta;
    band.lo[i] = std::clamp(static_cast<int>(std::floor(c)) - half_width, 0, n);
    band.hi[i] = std::clamp(static_cast<int>(std::ceil(c)) + half_width, 0, n);
  }
  band.lo[0] = 0;
  band.hi[n] = n;
  // Monotone bounds: a monotone path inside must stay feasible.
  for (int i = 1; i <= n; ++i) band.hi[i] = std::max(band.hi[i], band.hi[i - 1]);
  for (int i = n - 1; i >= 0; --i) band.lo[i] = std::min(band.lo[i], band.lo[i + 1]);
  return band;
}

}  // namespace fdaqc
