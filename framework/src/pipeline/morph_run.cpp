// Morph outputs, figures and the morph task (morph/morph_run.h).
#include "fdaqc/pipeline/morph_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/file_names.h"
#include "fdaqc/core/record_io.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/mesh/geometry.h"
#include "fdaqc/mesh/openmesh_adapter.h"
#include "fdaqc/morph/morph_records.h"
#include "fdaqc/pipeline/figures.h"
#include "fdaqc/pipeline/progress.h"
#include "fdaqc/qc/beltrami.h"
#include "fdaqc/viz/figure.h"
#include "figure_style.h"

namespace fdaqc {

namespace {

// The text of a number of a record's JSON ("" if absent or missing).
std::string json_number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? record_number(j.at(key).get<double>()) : "";
}

std::string num(double x) { return std::isfinite(x) ? config::shortest_double(x) : ""; }

/// `count` indices from 0..n-1, evenly spread, first and last included.
std::vector<int> spread(int n, int count) {
  std::vector<int> out;
  if (n <= count) {
    for (int i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (int j = 0; j < count; ++j) {
    const int i = static_cast<int>(std::lround(static_cast<double>(j) * (n - 1) / (count - 1)));
    if (out.empty() || out.back() != i) out.push_back(i);
  }
  return out;
}

/// The q-quantile of the finite values (0 if none).
double quantile(const Eigen::VectorXd& v, double q) {
  std::vector<double> x;
  x.reserve(static_cast<size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isfinite(v(i))) x.push_back(v(i));
  if (x.empty()) return 0.0;
  const auto k = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(x.size() - 1));
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
  return x[k];
}

std::string tau_label(double tau) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", tau);
  return buf;
}

TriMesh at_frame(const TriMesh& mesh, const MorphFrame& frame) {
  TriMesh m = mesh;
  m.vertices = frame.vertices;
  return m;
}

}  // namespace

void write_morph_sequence_figure(const TriMesh& mesh, const MorphResult& morph,
                                 const std::string& title, const std::filesystem::path& stem,
                                 int max_panels, const FiguresConfig& figures) {
  const std::vector<int> shown = spread(static_cast<int>(morph.frames.size()), max_panels);
  const int cols = static_cast<int>(shown.size());
  viz::Figure fig(figure_options(
      figures,
      {.width = std::max(600.0, 270.0 * cols), .height = 380, .cols = cols, .title = title}));
  for (int c = 0; c < cols; ++c) {
    const MorphFrame& f = morph.frames[static_cast<size_t>(shown[static_cast<size_t>(c)])];
    viz::Panel& p = fig.panel(c);
    p.set_title("τ = " + tau_label(f.tau) +
                (f.flipped_faces ? " (" + std::to_string(f.flipped_faces) + " flipped)" : ""));
    p.mesh_wireframe(at_frame(mesh, f), {.color = viz::RGBA::hex(0x2F5D3A, 0.55), .width = 0.35},
                     viz::RGBA::hex(0xCFE8C8));
    p.outline(f.boundary, {.color = viz::RGBA::hex(0x1B4D2B), .width = 1.4});
  }
  fig.share_bounds();
  save_figure(fig, stem, figures);
}

