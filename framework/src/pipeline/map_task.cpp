#include "fdaqc/pipeline/map_task.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/record_io.h"
#include "fdaqc/core/stopwatch.h"
#include "fdaqc/curve/resample.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/mesh/openmesh_adapter.h"
#include "fdaqc/pipeline/figures.h"
#include "fdaqc/pipeline/map_pair.h"

namespace fdaqc {

namespace {

/// The interior landmarks of a prepared shape followed by its boundary landmarks (their points
/// on the outline): the landmark pairs the figures number and join.
Points2 figure_landmarks(const PreparedShape& shape) {
  const Eigen::Index l = shape.landmarks.rows();
  Points2 out(l + static_cast<Eigen::Index>(shape.boundary_landmarks.size()), 2);
  out.topRows(l) = shape.landmarks;
  for (size_t k = 0; k < shape.boundary_landmarks.size(); ++k)
    out.row(l + static_cast<Eigen::Index>(k)) =
        point_at_arc_parameter(shape.curve.outline, shape.boundary_landmarks[k]).transpose();
  return out;
}

std::string num(double x) { return config::shortest_double(x); }

}  // namespace

std::string resolve_specimen_reference(const LoadedConfig& loaded, const std::string& reference,
                                       const std::string& key) {
  if (reference.empty())
    throw ConfigError(loaded.file + ": " + key + " is not set (a specimen id of " +
                      "dataset.manifest, or an outline file, image or manifest.csv#id)");
  const auto hash = reference.rfind('#');
  if (hash != std::string::npos)
    return resolve_path(loaded, reference.substr(0, hash)) + reference.substr(hash);
  const std::string as_file = resolve_path(loaded, reference);
  if (std::filesystem::is_regular_file(as_file)) return as_file;
  // Not a file: a specimen id of the dataset manifest (the natural way to name a pair of a
  // shipped collection, e.g. `source: Acer_Palmatum_27`).
  if (loaded.config.dataset.manifest.empty())
    throw ConfigError(loaded.file + ": " + key + " '" + reference +
                      "' is neither an existing file nor an id of dataset.manifest (which is "
                      "not set)");
  return resolve_path(loaded, loaded.config.dataset.manifest) + "#" + reference;
}

MapTaskSummary run_map_task(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                            RunFolder& folder) {
  const RunConfig& c = loaded.config;
  const std::string source_spec = resolve_specimen_reference(loaded, c.map.source, "map.source");
  const std::string target_spec = resolve_specimen_reference(loaded, c.map.target, "map.target");
  const Specimen a = io::load_specimen(source_spec, c.dataset.loading);
  const Specimen b = io::load_specimen(target_spec, c.dataset.loading);
  folder.log("map: source " + a.id + " (" + source_spec + "), target " + b.id + " (" + target_spec +
             ")");
  return map_specimens(loaded, pipeline, a, b, folder);
}

MapComputation compute_map(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                           const Specimen& a, const Specimen& b) {
  const RunConfig& c = loaded.config;
  MapComputation out;
  out.source = prepare_shape(a, c.dataset.n_samples, *pipeline.mesher, c.dataset.use_landmarks);
  out.target = prepare_shape(b, c.dataset.n_samples, *pipeline.mesher, c.dataset.use_landmarks);
  const PreparedShape& sa = out.source;
  const PreparedShape& sb = out.target;
  auto start = std::chrono::steady_clock::now();
  LbsSystems systems = make_lbs_systems(sa, *pipeline.beltrami_solver);
  const double prepare_ms = ms_since(start);
  out.mapping = map_pair(sa, sb, *pipeline.registrar, *pipeline.overlap_corrector, systems);
  const PairMapping& m = out.mapping;

  MapTaskSummary& s = out.summary;
  s.source = a.id;
  s.target = b.id;
  const PairOutcome outcome{*sa.specimen, *sb.specimen, sa.mesh.mesh, m.registration, m.map};
  s.metrics = evaluate_metrics(pipeline, outcome, s.error);
  s.max_abs_mu = m.map.max_abs_mu;
  s.flipped_faces = m.map.flipped_faces;
  s.bijective = m.map.bijective();
  s.iterations = m.map.iterations;
  s.branch = m.map.branch;
  s.status = to_string(m.map.status);
  s.fallback = m.map.status == Status::kFallback;
  s.landmarks = static_cast<int>(m.map.landmark_residuals.size());
  if (s.landmarks > 0) {
    s.landmark_residual_max = m.map.landmark_residuals.maxCoeff();
    s.landmark_residual_mean = m.map.landmark_residuals.mean();
  }
  s.n_vertices = static_cast<int>(sa.mesh.mesh.n_vertices());
  s.n_faces = static_cast<int>(sa.mesh.mesh.n_faces());
  s.min_angle_deg = sa.mesh.quality.min_angle_deg;
  s.mesh_source_ms = sa.mesh_ms;
  s.mesh_target_ms = sb.mesh_ms;
  s.mesh_ms = sa.mesh_ms + sb.mesh_ms;
  s.registration_ms = m.timings.registration_ms;
  s.lbs_prepare_ms = prepare_ms;
  s.map_ms = m.timings.map_ms;
  return out;
}

MapTaskSummary map_specimens(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                             const Specimen& a, const Specimen& b, RunFolder& folder) {
  const MapComputation computed = compute_map(loaded, pipeline, a, b);
  write_map_outputs(loaded, computed, folder);
  return computed.summary;
}

void write_map_outputs(const LoadedConfig& loaded, const MapComputation& computed,
                       RunFolder& folder) {
  const RunConfig& c = loaded.config;
  const Specimen& a = *computed.source.specimen;
  const Specimen& b = *computed.target.specimen;
  const PreparedShape& sa = computed.source;
  const PreparedShape& sb = computed.target;
  const PairMapping& m = computed.mapping;
  const MapTaskSummary& s = computed.summary;

  const Eigen::VectorXd abs_mu = m.map.mu.cwiseAbs();
  if (c.map.meshes) {
    write_mesh_file(folder.file("source_mesh.ply"), sa.mesh.mesh, nullptr, {{"abs_mu", abs_mu}});
    write_mesh_file(folder.file("mapped_mesh.ply"), sa.mesh.mesh, &m.map.mapped,
                    {{"abs_mu", abs_mu}});
    write_mesh_file(folder.file("source_mesh.obj"), sa.mesh.mesh);
    write_mesh_file(folder.file("mapped_mesh.obj"), sa.mesh.mesh, &m.map.mapped);
  }
  std::ostringstream mu;
  mu << "face,mu_re,mu_im,abs_mu\n";
  for (Eigen::Index f = 0; f < m.map.mu.size(); ++f)
    mu << f << "," << num(m.map.mu(f).real()) << "," << num(m.map.mu(f).imag()) << ","
       << num(abs_mu(f)) << "\n";
  write_file_atomic(folder.file("mu.csv"), mu.str());

  // The boundary correspondence t ↦ u(t) (docs/method.md §3.2) with both points, 0-based sample
  // index.
  const Points2 matched = boundary_targets(m.registration, sb.curve);
  const Eigen::VectorXd u = m.registration.correspondence_at_samples();
  std::ostringstream corr;
  corr << "i,t,u,source_x,source_y,target_x,target_y\n";
  const int n = static_cast<int>(sa.curve.original.points.rows());
  for (int i = 0; i < n; ++i)
    corr << i << "," << num(static_cast<double>(i) / n) << "," << num(u(i)) << ","
         << num(sa.curve.original.points(i, 0)) << "," << num(sa.curve.original.points(i, 1)) << ","
         << num(matched(i, 0)) << "," << num(matched(i, 1)) << "\n";
  write_file_atomic(folder.file("correspondence.csv"), corr.str());

  std::ostringstream iterations;
  iterations << "iteration,flipped_faces,mean_abs_mu,max_abs_mu\n";
  for (const auto& it : m.map.log)
    iterations << it.iteration << "," << it.flipped_faces << "," << num(it.mean_abs_mu) << ","
               << num(it.max_abs_mu) << "\n";
  write_file_atomic(folder.file("corrector_log.csv"), iterations.str());

  if (c.map.figures) {
    const Points2 la = figure_landmarks(sa), lb = figure_landmarks(sb);
    write_correspondence_figure(sa.curve, sb.curve, m.registration,
                                a.id + " → " + b.id + " (" + c.registrar.type + ")",
                                folder.file("figures/correspondence"), c.figures, la, lb);
    write_map_figure(sa.mesh.mesh, m.map, sb.curve.original, la, lb,
                     a.id + " → " + b.id + " (FDA-QC map)", folder.file("figures/map"), c.figures);
  }

  const nlohmann::json j = record_to_json(s);
  write_file_atomic(folder.file("summary.json"), j.dump(2) + "\n");
  folder.log("map " + a.id + " -> " + b.id + ": d_FDA " + num(s.metric("d_fda")) + ", d_QC " +
             num(s.metric("d_qc")) + ", flipped faces " + std::to_string(s.flipped_faces) + " (" +
             s.branch + "), " + std::to_string(s.iterations) + " iterations, " +
             std::to_string(s.n_vertices) + " vertices");
}

}  // namespace fdaqc
