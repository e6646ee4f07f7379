#pragma once
// The `map` task of a run config (paper §3.1 and the leaf-mapping experiment of §4.1): the
// FDA-QC map of one ordered pair named in `map.source` / `map.target`, with the same outputs
// as `fdaqc map` (meshes, μ per face, correspondence and map figures, summary.json).
#include <string>

#include "fdaqc/config/run_config.h"
#include "fdaqc/core/record.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/pipeline/map_pair.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"

namespace fdaqc {

/// What one map gave: the quality measures and times an experiment or an ablation tabulates.
/// A result record (fdaqc/core/record.h): summary.json, `fdaqc map --json` and the ablation
/// columns of a map base all follow fields() below.
struct MapTaskSummary {
  std::string source;  ///< specimen ids
  std::string target;
  MetricValues metrics;     ///< d_fda, d_qc, then the configured metric plugins (NaN = missing)
  double max_abs_mu = 0.0;  ///< over faces with finite μ
  int flipped_faces = 0;    ///< faces with |μ| ≥ 1 in the final map
  bool bijective = false;   ///< no flipped face and the boundary mapped in order
  int iterations = 0;       ///< overlap-corrector iterations after the first solve
  std::string branch;       ///< corrector branch (no_overlap, corrected, fallback_..., ...)
  bool fallback = false;    ///< the soft-landmark fallback solve ended the correction
  std::string status;       ///< map status (success, fallback, no_convergence, ...)
  int landmarks = 0;        ///< interior landmarks used as constraints
  double landmark_residual_max = 0.0;   ///< target units; 0 without landmarks
  double landmark_residual_mean = 0.0;  ///< target units; 0 without landmarks
  int n_vertices = 0;                   ///< source mesh
  int n_faces = 0;
  double min_angle_deg = 0.0;
  double mesh_source_ms = 0.0;   ///< meshing of the source
  double mesh_target_ms = 0.0;   ///< meshing of the target
  double mesh_ms = 0.0;          ///< meshing of source + target
  double registration_ms = 0.0;  ///< boundary registration
  double lbs_prepare_ms = 0.0;   ///< LBS systems of the source
  double map_ms = 0.0;           ///< LBS solve(s) + overlap correction
  std::string error;             ///< metrics that could not be evaluated, "; "-separated

  /// Metric `name` of this map (NaN if missing or absent).
  double metric(const std::string& name) const { return metric_value(metrics, name); }

  template <class V>
  void visit(V& v) {
    fields(*this, v);
  }
  template <class V>
  void visit(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("source", s.source, "source specimen id");
    v.field("target", s.target, "target specimen id");
    v.metrics(s.metrics);
    v.field("max_abs_mu", s.max_abs_mu, "largest finite |mu|");
    v.field("flipped_faces", s.flipped_faces, "faces with |mu| >= 1 in the final map");
    v.field("bijective", s.bijective, "no flipped face and the boundary mapped in order");
    v.field("iterations", s.iterations, "overlap-corrector iterations");
    v.field("branch", s.branch, "overlap-corrector branch");
    v.field("fallback", s.fallback, "the soft-landmark fallback ended the correction");
    v.field("status", s.status, "map status");
    v.field("landmarks", s.landmarks, "interior landmarks used as constraints");
    v.field("landmark_residual_max", s.landmark_residual_max, "largest landmark residual");
    v.field("landmark_residual_mean", s.landmark_residual_mean, "mean landmark residual");
    v.field("n_vertices", s.n_vertices, "vertices of the source mesh");
    v.field("n_faces", s.n_faces, "faces of the source mesh");
    v.field("min_angle_deg", s.min_angle_deg, "smallest angle of the source mesh");
    v.field("mesh_source_ms", s.mesh_source_ms, "meshing of the source (ms)");
    v.field("mesh_target_ms", s.mesh_target_ms, "meshing of the target (ms)");
    v.field("mesh_ms", s.mesh_ms, "meshing of source + target (ms)");
    v.field("registration_ms", s.registration_ms, "boundary registration (ms)");
    v.field("lbs_prepare_ms", s.lbs_prepare_ms, "LBS systems of the source (ms)");
    v.field("map_ms", s.map_ms, "LBS solves + overlap correction (ms)");
    v.field("error", s.error, "metrics that could not be evaluated");
  }
};

/// The specimen spec (for io::load_specimen) a `map.source` / `map.target` reference names:
/// `path#id` and file paths are taken relative to the config file; a bare name that is not an
/// existing file is an id of `dataset.manifest`. Throws ConfigError naming the config file and
/// key if the reference is empty, or is a bare id while dataset.manifest is not set.
std::string resolve_specimen_reference(const LoadedConfig& loaded, const std::string& reference,
                                       const std::string& key);

/// Runs the map task into `folder` and returns its summary (also written as summary.json).
/// Throws InputError / IOError naming the specimen or file for bad input.
MapTaskSummary run_map_task(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                            RunFolder& folder);

/// One map computed in memory: the summary record and everything the map task's files are written
/// from. `source.specimen` and `target.specimen` point at the specimens given to compute_map().
struct MapComputation {
  PreparedShape source;
  PreparedShape target;
  PairMapping mapping;
  MapTaskSummary summary;
};

/// The map of loaded specimens a → b with the plugins and dataset options of `loaded`, nothing
/// written (the bindings' `map`, and map_specimens below). `a` and `b` must outlive the result.
/// Throws InputError naming the specimen for bad input.
MapComputation compute_map(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                           const Specimen& a, const Specimen& b);

/// The map of loaded specimens a → b with the plugins and dataset options of `loaded`, written
/// into `folder` as the map task writes it (summary.json, mu.csv, correspondence.csv,
/// corrector_log.csv, and meshes and figures unless map.meshes / map.figures are off); used by
/// run_map_task and `fdaqc map`. Throws InputError naming the specimen for bad input.
MapTaskSummary map_specimens(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                             const Specimen& a, const Specimen& b, RunFolder& folder);

/// Writes the files of a computed map into `folder`, as map_specimens() does (summary.json, mu.csv,
/// correspondence.csv, corrector_log.csv, meshes and figures as `loaded` says). Throws IOError if a
/// file cannot be written.
void write_map_outputs(const LoadedConfig& loaded, const MapComputation& computed,
                       RunFolder& folder);

}  // namespace fdaqc