namespace {

/// Symmetric colour scales of one growth figure: a half range per row (the config's, else the
/// 99th percentile of |deviation| over the columns shown, so that a few sliver faces do not wash
/// out the map) and which ends are exceeded (extend triangles on the colour bars).
struct GrowthScales {
  viz::ColorScale area, rotation;
  viz::Extend area_extend = viz::Extend::Neither, rotation_extend = viz::Extend::Neither;
};

GrowthScales growth_scales(const std::vector<const MorphTransition*>& steps, double area_center,
                           const FiguresConfig& figures) {
  double half_a = 1e-3, half_p = 1e-4;
  for (const MorphTransition* t : steps) {
    half_a =
        std::max(half_a, quantile((t->area_change.array() - area_center).abs().matrix(), 0.99));
    half_p = std::max(half_p, quantile(t->rotation_change.cwiseAbs(), 0.99));
  }
  if (figures.area_range > 0) half_a = figures.area_range;
  if (figures.rotation_range > 0) half_p = figures.rotation_range;
  GrowthScales g{viz::ColorScale::centered(area_center, half_a, diverging_map(figures)),
                 viz::ColorScale::centered(0.0, half_p, diverging_map(figures))};
  auto merge = [](viz::Extend a, viz::Extend b) {
    const bool lo = a == viz::Extend::Min || a == viz::Extend::Both || b == viz::Extend::Min ||
                    b == viz::Extend::Both;
    const bool hi = a == viz::Extend::Max || a == viz::Extend::Both || b == viz::Extend::Max ||
                    b == viz::Extend::Both;
    return lo && hi ? viz::Extend::Both
           : lo     ? viz::Extend::Min
           : hi     ? viz::Extend::Max
                    : viz::Extend::Neither;
  };
  for (const MorphTransition* t : steps) {
    g.area_extend = merge(g.area_extend, viz::extend_for(t->area_change, g.area.vmin, g.area.vmax));
    g.rotation_extend = merge(
        g.rotation_extend, viz::extend_for(t->rotation_change, g.rotation.vmin, g.rotation.vmax));
  }
  return g;
}

}  // namespace

void write_growth_maps_figure(const TriMesh& mesh, const MorphResult& morph,
                              const std::string& title, const std::filesystem::path& stem,
                              int max_columns, const FiguresConfig& figures) {
  const std::vector<int> shown = spread(static_cast<int>(morph.transitions.size()), max_columns);
  const int cols = static_cast<int>(shown.size());
  // One scale per row over the transitions shown: Δ_A diverging around 1 (no change), Δ_p
  // around 0.
  std::vector<const MorphTransition*> steps;
  for (int i : shown) steps.push_back(&morph.transitions[static_cast<size_t>(i)]);
  const GrowthScales g = growth_scales(steps, 1.0, figures);
  viz::Figure fig(figure_options(figures, {.width = std::max(700.0, 300.0 * cols + 130),
                                           .height = 700,
                                           .rows = 2,
                                           .cols = cols,
                                           .title = title}));
  const viz::LineStyle wire{.color = viz::RGBA::hex(0x222222, 0.12), .width = 0.2};
  for (int c = 0; c < cols; ++c) {
    const MorphTransition& t = *steps[static_cast<size_t>(c)];
    const MorphFrame& a = morph.frames[static_cast<size_t>(t.from)];
    const MorphFrame& b = morph.frames[static_cast<size_t>(t.to)];
    const TriMesh m = at_frame(mesh, b);
    viz::Panel& top = fig.panel(0, c);
    top.set_title("τ " + tau_label(a.tau) + " → " + tau_label(b.tau) + ": area ×" +
                  format_fixed(t.outline_area_ratio, 3));
    top.mesh(m, t.area_change, g.area, wire);
    viz::Panel& bottom = fig.panel(1, c);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", t.mean_abs_rotation);
    bottom.set_title(std::string("mean |Δ_p| ") + buf + " rad");
    bottom.mesh(m, t.rotation_change, g.rotation, wire);
  }
  // The bars get a column of their own, so every panel (and shape) is drawn at one scale.
  fig.row_colorbar(0, g.area, "Δ_A = det J (area change)", g.area_extend);
  fig.row_colorbar(1, g.rotation, "Δ_p (rad, orientation change)", g.rotation_extend);
  fig.share_bounds();
  save_figure(fig, stem, figures);
}

