#pragma once
// Template-based FDA-QC (docs/template.md): the elastic mean outline of a collection
// (template/karcher_mean.h), with the mean landmark configuration when the specimens have
// interior landmarks, meshed once, and one FDA-QC map template → specimen per specimen (paper
// §3.1: boundary registration, boundary condition, LBS, overlap correction, with the configured
// plugins). N maps instead of N², and Beltrami coefficients that all live on the template's faces.
#include <functional>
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

/// How the mean landmarks iterate with the outline (build_template()).
struct TemplateLandmarkOptions {
  /// The mean landmarks are re-computed (mean_landmarks()) after every Karcher round at that
  /// round's mean; the mean is `converged` only when they moved less than this between two
  /// rounds (RMS displacement over the landmarks / mean perimeter).
  double tolerance = 1e-3;
  /// Resume: the mean landmarks of the round the Karcher mean resumes from (#L by 2; empty: none).
  Points2 previous = Points2(0, 2);
  /// Called with the mean landmarks of the round before and of this round, every round (e.g. to
  /// checkpoint `before` for a resume: the next change is measured from it).
  std::function<void(const Points2& before, const Points2& now)> on_update;
};

/// RMS distance between two landmark configurations (#L by 2) divided by `size`; NaN if either
/// is empty or their sizes differ.
double landmark_change(const Points2& a, const Points2& b, double size);

/// Karcher mean of `shapes` (prepare_target()), with the mean landmarks iterated with it when
/// every shape has landmarks (KarcherOptions::companion), and the template meshed with `mesher`.
/// Throws as karcher_mean(), mean_landmarks() and the mesher.
CollectionTemplate build_template(const std::vector<PreparedShape>& shapes,
                                  const CurveRegistrar& registrar, const Mesher& mesher,
                                  const BeltramiSolver& solver, KarcherOptions options,
                                  const TemplateLandmarkOptions& landmarks = {});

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
/// Resume: `reuse(i, map)` (optional) may fill map i from an earlier run (its registration is
/// set from the template first) and return true, and it is then not computed; `on_map(i, map)`
/// (optional) is called from the worker thread for every map computed (e.g. to journal it; it
/// may throw, e.g. Interrupted, which stops the other threads after their map at hand).
std::vector<TemplateMap> map_from_template(
    const CollectionTemplate& tmpl, const std::vector<PreparedShape>& shapes,
    const OverlapCorrector& corrector, const BeltramiSolver& solver, int threads,
    ProgressReporter* progress = nullptr, const std::function<bool(int, TemplateMap&)>& reuse = {},
    const std::function<void(int, const TemplateMap&)>& on_map = {});

}  // namespace fdaqc
