#pragma once
// Interface of the elastic boundary registrars (docs/method.md §3). Plugins: full_dp,
// shift_sparse_dp, ceres_continuous (plugins/registrars/).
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
};

}  // namespace fdaqc