namespace {

/// The series morph figure: one row per consecutive pair, its frames along the row.
void write_series_sequence_figure(const std::vector<PreparedShape>& shapes,
                                  const std::vector<PairMorph>& morphs, const std::string& title,
                                  const std::filesystem::path& stem, const FiguresConfig& figures,
                                  int max_panels = 6) {
  const int rows = static_cast<int>(morphs.size());
  const std::vector<int> shown =
      spread(static_cast<int>(morphs.front().morph.frames.size()), max_panels);
  const int cols = static_cast<int>(shown.size());
  viz::Figure fig(figure_options(figures, {.width = std::max(600.0, 250.0 * cols),
                                           .height = 60.0 + 230.0 * rows,
                                           .rows = rows,
                                           .cols = cols,
                                           .title = title}));
  for (int r = 0; r < rows; ++r) {
    const MorphResult& m = morphs[static_cast<size_t>(r)].morph;
    const TriMesh& mesh = shapes[static_cast<size_t>(r)].mesh.mesh;
    for (int c = 0; c < cols; ++c) {
      const MorphFrame& f = m.frames[static_cast<size_t>(shown[static_cast<size_t>(c)])];
      viz::Panel& p = fig.panel(r, c);
      std::string t = "τ = " + tau_label(f.tau);
      if (c == 0) t = shapes[static_cast<size_t>(r)].specimen->id + " → " + t;
      if (c == cols - 1) t += " → " + shapes[static_cast<size_t>(r) + 1].specimen->id;
      p.set_title(t);
      p.mesh_wireframe(at_frame(mesh, f), {.color = viz::RGBA::hex(0x2F5D3A, 0.5), .width = 0.3},
                       viz::RGBA::hex(0xCFE8C8));
      p.outline(f.boundary, {.color = viz::RGBA::hex(0x1B4D2B), .width = 1.3});
    }
  }
  fig.share_bounds();
  save_figure(fig, stem, figures);
}

/// The series growth figure: one column per consecutive pair (one developmental step), the area
/// and orientation change of the whole step f = f_1 on the later leaf, one colour scale per row.
/// Whole steps between successive leaves change area by large factors, so the area row shows
/// log₂ Δ_A (0 = no change, ±1 = doubling/halving), symmetric in expansion and contraction.
void write_series_growth_figure(const std::vector<PreparedShape>& shapes,
                                const std::vector<PairMorph>& morphs, const std::string& title,
                                const std::filesystem::path& stem, const FiguresConfig& figures) {
  const int cols = static_cast<int>(morphs.size());
  std::vector<MorphTransition> steps;
  for (int c = 0; c < cols; ++c) {
    const TriMesh& mesh = shapes[static_cast<size_t>(c)].mesh.mesh;
    steps.push_back(growth_fields(mesh.faces, mesh.vertices,
                                  morphs[static_cast<size_t>(c)].morph.frames.back().vertices));
    steps.back().area_change = steps.back().area_change.array().log() / std::log(2.0);
  }
  std::vector<const MorphTransition*> shown;
  for (const auto& t : steps) shown.push_back(&t);
  const GrowthScales g = growth_scales(shown, 0.0, figures);
  viz::Figure fig(figure_options(figures, {.width = std::max(700.0, 300.0 * cols + 130),
                                           .height = 700,
                                           .rows = 2,
                                           .cols = cols,
                                           .title = title}));
  const viz::LineStyle wire{.color = viz::RGBA::hex(0x222222, 0.12), .width = 0.2};
  for (int c = 0; c < cols; ++c) {
    const TriMesh m = at_frame(shapes[static_cast<size_t>(c)].mesh.mesh,
                               morphs[static_cast<size_t>(c)].morph.frames.back());
    viz::Panel& top = fig.panel(0, c);
    top.set_title(shapes[static_cast<size_t>(c)].specimen->id + " → " +
                  shapes[static_cast<size_t>(c) + 1].specimen->id + ": log₂ Δ_A");
    top.mesh(m, steps[static_cast<size_t>(c)].area_change, g.area, wire);
    viz::Panel& bottom = fig.panel(1, c);
    bottom.set_title("Δ_p");
    bottom.mesh(m, steps[static_cast<size_t>(c)].rotation_change, g.rotation, wire);
  }
  fig.row_colorbar(0, g.area, "log₂ Δ_A (log₂ det J)", g.area_extend);
  fig.row_colorbar(1, g.rotation, "Δ_p (rad, orientation change)", g.rotation_extend);
  fig.share_bounds();
  save_figure(fig, stem, figures);
}

}  // namespace

