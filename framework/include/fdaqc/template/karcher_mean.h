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
// projected back onto closed curves and re-sampled by arc length, until |v̄| < tolerance.
// The registered shapes q_i* are built exactly as the boundary of the morph builds its target
// (morph/boundary_path.h), so a shooting vector is the initial velocity of that morph's path.
#include <functional>
#include <vector>

#include "fdaqc/core/types.h"
#include "fdaqc/curve/registration_result.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

struct KarcherOptions {
  int max_iterations = 30;  ///< exponential-map updates at most
  double tolerance = 1e-4;  ///< stop when |v̄| (rad, pre-shape sphere) is below it
  double step = 1.0;        ///< ε of the update (halved whenever the mean cost increases)
  int initial = 0;          ///< index of the shape the iteration starts from
  int threads = 1;          ///< registrations in parallel; the result does not depend on it
  int smoothing = 2;        ///< half-width of the correspondence smoothing (smoothed_targets())
  /// Resume: the mean pre-shape polygon to start from (#N by 2, e.g. an earlier run's last
  /// mean) instead of shapes[initial], with the updates already done before it.
  Points2 start;
  int iterations_done = 0;
  /// Called after every registration round with the updates done so far, |v̄| and the mean it
  /// was measured at (e.g. to checkpoint the mean for a resume, or to report progress).
  std::function<void(int iterations, double gradient_norm, const SrvfCurve& mean)> on_round;
  /// Throws InputError naming the field: max_iterations < 0, tolerance ≤ 0, step outside (0, 1].
  void validate() const;
};

/// The shooting vector of one shape at a mean (pre-shape units).
struct ShootingVector {
  RegistrationResult registration;  ///< mean (source) onto the shape (target)
  Points2 velocity;                 ///< #N by 2: v_i (tangent at q̄, <v_i, q̄> = 0)
  double distance = 0.0;            ///< θ_i = |v_i| (rad)
};

struct KarcherMean {
  SrvfCurve mean;                      ///< the mean pre-shape (unit length, centroid 0)
  std::vector<ShootingVector> shapes;  ///< #n, at `mean` (the last iteration's registrations)
  int iterations = 0;                  ///< exponential-map updates done
  bool converged = false;              ///< |v̄| < tolerance
  /// No step along v̄ (down to 1/256 of `step`) lowered the mean cost by 1e-6 of it: a
  /// stationary point as far as the registrations resolve it (their discretisation leaves a
  /// small |v̄|).
  bool stalled = false;
  double gradient_norm = 0.0;            ///< |v̄| at `mean`
  double cost = 0.0;                     ///< (1/n) Σ θ_i² at `mean`
  std::vector<double> gradient_history;  ///< |v̄| of every registration round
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
