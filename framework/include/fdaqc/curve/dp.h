#pragma once
// The DP kernel shared by the DP registrars (docs/method.md §3.3).
//
// Grid (N+1)×(N+1) over (source index i, target index j) after the seed shift; a path runs from
// (0,0) to (N,N) by steps (a,b), gcd(a,b) = 1, 1 ≤ a,b ≤ M. A step is one linear piece of γ with
// slope b/a. Its weight is the exact integral of the piecewise-constant product (docs/method.md §1)
// along the segment ("DP2" of fdasrsf's dp_grid) in the maximise-inner-product form:
//
//   W(i,j,a,b) = (1/N) Σ_p w_p G[i+dk_p][j+dl_p],   G_kl = <z1_k, R_θ z2_l>,
//
// with a+b-1 taps (one per (source cell, target cell) piece the segment crosses; gcd = 1 makes
// the interior breakpoints m/a and n/b distinct). Parametrise the segment by λ ∈ [0,1]: a piece
// [λ_p, λ_p+1] lies in source cell i+floor(aλ), target cell j+floor(bλ), has source length
// aΔλ/N and the integrand z1·R z2·sqrt(b/a), so w_p = sqrt(ab)·Δλ_p. Summed over a path this
// is exactly WarpEvaluator::inner_product() of the piecewise-linear γ (fdaqc/curve/warp.h).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace fdaqc {

/// One stencil tap of a step: G[i+dk][j+dl] with weight w (without the common 1/N).
struct DpTap {
  int dk = 0;
  int dl = 0;
  float w = 0.0f;
};

/// Step (a,b) and its taps [first_tap, first_tap + n_taps) in DpKernel::taps().
struct DpStep {
  int a = 1;
  int b = 1;
  int first_tap = 0;
  int n_taps = 1;
};

/// Per-row inclusive column bounds lo[i] ≤ j ≤ hi[i], i = 0..N (the band/strip variant).
/// Both must be non-decreasing with 0 ≤ lo[i], hi[i] ≤ N (band_around() builds such bands):
/// the kernel relies on it to touch only the cells and Gram entries a path in the band can use.
struct DpBand {
  std::vector<int> lo;
  std::vector<int> hi;
};

/// Path vertices (i_m, j_m) from (0,0) to (N,N); `score` is the float DP value (times N, i.e.
/// Σ taps, not divided by N). Re-evaluate in double with WarpEvaluator for reporting.
struct DpPath {
  std::vector<int> i;
  std::vector<int> j;
  float score = 0.0f;
};

/// Scratch memory of one DP solve; reuse it across solves in one thread (no allocation once it
/// is laid out for a size N; DpKernel::prepare() re-lays it out when N or M changes).
struct DpWorkspace {
  int n = 0;                          ///< N the buffers are laid out for (0: not yet)
  int max_step = 0;                   ///< M of the kernel that laid them out
  int pad = 0;                        ///< zero (Gram) / unreached (table) columns left of column 0
  int ldg = 0;                        ///< Gram row stride
  int ldt = 0;                        ///< table and arg row stride
  std::vector<float> gram;            ///< N rows: pad zeros, G_k0..G_k(N-1), zeros
  std::vector<float> table;           ///< (N+1) rows of DP values (column j at pad + j)
  std::vector<std::uint8_t> arg;      ///< (N+1) rows of chosen step indices (column j at j)
  std::vector<std::int32_t> tap_off;  ///< per tap: dk·ldg + dl

  /// Row k of the padded Gram matrix: write G_kl at [l], 0 ≤ l < N (after prepare()).
  float* gram_row(int k) { return gram.data() + static_cast<std::size_t>(k) * ldg + pad; }
};

/// Instruction set of the row kernel. kAuto picks the widest the CPU has (AVX-512 > AVX2 >
/// generic SSE2); all give the same path (same per-cell operation order; see dp.cpp).
enum class DpIsa { kAuto, kGeneric, kAvx2, kAvx512 };

class DpKernel {
 public:
  /// Step set of all coprime (a,b), 1 ≤ a,b ≤ max_step, in lexicographic order (M = 7 gives 35
  /// steps). Throws InputError unless 1 ≤ max_step ≤ 20, or if `isa` is not available here.
  explicit DpKernel(int max_step = 7, DpIsa isa = DpIsa::kAuto);

  int max_step() const { return max_step_; }
  const std::vector<DpStep>& steps() const { return steps_; }
  const std::vector<DpTap>& taps() const { return taps_; }
  DpIsa isa() const { return isa_; }
  static bool isa_available(DpIsa isa);
  static const char* isa_name(DpIsa isa);

  /// Maximises Σ_edges Σ_taps w G over monotone lattice paths (0,0)→(N,N).
  /// `gram`: N×N row-major floats with row stride `ld` ≥ N, G[k*ld + l] = <z1_k, R_θ z2_l>.
  /// `band`: optional per-row bounds (N+1 entries each); cells outside it are not used.
  /// Ties are broken deterministically: the first step in steps() order that attains the
  /// maximum wins. Returns false (path untouched) if no path fits in the band.
  /// Throws InputError for N < 2, ld < N, or a band of the wrong size or not monotone.
  bool solve(const float* gram, int n, int ld, const DpBand* band, DpWorkspace& workspace,
             DpPath& path) const;

  /// In-place form for hot loops (no N×N copy): prepare(), write the Gram entries with
  /// workspace.gram_row(k), then solve_prepared(). With a band, only the entries a path in
  /// the band can use must be current: row k, columns [lo[max(0,k-M+1)], hi[min(N,k+M)]) —
  /// see band_gram_columns(); the others may hold any finite values from earlier solves.
  void prepare(int n, DpWorkspace& workspace) const;
  bool solve_prepared(int n, const DpBand* band, DpWorkspace& workspace, DpPath& path) const;

  /// Columns [first, last) of Gram row k that a path inside `band` can use (see above).
  void band_gram_columns(const DpBand& band, int n, int k, int& first, int& last) const;

 private:
  int max_step_;
  DpIsa isa_;
  std::vector<DpStep> steps_;
  std::vector<DpTap> taps_;
  std::vector<int> steps_upto_a_;  ///< [a]: number of steps with step.a ≤ a (steps sorted by a)
};

/// γ(i/N), i = 0..N, of the piecewise-linear warp through the path vertices (j/N at i/N).
Eigen::VectorXd path_to_gamma(const DpPath& path, int n);

/// A strip of half-width `half_width` (in samples) around the target index N·γ(i/N) - delta of
/// a known warp, for the DP at seed s + delta when `gamma` was found at seed s. Clipped to
/// [0,N], with lo[0] = 0 and hi[N] = N, and made monotone so that a path can exist.
DpBand band_around(const Eigen::VectorXd& gamma, int delta, int half_width);

}  // namespace fdaqc