nlohmann::json write_morph_outputs(RunFolder& folder, const std::string& prefix,
                                   const PreparedShape& source, const PreparedShape& target,
                                   const PairMorph& pm, const ResolvedPipeline& pipeline,
                                   bool figures, const FiguresConfig& figure_style) {
  const TriMesh& mesh = source.mesh.mesh;
  const MorphResult& m = pm.morph;
  const std::string a = source.specimen ? source.specimen->id : "source";
  const std::string b = target.specimen ? target.specimen->id : "target";
  const int k_steps = static_cast<int>(m.transitions.size());
  const int width = k_steps >= 100 ? 3 : 2;
  auto frame_name = [&](int k) {
    std::string s = std::to_string(k);
    return std::string(static_cast<size_t>(std::max(0, width - static_cast<int>(s.size()))), '0') +
           s;
  };

  // Meshes: f_τ with the step into the frame and the change from the source.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(mesh.n_faces());
  const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(mesh.n_faces());
  for (int k = 0; k <= k_steps; ++k) {
    const MorphFrame& f = m.frames[static_cast<size_t>(k)];
    const MorphTransition from_source = growth_fields(mesh.faces, mesh.vertices, f.vertices);
    const MorphTransition* step = k > 0 ? &m.transitions[static_cast<size_t>(k) - 1] : nullptr;
    write_mesh_file(folder.file(prefix + "meshes/tau_" + frame_name(k) + ".ply"), mesh, &f.vertices,
                    {{"abs_mu", f.mu.cwiseAbs()},
                     {"area_change", step ? step->area_change : ones},
                     {"rotation_change", step ? step->rotation_change : zeros},
                     {"area_from_source", from_source.area_change},
                     {"rotation_from_source", from_source.rotation_change}});
  }

  std::vector<MorphFrameRecord> frames;
  for (size_t k = 0; k < m.frames.size(); ++k) {
    const MorphFrame& f = m.frames[k];
    ClosedCurve outline;
    outline.points = f.boundary;
    const BeltramiStats s = beltrami_stats(f.mu);
    frames.push_back({static_cast<int>(k), f.tau, f.area, signed_area(outline), perimeter(outline),
                      f.flipped_faces, f.untangled_faces, s.mean_abs, s.max_abs,
                      f.boundary_in_order, f.closure_iterations, f.closure_residual});
  }
  write_file_atomic(folder.file(prefix + "frames.csv"), io::records_csv(frames));

  std::vector<MorphTransitionRecord> transitions;
  std::ostringstream fields;
  fields << "step,tau_from,tau_to,face,area_change,rotation_change\n";
  for (size_t k = 0; k < m.transitions.size(); ++k) {
    const MorphTransition& t = m.transitions[k];
    const double t0 = m.frames[static_cast<size_t>(t.from)].tau;
    const double t1 = m.frames[static_cast<size_t>(t.to)].tau;
    transitions.push_back({static_cast<int>(k), t0, t1, t.outline_area_ratio,
                           t.weighted_area_change, quantile(t.area_change, 0.0),
                           quantile(t.area_change, 0.5), quantile(t.area_change, 1.0),
                           t.mean_abs_rotation, quantile(t.rotation_change, 0.0),
                           quantile(t.rotation_change, 1.0), t.inverted_faces});
    for (Eigen::Index f = 0; f < t.area_change.size(); ++f)
      fields << k << "," << num(t0) << "," << num(t1) << "," << f << "," << num(t.area_change(f))
             << "," << num(t.rotation_change(f)) << "\n";
  }
  write_file_atomic(folder.file(prefix + "transitions.csv"), io::records_csv(transitions));
  write_file_atomic(folder.file(prefix + "growth_fields.csv"), fields.str());

  std::ostringstream bnd;
  bnd << "frame,tau,i,x,y\n";
  for (size_t k = 0; k < m.frames.size(); ++k)
    for (Eigen::Index i = 0; i < m.frames[k].boundary.rows(); ++i)
      bnd << k << "," << num(m.frames[k].tau) << "," << i << "," << num(m.frames[k].boundary(i, 0))
          << "," << num(m.frames[k].boundary(i, 1)) << "\n";
  write_file_atomic(folder.file(prefix + "boundaries.csv"), bnd.str());

  const MapResult& map = pm.mapping.map;
  std::ostringstream mu;
  mu << "face,mu_re,mu_im,abs_mu\n";
  for (Eigen::Index f = 0; f < map.mu.size(); ++f)
    mu << f << "," << num(map.mu(f).real()) << "," << num(map.mu(f).imag()) << ","
       << num(std::abs(map.mu(f))) << "\n";
  write_file_atomic(folder.file(prefix + "mu.csv"), mu.str());

  if (figures) {
    write_correspondence_figure(source.curve, target.curve, pm.mapping.registration, a + " → " + b,
                                folder.file(prefix + "figures/correspondence"), figure_style,
                                source.landmarks, target.landmarks);
    write_morph_sequence_figure(mesh, m, a + " → " + b + ": FDA-QC morph",
                                folder.file(prefix + "figures/morph_sequence"), 6, figure_style);
    write_growth_maps_figure(mesh, m, a + " → " + b + ": local area and orientation change",
                             folder.file(prefix + "figures/growth_maps"), 8, figure_style);
  }

  MorphSummary summary;
  summary.source = a;
  summary.target = b;
  summary.steps = k_steps;
  const PairOutcome outcome{*source.specimen, *target.specimen, mesh, pm.mapping.registration, map};
  summary.metrics = evaluate_metrics(pipeline, outcome, summary.error);
  summary.geodesic_angle = m.geodesic_angle;
  summary.map_flipped_faces = map.flipped_faces;
  summary.map_branch = map.branch;
  summary.truncated_faces = m.truncated_faces;
  summary.bijective = m.bijective();
  summary.status = to_string(m.status);
  summary.message = m.message;
  summary.n_vertices = static_cast<int>(mesh.n_vertices());
  summary.n_faces = static_cast<int>(mesh.n_faces());
  summary.mesh_source_ms = source.mesh_ms;
  summary.registration_ms = pm.mapping.timings.registration_ms;
  summary.map_ms = pm.mapping.timings.map_ms;
  summary.morph_ms = pm.morph_ms;
  nlohmann::json j = record_to_json(summary);
  j["frames"] = nlohmann::json::array();
  for (const auto& f : frames) j["frames"].push_back(record_to_json(f));
  j["transitions"] = nlohmann::json::array();
  for (const auto& t : transitions) j["transitions"].push_back(record_to_json(t));
  write_file_atomic(folder.file(prefix + "summary.json"), j.dump(2) + "\n");
  return j;
}

