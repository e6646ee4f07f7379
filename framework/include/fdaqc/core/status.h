#pragma once
// Outcome of a numerical routine (Ceres-style): expected outcomes are statuses, not exceptions.
#include <string>

namespace fdaqc {

enum class Status {
  kSuccess,        ///< converged / exact answer
  kNoConvergence,  ///< iteration cap reached; the result is usable but not converged
  kFallback,       ///< a documented fallback branch produced the result (e.g. soft landmarks)
  kFailure,        ///< no usable result; the message says why
  kInfeasible,     ///< provably no valid result for this input (e.g. no bijective map exists)
};

/// "success", "no_convergence", "fallback", "failure", "infeasible": the spelling used in every
/// output file.
std::string to_string(Status status);

}  // namespace fdaqc
