#include "fdaqc/core/status.h"

namespace fdaqc {

std::string to_string(Status status) {
  switch (status) {
    case Status::kSuccess:
      return "success";
    case Status::kNoConvergence:
      return "no_convergence";
    case Status::kFallback:
      return "fallback";
    case Status::kFailure:
      return "failure";
    case Status::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

}  // namespace fdaqc