void run_morph(const LoadedConfig& loaded, const ResolvedPipeline& pipeline, RunFolder& folder) {
  const RunConfig& c = loaded.config;
  const MorphTaskOptions& o = c.morph;
  const std::string manifest = resolve_path(loaded, c.dataset.manifest);
  if (manifest.empty()) throw ConfigError(loaded.file + ": dataset.manifest is not set");
  std::vector<std::string> ids;
  const bool pair = !o.source.empty() || !o.target.empty();
  if (pair && !o.series.empty())
    throw ConfigError(loaded.file + ": morph: give either source and target or series, not both");
  if (pair) {
    if (o.source.empty() || o.target.empty())
      throw ConfigError(loaded.file + ": morph: source and target must both be set");
    ids = {o.source, o.target};
  } else {
    if (o.series.empty())
      throw ConfigError(loaded.file + ": morph: set source and target, or series");
    if (o.series.size() < 2)
      throw ConfigError(loaded.file + ": morph.series: needs at least 2 specimen ids, got " +
                        std::to_string(o.series.size()));
    ids = o.series;
  }
  io::DatasetReport report;
  const std::vector<Specimen> specimens = io::load_dataset(manifest, c.dataset.loading, &report);
  for (const auto& line : report.lines()) folder.log(line);
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < specimens.size(); ++i) index.emplace(specimens[i].id, i);
  std::vector<const Specimen*> chosen;
  for (size_t k = 0; k < ids.size(); ++k) {
    auto it = index.find(ids[k]);
    if (it == index.end())
      throw InputError(
          manifest + ": morph: no specimen with id '" + ids[k] + "' (morph." +
          (pair ? (k == 0 ? "source" : "target") : "series[" + std::to_string(k) + "]") + ")");
    chosen.push_back(&specimens[it->second]);
  }
  MorphOptions options;
  options.steps = o.steps;
  options.untangle_rounds = o.untangle_rounds;
  options.validate();

  std::vector<PreparedShape> shapes;
  shapes.reserve(chosen.size());
  for (const Specimen* s : chosen)
    shapes.push_back(
        prepare_shape(*s, c.dataset.n_samples, *pipeline.mesher, c.dataset.use_landmarks));
  std::ostringstream series;
  series << "pair,source,target,folder,d_fda,d_qc,outline_area_ratio,bijective,status\n";
  std::vector<PairMorph> morphs;
  morphs.reserve(shapes.size() - 1);
  ProgressReporter progress("morph", static_cast<long>(shapes.size() - 1));
  for (size_t k = 0; k + 1 < shapes.size(); ++k) {
    const PreparedShape& a = shapes[k];
    const PreparedShape& b = shapes[k + 1];
    LbsSystems systems = make_lbs_systems(a, *pipeline.beltrami_solver);
    PairMorph pm =
        morph_pair(a, b, *pipeline.registrar, *pipeline.overlap_corrector, systems, options);
    const std::string prefix = pair ? ""
                                    : "pairs/" + std::to_string(k) + "_" +
                                          safe_file_name(a.specimen->id) + "_to_" +
                                          safe_file_name(b.specimen->id) + "/";
    const nlohmann::json summary =
        write_morph_outputs(folder, prefix, a, b, pm, pipeline, o.figures, c.figures);
    double ratio = 1.0;
    for (const auto& t : pm.morph.transitions) ratio *= t.outline_area_ratio;
    series << k << "," << io::csv_field(a.specimen->id) << "," << io::csv_field(b.specimen->id)
           << "," << io::csv_field(prefix) << "," << json_number(summary, "d_fda") << ","
           << json_number(summary, "d_qc") << "," << num(ratio) << ","
           << (pm.morph.bijective() ? "true" : "false") << "," << to_string(pm.morph.status)
           << "\n";
    folder.log("morph " + a.specimen->id + " -> " + b.specimen->id + ": d_FDA " +
               num(pm.mapping.registration.distance) + ", d_QC " + num(pm.mapping.map.mean_abs_mu) +
               ", " + std::to_string(o.steps) + " steps, " +
               (pm.morph.bijective() ? "no flipped faces" : "FLIPPED FACES") + ", status " +
               to_string(pm.morph.status) +
               (pm.morph.message.empty() ? "" : " (" + pm.morph.message + ")"));
    morphs.push_back(std::move(pm));
    progress.advance();
  }
  progress.finish();
  if (pair) return;
  write_file_atomic(folder.file("series.csv"), series.str());
  if (o.figures) {
    const std::string name = ids.front() + " → … → " + ids.back();
    write_series_sequence_figure(shapes, morphs, name + ": FDA-QC morph of each step",
                                 folder.file("figures/series_morph"), c.figures);
    write_series_growth_figure(shapes, morphs, name + ": area and orientation change of each step",
                               folder.file("figures/series_growth"), c.figures);
  }
}

}  // namespace fdaqc
