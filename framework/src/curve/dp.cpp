// DP kernel (docs/method.md §3.3); the math of the taps is in fdaqc/curve/dp.h.
#include "fdaqc/curve/dp.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "fdaqc/core/errors.h"

namespace fdaqc {

namespace {

constexpr float kUnreached = -1e30f;
// Widest column block of any kernel build (2 vectors of 16 floats): the padding of the Gram
// and table rows must hold one block past column N.
constexpr int kMaxBlock = 32;

#if defined(__x86_64__) && defined(__GNUC__)
#define FDAQC_DP_X86 1
#endif
#define FDAQC_ALWAYS_INLINE inline __attribute__((always_inline))

// GCC vector extensions: 4 floats (SSE2, the generic build), 8 floats (AVX2) and 16 floats
// (AVX-512).
typedef float V4f __attribute__((vector_size(16)));
typedef std::int32_t V4i __attribute__((vector_size(16)));
typedef std::uint8_t V4b __attribute__((vector_size(4)));
typedef float V8f __attribute__((vector_size(32)));
typedef std::int32_t V8i __attribute__((vector_size(32)));
typedef std::uint8_t V8b __attribute__((vector_size(8)));
typedef float V16f __attribute__((vector_size(64)));
typedef std::int32_t V16i __attribute__((vector_size(64)));
typedef std::uint8_t V16b __attribute__((vector_size(16)));

template <class VF>
struct VecTraits;
template <>
struct VecTraits<V4f> {
  using VI = V4i;
  using VB = V4b;
  static constexpr int kLanes = 4;
};
template <>
struct VecTraits<V8f> {
  using VI = V8i;
  using VB = V8b;
  static constexpr int kLanes = 8;
};
template <>
struct VecTraits<V16f> {
  using VI = V16i;
  using VB = V16b;
  static constexpr int kLanes = 16;
};

// Loads by out-parameter: returning a vector type from a function compiled without AVX would
// change the ABI (-Wpsabi); these are always inlined into the ISA-specific kernels anyway.
template <class V, class T>
FDAQC_ALWAYS_INLINE void load(V& v, const T* p) {
  __builtin_memcpy(&v, p, sizeof v);
}
template <class V, class T>
FDAQC_ALWAYS_INLINE void store(T* p, V v) {
  __builtin_memcpy(p, &v, sizeof v);
}

struct DpProblem {
  const float* gram;  // at column 0 of row 0 (pad zero columns to the left)
  int n, ldg, ldt, m;
  const int* lo;  // nullptr: full grid
  const int* hi;
  const DpStep* steps;
  const int* steps_upto_a;
  const DpTap* taps;
  const std::int32_t* tap_off;  // dk·ldg + dl per tap
  float* table;                 // at column 0 of row 0 (pad unreached columns to the left)
  std::uint8_t* arg;
};

// Row-by-row DP (docs/method.md §3.3): row i depends only on rows i-M..i-1. For each block of
// 2·lanes consecutive columns of row i, the steps are taken in order and each is two vector
// accumulators over its a+b-1 taps (register blocking: one load per tap and vector); the
// running maximum and its step index stay in registers (strict >: the first step in order that
// attains the maximum wins, the documented tie rule). Every cell is computed by the same
// operation sequence (prev, then taps in order) in every build, so the generic, AVX2 and
// AVX-512 kernels choose the same path.
//
// Bounds: a block reads row i-a at columns j-b ≥ lo[i]-M (left padding, unreached) up to
// hi[i]+block-2, so row r must hold "unreached" outside its band on [lo[r]-M, hi[r+M]+block);
// blocks past hi[i] compute garbage cells that are reset after the row. Work per row is
// O(band width + M + block), so strip DPs cost in proportion to the strip.
template <class VF>
FDAQC_ALWAYS_INLINE void dp_rows_impl(const DpProblem& P) {
  using VI = typename VecTraits<VF>::VI;
  using VB = typename VecTraits<VF>::VB;
  constexpr int W = VecTraits<VF>::kLanes;
  constexpr int BW = 2 * W;
  const int n = P.n, m = P.m;
  const VF unreached = VF{} + kUnreached;
  auto lo_of = [&](int r) { return P.lo ? P.lo[r] : 0; };
  auto hi_of = [&](int r) { return P.hi ? P.hi[r] : n; };
  auto fill_unreached = [&](float* row, int from, int to) {
    from = std::max(from, -m);
    to = std::min(to, n + 1 + kMaxBlock);
    for (int j = from; j < to; ++j) row[j] = kUnreached;
  };
  {
    float* row0 = P.table;
    fill_unreached(row0, lo_of(0) - m, hi_of(std::min(n, m)) + BW);
    if (lo_of(0) == 0) row0[0] = 0.0f;
  }
  for (int i = 1; i <= n; ++i) {
    float* __restrict best = P.table + static_cast<std::ptrdiff_t>(i) * P.ldt;
    std::uint8_t* __restrict arow = P.arg + static_cast<std::ptrdiff_t>(i) * P.ldt;
    const int row_lo = lo_of(i), row_hi = hi_of(i);
    const int reach_hi = hi_of(std::min(n, i + m)) + BW;
    fill_unreached(best, row_lo - m, reach_hi);
    const int n_steps = P.steps_upto_a[std::min(i, m)];
    for (int j0 = row_lo; j0 <= row_hi; j0 += BW) {
      VF b0 = unreached, b1 = unreached;
      VI s0 = VI{}, s1 = VI{};
      for (int s = 0; s < n_steps; ++s) {
        const int a = P.steps[s].a, b = P.steps[s].b;
        const std::ptrdiff_t base_t = static_cast<std::ptrdiff_t>(i - a) * P.ldt + (j0 - b);
        const std::ptrdiff_t base_g = static_cast<std::ptrdiff_t>(i - a) * P.ldg + (j0 - b);
        VF acc0, acc1, g0, g1;
        load(acc0, P.table + base_t);
        load(acc1, P.table + base_t + W);
        const int t0 = P.steps[s].first_tap, t1 = t0 + P.steps[s].n_taps;
        for (int p = t0; p < t1; ++p) {
          const float* g = P.gram + base_g + P.tap_off[p];
          const float w = P.taps[p].w;
          load(g0, g);
          load(g1, g + W);
          acc0 += w * g0;
          acc1 += w * g1;
        }
        const VI m0 = acc0 > b0, m1 = acc1 > b1;
        b0 = m0 ? acc0 : b0;
        b1 = m1 ? acc1 : b1;
        s0 = m0 ? (VI{} + s) : s0;
        s1 = m1 ? (VI{} + s) : s1;
      }
      store(best + j0, b0);
      store(best + j0 + W, b1);
      store(arow + j0, __builtin_convertvector(s0, VB));
      store(arow + j0 + W, __builtin_convertvector(s1, VB));
    }
    fill_unreached(best, row_hi + 1, reach_hi);
  }
}

// Generic build: native SSE2 width (wider generic vectors are lowered to slow element code).
void dp_rows_generic(const DpProblem& p) { dp_rows_impl<V4f>(p); }
#ifdef FDAQC_DP_X86
// The same kernel compiled for AVX2 and for AVX-512, chosen at run time: the build does not
// assume -march=native (FDAQC_NATIVE is off by default).
__attribute__((target("avx2,fma"))) void dp_rows_avx2(const DpProblem& p) { dp_rows_impl<V8f>(p); }
__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,avx2,fma"))) void dp_rows_avx512(
    const DpProblem& p) {
  dp_rows_impl<V16f>(p);
}
#endif

void dp_rows(DpIsa isa, const DpProblem& p) {
  switch (isa) {
#ifdef FDAQC_DP_X86
    case DpIsa::kAvx512:
      return dp_rows_avx512(p);
    case DpIsa::kAvx2:
      return dp_rows_avx2(p);
#endif
    default:
      return dp_rows_generic(p);
  }
}

DpIsa best_isa() {
#ifdef FDAQC_DP_X86
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq"))
    return DpIsa::kAvx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return DpIsa::kAvx2;
#endif
  return DpIsa::kGeneric;
}

}  // namespace

