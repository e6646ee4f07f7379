#pragma once
// The FDA-QC map of one ordered pair (paper §3.1, docs/method.md §5): boundary registration →
// boundary condition from the correspondence u(t) → LBS with μ = 0 and the hard constraints →
// overlap correction. Per-shape work (resampling, SRVF, FFT, mesh) is done once in prepare_shape().
#include <string>
#include <vector>

#include "fdaqc/core/map_result.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/interfaces/curve_registrar.h"
#include "fdaqc/interfaces/mesher.h"
#include "fdaqc/interfaces/overlap_corrector.h"

namespace fdaqc {

/// A specimen prepared once for every pair it takes part in.
struct PreparedShape {
  const Specimen* specimen = nullptr;
  SrvfCurve curve;    ///< resampled outline (input units in curve.original) + SRVF + FFT
  MeshResult mesh;    ///< mesh of curve.original; boundary_loop[i] = vertex of sample i
  Points2 landmarks;  ///< #L by 2 interior landmarks used as constraints (may be 0 rows)
  /// Normalised arc parameters on curve.outline of the specimen's boundary landmarks
  /// (registration constraints, docs/registration.md); empty when there are none.
  std::vector<double> boundary_landmarks;
  double mesh_ms = 0.0;
};

/// Resamples the outline to `n_samples`, computes the SRVF and meshes the resampled outline
/// with the landmarks (if `use_landmarks`) as fixed interior vertices. Throws InputError naming
/// the specimen for an invalid outline, a missing landmark, or a landmark outside the shape.
PreparedShape prepare_shape(const Specimen& specimen, int n_samples, const Mesher& mesher,
                            bool use_landmarks);

/// Normalised arc parameters on `curve.outline` of `specimen.boundary_landmarks` (each projected
/// to its nearest outline point; the dataset loader checked the distance). `curve` must be the
/// specimen's outline prepared with prepare_srvf_curve().
std::vector<double> boundary_arc_parameters(const Specimen& specimen, const SrvfCurve& curve);

/// Registers source onto target with their boundary landmarks (arc parameters as
/// boundary_arc_parameters()) as constraints, or without constraints when both have none.
/// Throws InputError naming both specimens for unequal counts, landmarks in a different cyclic
/// order, or a registrar that does not support them.
RegistrationResult register_specimens(const CurveRegistrar& registrar, const Specimen& source,
                                      const SrvfCurve& source_curve,
                                      const std::vector<double>& source_landmarks,
                                      const Specimen& target, const SrvfCurve& target_curve,
                                      const std::vector<double>& target_landmarks);

/// Target boundary points of the correspondence: row i is the target's resampled outline at
/// parameter u(t_i) (linear between samples, in the target's own units). #N by 2.
Points2 boundary_targets(const RegistrationResult& registration, const SrvfCurve& target);

/// Dirichlet data of the map source → target: every boundary vertex of the source mesh to
/// boundary_targets(), every source landmark vertex to the target's landmark (if both have the
/// same number of landmarks; InputError naming both specimens otherwise).
MapConstraints make_constraints(const PreparedShape& source, const PreparedShape& target,
                                const RegistrationResult& registration);

/// Times of the stages of one map (milliseconds).
struct PairTimings {
  double registration_ms = 0.0;
  double map_ms = 0.0;  ///< LBS + correction
};

struct PairMapping {
  RegistrationResult registration;
  MapResult map;
  PairTimings timings;
};

/// Registers two prepared shapes with `registrar`, through their boundary landmarks when they
/// have any (register_specimens), unconstrained otherwise: the one registration call of
/// map_pair() and of the pairwise run. Throws InputError for unequal landmark counts.
RegistrationResult register_prepared(const PreparedShape& source, const PreparedShape& target,
                                     const CurveRegistrar& registrar);

/// Registers and maps source → target. `systems` must be built on source.mesh with its boundary
/// and landmark vertices (see make_lbs_systems) and may be reused for every target.
PairMapping map_pair(const PreparedShape& source, const PreparedShape& target,
                     const CurveRegistrar& registrar, const OverlapCorrector& corrector,
                     LbsSystems& systems);

/// Maps source → target with a given `registration` of the pair (e.g. one derived from the
/// reverse direction, curve/registration_inverse.h): the steps of map_pair() after the
/// registration. Throws SolverError naming the pair for a non-finite distance or mean |μ|.
PairMapping map_registered_pair(const PreparedShape& source, const PreparedShape& target,
                                RegistrationResult registration, const OverlapCorrector& corrector,
                                LbsSystems& systems);

/// The LbsSystems of a prepared source shape. The result refers to `source.mesh` and to
/// `solver`: both must outlive it (temporaries are refused at compile time).
LbsSystems make_lbs_systems(const PreparedShape& source, const BeltramiSolver& solver);
LbsSystems make_lbs_systems(const PreparedShape& source, const BeltramiSolver&& solver) = delete;
LbsSystems make_lbs_systems(const PreparedShape&& source, const BeltramiSolver& solver) = delete;

}  // namespace fdaqc
