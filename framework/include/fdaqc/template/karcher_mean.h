#pragma once
// The elastic mean outline of a collection (docs/template.md, docs/method.md §1, §3.6): the Karcher
// mean in the SRVF shape space of closed curves, modulo translation, scale, rotation, start point
// and re-parameterisation. Each iteration registers the current mean onto every shape with the
// configured registrar (the same registration as a pair's map), takes the shooting vectors
//
//   v_i = θ_i / sin θ_i · (q_i* − cos θ_i · q̄),   θ_i = arccos <q̄, q_i*>
//
// of the registered shapes q_i* at the mean q̄ (the inverse exponential map of the pre-shape
// sphere), averages them, and steps along the mean shooting vector v̄ by the exponential map
//
//   q̄ ← cos(ε|v̄|) q̄ + sin(ε|v̄|) v̄/|v̄|,
//
// projected back onto closed curves and re-sampled by arc length, until |v̄_h| < tolerance.
//
// v̄_h is the horizontal part of v̄ (horizontal_parts()): v̄ minus its projection onto the
// directions along the orbit of q̄ (re-parameterisations and rotation). It is the gradient of the
// Karcher cost (1/n) Σ θ_i² in the quotient shape space: with exact registrations every v_i is
// horizontal (the first-order optimality of the registration), so the vertical part of v̄ is what
// the registrations on a sample grid leave of parameterisation mismatch, not shape change. A
// registration that is off its optimum by δγ changes v_i along the orbit to first order, which the
// projection removes; the step is taken along v̄_h and its norm is the convergence test.
// The registered shapes q_i* are built exactly as the boundary of the morph builds its target
// (morph/boundary_path.h), so a shooting vector is the initial velocity of that morph's path.
#include <functional>
#include <limits>
#include <vector>

#include "fdaqc/core/types.h"
#include "fdaqc/curve/registration_result.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

/// The shooting vector of one shape at a mean (pre-shape units).
struct ShootingVector {
  RegistrationResult registration;  ///< mean (source) onto the shape (target)
  Points2 velocity;                 ///< #N by 2: v_i (tangent at q̄, <v_i, q̄> = 0)
  double distance = 0.0;            ///< θ_i = |v_i| (rad)
};

/// What one registration round measured (karcher.csv).
struct KarcherRound {
  int iterations = 0;          ///< updates done before this round's registrations
  double gradient_norm = 0.0;  ///< |v̄_h|: the horizontal part of the mean shooting vector (rad)
  /// |v̄ − v̄_h|: the part removed, along the orbit of q̄ (not shape change) and normal to the
  /// closed curves (undone by the closure projection)
  double vertical_norm = 0.0;
  double cost = 0.0;  ///< (1/n) Σ θ_i²
  double step = 0.0;  ///< ε of the update that led here (0 for the first round)
  /// What KarcherOptions::companion reported for this round (e.g. how far the mean landmarks
  /// moved); NaN without a companion or when it has nothing to compare with yet.
  double companion_change = std::numeric_limits<double>::quiet_NaN();
  /// η measured at this round's mean (KarcherOptions::noise_factor), NaN if not measured.
  double noise_floor = std::numeric_limits<double>::quiet_NaN();
  double previous_gradient_norm = std::numeric_limits<double>::quiet_NaN();  ///< round before
};

/// The iterate of one round: the mean, the polygon it was prepared from (prepare_srvf_curve();
/// empty for the starting shape of the collection) and the registrations at it.
struct KarcherIterate {
  const SrvfCurve& mean;
  const Points2& source;
  const std::vector<ShootingVector>& shapes;
};