bool DpKernel::isa_available(DpIsa isa) {
  static const DpIsa best = best_isa();
  switch (isa) {
    case DpIsa::kAuto:
    case DpIsa::kGeneric:
      return true;
    case DpIsa::kAvx2:
      return best == DpIsa::kAvx2 || best == DpIsa::kAvx512;
    case DpIsa::kAvx512:
      return best == DpIsa::kAvx512;
  }
  return false;
}

const char* DpKernel::isa_name(DpIsa isa) {
  switch (isa) {
    case DpIsa::kAuto:
      return "auto";
    case DpIsa::kGeneric:
      return "generic";
    case DpIsa::kAvx2:
      return "avx2";
    case DpIsa::kAvx512:
      return "avx512";
  }
  return "?";
}

DpKernel::DpKernel(int max_step, DpIsa isa) : max_step_(max_step), isa_(isa) {
  if (max_step < 1 || max_step > 20)
    throw InputError("DpKernel: max_step must be in [1, 20], got " + std::to_string(max_step));
  if (!isa_available(isa))
    throw InputError(std::string("DpKernel: instruction set ") + isa_name(isa) +
                     " is not available on this CPU");
  if (isa_ == DpIsa::kAuto) isa_ = best_isa();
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
  steps_upto_a_.assign(max_step + 1, 0);
  for (const DpStep& st : steps_)
    for (int a = st.a; a <= max_step; ++a) ++steps_upto_a_[a];
}

