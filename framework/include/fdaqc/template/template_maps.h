#pragma once
// Template-based FDA-QC (docs/template.md): the elastic mean outline of a collection
// (template/karcher_mean.h), with the mean landmark configuration when the specimens have
// interior landmarks, meshed once, and one FDA-QC map template → specimen per specimen (paper
// §3.1: boundary registration, boundary condition, LBS, overlap correction, with the configured
// plugins). N maps instead of N², and Beltrami coefficients that all live on the template's faces.
#include <memory>
#include <string>
#include <vector>

#include "fdaqc/core/map_result.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/interfaces/beltrami_solver.h"
#include "fdaqc/interfaces/curve_registrar.h"
#include "fdaqc/interfaces/mesher.h"
#include "fdaqc/interfaces/overlap_corrector.h"
#include "fdaqc/pipeline/map_pair.h"
#include "fdaqc/template/karcher_mean.h"

namespace fdaqc {

class ProgressReporter;

/// A specimen's outline and landmarks prepared as the target of a template map: resampled to
/// `n_samples`, SRVF, landmarks (if `use_landmarks` and present). No mesh: targets of a map need
/// none. Throws InputError naming the specimen for an invalid outline or a missing landmark.
PreparedShape prepare_target(const Specimen& specimen, int n_samples, bool use_landmarks);

/// The template of a collection.
struct CollectionTemplate {
  KarcherMean mean;  ///< elastic mean outline and the shooting vectors of every specimen
  /// The template as a specimen (id "template"): outline = mean.outline(), landmarks = the mean
  /// landmark configuration (if any). Owned here because `shape.specimen` points at it.
  std::unique_ptr<Specimen> specimen;
  PreparedShape shape;  ///< the meshed template (landmarks as fixed interior vertices)
};

/// The mean landmark configuration on the mean outline `mean_outline` (#N by 2, collection
/// coordinates, CCW): every specimen's landmarks pulled back onto the mean by the boundary-only
/// map mean → specimen with μ = 0 (the boundary correspondence of the Karcher registration,
/// harmonic inside), located by barycentric coordinates in the mapped mesh, and averaged.
/// `shapes[i].landmarks` must all have the same number of rows L > 0 (InputError naming the
/// specimen otherwise). Returns #L by 2.
Points2 mean_landmarks(const Points2& mean_outline, const KarcherMean& mean,
                       const std::vector<PreparedShape>& shapes, const Mesher& mesher,
                       const BeltramiSolver& solver, int threads);

/// Karcher mean of `shapes` (prepare_target()), mean landmarks when every shape has landmarks,
/// and the template meshed with `mesher`. Throws as karcher_mean(), mean_landmarks() and the
/// mesher.
CollectionTemplate build_template(const std::vector<PreparedShape>& shapes,
                                  const CurveRegistrar& registrar, const Mesher& mesher,
                                  const BeltramiSolver& solver, const KarcherOptions& options);

/// One map template → specimen.
struct TemplateMap {
  RegistrationResult registration;  ///< the template onto the specimen (the Karcher registration)
  MapResult map;                    ///< on the template mesh: μ per template face
  double d_fda = 0.0;               ///< elastic distance to the mean (rad)
  double d_qc = 0.0;                ///< mean |μ| of the map (paper eq. dqc)
  double map_ms = 0.0;              ///< LBS + correction
};

/// The FDA-QC map template → every shape, with the registrations of the Karcher mean's last
/// round (the template's SRVF is the mean's). Per-thread LBS systems; `progress` (optional)
/// advances once per map. Results in the order of `shapes`, independent of `threads`.
/// Throws SolverError naming the specimen for a non-finite map.
std::vector<TemplateMap> map_from_template(const CollectionTemplate& tmpl,
                                           const std::vector<PreparedShape>& shapes,
                                           const OverlapCorrector& corrector,
                                           const BeltramiSolver& solver, int threads,
                                           ProgressReporter* progress = nullptr);

}  // namespace fdaqc