struct KarcherOptions {
  int max_iterations = 30;  ///< exponential-map updates at most
  double tolerance = 1e-4;  ///< stop when |v̄_h| (rad, pre-shape sphere) is below it
  double step = 1.0;        ///< ε of the update (halved whenever the mean cost increases)
  /// The registrations' noise floor η of the gradient (KarcherMean::noise_floor) is measured
  /// at a mean whose |v̄_h| fell by less than `plateau_ratio` from the round before (one more
  /// registration round, of the shapes sampled half a sample later from their outlines,
  /// srvf_curve_at_offset()); the iteration ends with
  /// `at_noise_floor` when |v̄_h| ≤ noise_factor · η: the gradient is then indistinguishable
  /// from the error the registrations put into it. noise_factor = 0: never measured.
  double noise_factor = 2.0;
  double plateau_ratio = 0.8;
  /// Resume: |v̄_h| of the round before the one resumed from (KarcherRound::previous_gradient_norm).
  double previous_gradient = std::numeric_limits<double>::quiet_NaN();
  int max_halvings = 3;  ///< halvings of ε tried (one registration round each) before `stalled`
  int initial = 0;       ///< index of the shape the iteration starts from
  int threads = 1;       ///< registrations in parallel; the result does not depend on it
  int smoothing = 2;     ///< half-width of the correspondence smoothing (smoothed_targets())
  /// Resume: the polygon the mean to start from was prepared from (#N by 2, an earlier run's
  /// KarcherIterate::source) instead of shapes[initial], with the updates already done before it.
  Points2 start;
  int iterations_done = 0;
  /// An estimate iterated with the outline (the mean landmarks, template_maps.h): called after
  /// every accepted round with its iterate, returns how much the estimate changed since the
  /// previous round (NaN: nothing to compare with yet). With a companion, `converged` needs
  /// the change below `companion_tolerance` as well as |v̄_h| < tolerance.
  std::function<double(const KarcherIterate&)> companion;
  double companion_tolerance = 1e-3;
  /// Called after every accepted registration round (after the companion) with what it
  /// measured and its iterate (e.g. to checkpoint the mean for a resume: prepare_srvf_curve()
  /// of `source` gives the same mean bit for bit; or to report progress).
  std::function<void(const KarcherRound& round, const KarcherIterate& iterate)> on_round;
  /// Throws InputError naming the field: max_iterations < 0, tolerance ≤ 0, step outside (0, 1].
  void validate() const;
};

struct KarcherMean {
  SrvfCurve mean;                      ///< the mean pre-shape (unit length, centroid 0)
  std::vector<ShootingVector> shapes;  ///< #n, at `mean` (the last iteration's registrations)
  int iterations = 0;                  ///< exponential-map updates done
  bool converged = false;              ///< |v̄_h| < tolerance
  /// No step along v̄_h (down to 2^-max_halvings of `step`) lowered the mean cost: a stationary
  /// point as far as the registrations resolve it.
  bool stalled = false;
  /// |v̄_h| ≤ noise_factor · noise_floor at `mean` (KarcherOptions::noise_factor).
  bool at_noise_floor = false;
  double gradient_norm = 0.0;  ///< |v̄_h| at `mean`
  double vertical_norm = 0.0;  ///< |v̄ − v̄_h| at `mean`
  /// The part of |v̄_h| that is registration error, not shape: |v̄_h(A) − v̄_h(B)| / √2 at
  /// `mean` for two samplings A, B of the shapes half a sample apart (the same curves; NaN if
  /// KarcherOptions::noise_factor = 0).
  double noise_floor = std::numeric_limits<double>::quiet_NaN();
  double cost = 0.0;                     ///< (1/n) Σ θ_i² at `mean`
  std::vector<double> gradient_history;  ///< |v̄_h| of every accepted registration round
  std::vector<KarcherRound> rounds;      ///< every accepted registration round
  double mean_length = 0.0;              ///< arithmetic mean of the shapes' perimeters
  Vec2 mean_centroid = Vec2::Zero();     ///< mean of the shapes' vertex centroids

  /// The mean outline in the collection's coordinates: pre-shape × mean_length + mean_centroid.
  Points2 outline() const;
};

