#pragma once
// What a boundary registrar returns (docs/method.md §3.2): seed shift, rotation, warp γ and the
// elastic distance, with the correspondence u(t) it defines. A curve-module type (the DP building
// blocks of curve/dp_registration.h produce it) that the registrar interface
// (interfaces/curve_registrar.h) hands out.
#include <string>

#include <Eigen/Core>

#include "fdaqc/core/status.h"

namespace fdaqc {

/// Everything a registrar returns (docs/method.md §3.2). Source parameter t ∈ [0,1) on the source
/// grid t_i = i/N; the target point that corresponds to it is at u(t) = (shift + γ(t)) mod 1.
struct RegistrationResult {
  int n_samples = 0;
  int shift_samples = 0;  ///< seed shift in samples of the target grid
  double shift = 0.0;     ///< continuous seed shift s ∈ [0,1)
  double rotation = 0.0;  ///< θ (radians) applied to the target: R_θ q2
  Eigen::Matrix2d rotation_matrix = Eigen::Matrix2d::Identity();
  Eigen::VectorXd gamma;       ///< N+1 values γ(i/N), i = 0..N; γ(0)=0, γ(1)=1, non-decreasing
  double inner_product = 0.0;  ///< <q1, R_θ (q2^(s)∘γ) sqrt(γ')> in the one SRVF model
  double distance = 0.0;       ///< d_FDA = arccos(clamp(inner_product))
  Status status = Status::kSuccess;
  std::string message;  ///< termination detail
  int dp_calls = 0;     ///< number of DP solves used (for benchmarks)

  /// u(t) = (shift + γ(t)) mod 1, γ interpolated linearly between samples.
  double correspondence(double t) const;
  /// u(t_i) for every source sample t_i = i/N (#N values in [0,1)).
  Eigen::VectorXd correspondence_at_samples() const;
};

}  // namespace fdaqc
