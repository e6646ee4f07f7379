#pragma once
// Arc-length resampling of closed polygons (docs/method.md §1).
#include "fdaqc/core/closed_curve.h"

namespace fdaqc {

/// `n` points equally spaced in arc length along the closed polygon, the first at its first
/// point. The result's perimeter differs from the input's by the cut corners only; a polygon
/// already equally spaced is reproduced. Throws InputError for n < 3 or zero length.
ClosedCurve resample_arc_length(const ClosedCurve& curve, int n);

/// Point of the closed polygon at normalised arc-length parameter t ∈ [0,1) (wraps).
Vec2 point_at_arc_parameter(const ClosedCurve& curve, double t);

/// Equally spaced arc-length samples of a closed polygon from any start point: the continuous
/// start point of registration (docs/registration.md) re-samples a target outline at a
/// fractional offset many times per pair, so the cumulative lengths are computed once.
class ArcLengthSampler {
 public:
  /// Throws InputError for fewer than 2 points or a zero / non-finite length.
  explicit ArcLengthSampler(const ClosedCurve& curve);
  /// `n` points equally spaced in arc length, the first at normalised arc parameter `offset`
  /// (any real; wraps). offset = 0 reproduces resample_arc_length(curve, n) to rounding.
  /// O(n + M).
  ClosedCurve sample(int n, double offset) const;
  double length() const { return cum_[cum_.size() - 1]; }

 private:
  ClosedCurve curve_;
  Eigen::VectorXd cum_;  ///< cum_[k]: length from the first point to point k; cum_[M] = total
};

/// Normalised arc-length parameter of each vertex (#N values in [0,1), first 0).
Eigen::VectorXd arc_parameters(const ClosedCurve& curve);

}  // namespace fdaqc
