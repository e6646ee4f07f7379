#pragma once
// Interface of the elastic boundary registrars (docs/method.md §3). Plugins: full_dp,
// shift_sparse_dp, ceres_continuous (plugins/registrars/).
#include <string>

#include "fdaqc/core/errors.h"
#include "fdaqc/curve/boundary_landmarks.h"
#include "fdaqc/curve/registration_result.h"
#include "fdaqc/curve/srvf.h"

namespace fdaqc {

/// Registers the source onto the target. Implementations are immutable after construction
/// and register_pair() is const and thread-safe, so one instance serves all threads.
class CurveRegistrar {
 public:
  virtual ~CurveRegistrar() = default;
  /// Requires source.size() == target.size() >= 16 (InputError otherwise).
  virtual RegistrationResult register_pair(const SrvfCurve& source,
                                           const SrvfCurve& target) const = 0;
  /// As register_pair(), with boundary landmarks as constraints: the correspondence u(t) passes
  /// through every landmark pair (docs/registration.md). Empty `landmarks`: register_pair().
  /// `who` names the pair in errors. Throws InputError for landmarks that cannot be honoured
  /// (counts, order; see register_with_boundary_landmarks), and, by default, for any landmarks:
  /// a registrar that honours them overrides this.
  virtual RegistrationResult register_constrained(const SrvfCurve& source, const SrvfCurve& target,
                                                  const BoundaryLandmarks& landmarks,
                                                  const std::string& who) const {
    if (landmarks.empty() && landmarks.target.empty()) return register_pair(source, target);
    throw InputError(who + ": this registrar does not support boundary landmarks");
  }
};

}  // namespace fdaqc
