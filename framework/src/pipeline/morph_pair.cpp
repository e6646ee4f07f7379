// FDA-QC morph of one pair (morph/morph_pair.h).
#include "fdaqc/pipeline/morph_pair.h"

#include <chrono>

namespace fdaqc {

BoundaryPath boundary_path(const PreparedShape& source, const PreparedShape& target,
                           const RegistrationResult& registration,
                           const BoundaryPathOptions& options) {
  return BoundaryPath(source.curve, boundary_targets(registration, target.curve),
                      registration.rotation, options);
}

PairMorph morph_pair(const PreparedShape& source, const PreparedShape& target,
                     const CurveRegistrar& registrar, const OverlapCorrector& corrector,
                     LbsSystems& systems, const MorphOptions& options) {
  options.validate();  // before the (costly) map
  PairMorph out;
  out.mapping = map_pair(source, target, registrar, corrector, systems);
  const auto start = std::chrono::steady_clock::now();
  const BoundaryPath path =
      boundary_path(source, target, out.mapping.registration, options.boundary);
  out.morph = morph_frames(source.mesh.mesh, out.mapping.map.mu, path, systems, options);
  out.morph_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace fdaqc