/// SRVF (#N by 2, unit length) of the polygon `points` after removing its vertex centroid and
/// scaling it to unit length, rotated by R_rotation: the registered shape of morph/boundary_path.h.
/// Throws InputError for a zero-length polygon.
Points2 registered_srvf(const Points2& points, double rotation);

/// Inverse exponential map of the pre-shape sphere at `base` (both #N by 2, unit length).
Points2 shooting_vector(const Points2& base, const Points2& q, double* angle = nullptr);

/// Exponential map at `base` along tangent `v`, projected onto closed curves and rescaled to unit
/// length: a closed pre-shape SRVF. Throws SolverError if the closure projection fails.
Points2 exponential_map(const Points2& base, const Points2& v);

/// The pre-shape polygon (#N by 2, unit length, centroid 0) of a closed SRVF.
Points2 preshape_polygon(const Points2& q);

/// The target points g(t_i) of the registration (as boundary_targets()) with the correspondence
/// u(t) smoothed by a triangular moving average over ±half_width samples (0 = unsmoothed). A DP
/// warp is piecewise linear on the sample grid; its grid-scale jitter changes the spacing of
/// g(t_i) and so the SRVF, by an amount proportional to the warp, not to the shape difference.
Points2 smoothed_targets(const RegistrationResult& registration, const SrvfCurve& target,
                         int half_width);

/// Registers `mean` onto `shape` with `registrar` and returns its shooting vector (from
/// smoothed_targets() with `smoothing`).
ShootingVector shoot(const SrvfCurve& mean, const SrvfCurve& shape, const CurveRegistrar& registrar,
                     int smoothing = 0);

/// The horizontal part of tangent vectors at the mean q̄ (#N by 2 cells, unit length): each v
/// minus its least-squares projection onto the vertical directions of the orbit of q̄ — the
/// re-parameterisations δq = q̄' f + ½ q̄ f' for f = 1, cos 2πkt, sin 2πkt (k = 1..modes), and
/// the rotation J q̄. A registration on a discrete grid leaves some mismatch of parameterisation
/// in every shooting vector; it is not shape and would show as spurious components.
std::vector<Points2> horizontal_parts(const Points2& mean_q, const std::vector<Points2>& v,
                                      int modes);

/// The directions along the orbit of q̄ (#N by 2 cells, unit length) as the columns of a 2N by
/// (2 + 2 modes) matrix (rows x_1..x_N, y_1..y_N): the re-parameterisations
/// δq = q̄' f + ½ q̄ f' for f = 1, cos 2πkt, sin 2πkt (k = 1..modes), and the rotation J q̄.
Eigen::MatrixXd orbit_directions(const Points2& mean_q, int modes);

/// The Karcher step direction at q̄ from the mean shooting vector v̄: v̄ minus its least-squares
/// projection onto the orbit directions (orbit_directions(), the vertical part) and onto the
/// normals of the manifold of closed unit-length SRVFs at q̄ (q̄, and the two rows of the
/// derivative of ∫ |q| q dt). Its norm is the Karcher gradient norm tested for convergence.
Points2 karcher_gradient(const Points2& mean_q, const Points2& v, int modes);

/// The Karcher mean of `shapes` (≥ 1, all the same sample count ≥ 16, from prepare_srvf_curve()).
/// Throws InputError for an empty collection, different sample counts or bad options;
/// SolverError if a closure projection fails. Deterministic: the same result for any `threads`.
KarcherMean karcher_mean(const std::vector<SrvfCurve>& shapes, const CurveRegistrar& registrar,
                         const KarcherOptions& options = {});

/// Runs work(k, worker) for k in [0, count) on `threads` threads (indices taken in order;
/// worker ∈ [0, threads) names the thread, for per-thread state such as LBS systems). The first
/// exception thrown by a work item is rethrown after all threads stop.
void template_parallel_for(int count, int threads, const std::function<void(int, int)>& work);

}  // namespace fdaqc
