#pragma once
// The FDA-QC morph of one ordered pair (paper §3.2, docs/method.md §6): the FDA-QC map source →
// target (pipeline/map_pair.h), the SRVF geodesic boundary path between the source outline and the
// registered target points g(t_i), and the frames f_τ with their growth fields.
#include "fdaqc/morph/morph.h"
#include "fdaqc/pipeline/map_pair.h"

namespace fdaqc {

struct PairMorph {
  PairMapping mapping;  ///< registration and FDA-QC map (f = mapping.map.mapped)
  MorphResult morph;    ///< frames τ = k/K and transitions
  double morph_ms = 0.0;
};

/// Maps source → target (map_pair) and morphs along the map. `systems` as for map_pair
/// (make_lbs_systems(source, solver)); its boundary-only system solves the frames. Throws as
/// map_pair() and morph_frames().
PairMorph morph_pair(const PreparedShape& source, const PreparedShape& target,
                     const CurveRegistrar& registrar, const OverlapCorrector& corrector,
                     LbsSystems& systems, const MorphOptions& options);

/// The boundary path of a registered pair: BoundaryPath(source.curve, boundary_targets(...),
/// registration.rotation).
BoundaryPath boundary_path(const PreparedShape& source, const PreparedShape& target,
                           const RegistrationResult& registration,
                           const BoundaryPathOptions& options = {});

}  // namespace fdaqc
