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

/// Normalised arc-length parameter of each vertex (#N values in [0,1), first 0).
Eigen::VectorXd arc_parameters(const ClosedCurve& curve);

}  // namespace fdaqc