void DpKernel::prepare(int n, DpWorkspace& ws) const {
  if (n < 2) throw InputError("DpKernel: N must be >= 2, got " + std::to_string(n));
  // Left padding ≥ M (reads at column j-b ≥ -M), right padding one block past column N.
  const int pad = (max_step_ + 15) / 16 * 16;
  const int ldt = (pad + n + 1 + kMaxBlock + 15) / 16 * 16;
  if (ws.n == n && ws.max_step == max_step_ && ws.ldt == ldt) return;
  ws.n = n;
  ws.max_step = max_step_;
  ws.pad = pad;
  ws.ldg = ldt;
  ws.ldt = ldt;
  // Zeros everywhere: the padding must stay zero/finite, and entries a band DP does not
  // refresh must be finite (they only reach cells outside the band, which are reset).
  ws.gram.assign(static_cast<std::size_t>(n) * ws.ldg, 0.0f);
  ws.table.assign(static_cast<std::size_t>(n + 1) * ldt, kUnreached);
  ws.arg.assign(static_cast<std::size_t>(n + 1) * ldt, 0);
  ws.tap_off.resize(taps_.size());
  for (std::size_t p = 0; p < taps_.size(); ++p) ws.tap_off[p] = taps_[p].dk * ws.ldg + taps_[p].dl;
}

void DpKernel::band_gram_columns(const DpBand& band, int n, int k, int& first, int& last) const {
  first = std::clamp(band.lo[std::max(0, k - max_step_ + 1)], 0, n);
  last = std::clamp(band.hi[std::min(n, k + max_step_)], first, n);
}

bool DpKernel::solve(const float* gram, int n, int ld, const DpBand* band, DpWorkspace& ws,
                     DpPath& path) const {
  if (n < 2) throw InputError("DpKernel::solve: N must be >= 2, got " + std::to_string(n));
  if (ld < n) throw InputError("DpKernel::solve: row stride smaller than N");
  prepare(n, ws);
  for (int k = 0; k < n; ++k)
    std::copy(gram + static_cast<std::size_t>(k) * ld, gram + static_cast<std::size_t>(k) * ld + n,
              ws.gram_row(k));
  return solve_prepared(n, band, ws, path);
}

bool DpKernel::solve_prepared(int n, const DpBand* band, DpWorkspace& ws, DpPath& path) const {
  if (ws.n != n || ws.max_step != max_step_)
    throw InputError("DpKernel::solve_prepared: workspace not prepared for this N");
  if (band) {
    if (static_cast<int>(band->lo.size()) != n + 1 || static_cast<int>(band->hi.size()) != n + 1)
      throw InputError("DpKernel::solve: band must have N+1 rows");
    for (int i = 0; i <= n; ++i) {
      if (band->lo[i] < 0 || band->hi[i] > n ||
          (i > 0 && (band->lo[i] < band->lo[i - 1] || band->hi[i] < band->hi[i - 1])))
        throw InputError("DpKernel::solve: band bounds must be non-decreasing within [0, N] (row " +
                         std::to_string(i) + ")");
    }
  }
  DpProblem p;
  p.gram = ws.gram.data() + ws.pad;
  p.n = n;
  p.ldg = ws.ldg;
  p.ldt = ws.ldt;
  p.m = max_step_;
  p.lo = band ? band->lo.data() : nullptr;
  p.hi = band ? band->hi.data() : nullptr;
  p.steps = steps_.data();
  p.steps_upto_a = steps_upto_a_.data();
  p.taps = taps_.data();
  p.tap_off = ws.tap_off.data();
  p.table = ws.table.data() + ws.pad;
  p.arg = ws.arg.data();
  dp_rows(isa_, p);
  const float final_value = p.table[static_cast<std::size_t>(n) * ws.ldt + n];
  if (!(final_value > 0.5f * kUnreached)) return false;
  path.i.clear();
  path.j.clear();
  int i = n, j = n;
  while (i > 0 || j > 0) {
    path.i.push_back(i);
    path.j.push_back(j);
    const DpStep& st = steps_[ws.arg[static_cast<std::size_t>(i) * ws.ldt + j]];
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
