#pragma once
// The run configuration: one YAML file picks a plugin per slot (`{type: NAME, params: {...}}`)
// and sets the task's options. Reading is strict (unknown keys, wrong types, out-of-range values
// and unknown plugins are ConfigErrors with file:line:col and key path); `--set a.b=v` overrides
// any key; the resolved config (every default filled in) reproduces the run when fed back.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdaqc/config/fields.h"
#include "fdaqc/config/plugin_slot.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/dataset.h"

namespace fdaqc {

/// Which collection to load and how to prepare its outlines.
struct DatasetConfig {
  std::string manifest;       ///< manifest CSV (id,outline,landmarks,label); relative to the config
  int n_samples = 200;        ///< boundary samples per outline after arc-length resampling
  bool use_landmarks = true;  ///< use interior landmarks as hard constraints when present
  io::DatasetOptions loading;  ///< how outlines and landmarks are read (image threshold, TPS, ...)

  template <class V>
  void visit(V& v) {
    v.field("manifest", manifest,
            "dataset manifest CSV (id,outline,landmarks,label); relative to the config file");
    v.field("n_samples", n_samples, "boundary samples per outline (arc-length resampling)",
            config::Range{16, 20000});
    v.field("use_landmarks", use_landmarks,
            "use interior landmarks as hard constraints of the QC map when present");
    v.field("loading", loading, "how outlines and landmarks are read");
    v.field("outline", loading.outline, "outline from landmark indices (TPS or landmark CSV)");
    v.field("boundary_landmarks", loading.boundary_landmarks,
            "landmarks on the outline: constraints of the boundary registration");
    v.field("label_column", loading.label_column,
            "manifest column used as the group label (PERMANOVA, scores, figures)");
  }
};

/// Options of the `inspect` task.
struct InspectOptions {
  bool figures = true;  ///< one figure per specimen (outline, samples, numbered landmarks)
  template <class V>
  void visit(V& v) {
    v.field("figures", figures, "write one figure per specimen");
  }
};

/// Which two metric matrices form the combined dissimilarity D(β) = β·Ã + (1−β)·B̃ of the
/// paper (§3.3, eq. combined; docs/analysis.md): any two metrics of the run, by name.
struct FuseOptions {
  std::string boundary = "d_fda";  ///< Ã, the β = 1 term (the paper: d_FDA)
  std::string interior = "d_qc";   ///< B̃, the β = 0 term (the paper: d_QC)
  template <class V>
  void visit(V& v) {
    v.field("boundary", boundary, "metric of the β = 1 term of D(β)");
    v.field("interior", interior, "metric of the β = 0 term of D(β)");
  }
};

/// Options of the `analyze` task (paper §3.3).
struct AnalysisOptions {
  int beta_steps = 100;    ///< β = k / beta_steps, k = 0..beta_steps
  int permutations = 999;  ///< PERMANOVA label permutations (0 = no test)
  bool figures = true;     ///< β-sweep and MDS figures
  FuseOptions fuse;        ///< the two metrics that D(β) combines
  template <class V>
  void visit(V& v) {
    v.field("fuse", fuse, "the two metrics combined into D(beta) (any metric names of the run)");
    v.field("beta_steps", beta_steps, "β grid: k / beta_steps for k = 0..beta_steps",
            config::Range{1, 100000});
    v.field("permutations", permutations, "PERMANOVA permutations (0 = no test)",
            config::Range{0, 10000000});
    v.field("figures", figures, "write the β-sweep and MDS figures");
    v.choice("nmi", nmi, "NMI normalisation: geometric (the paper's Table 1) or arithmetic",
             {"geometric", "arithmetic"});
    v.field("nested_loo", nested_loo,
            "honest score of the β selection by nested leave-one-out (n sweeps of n-1)");
    v.choice("non_bijective", non_bijective,
             "maps left with flipped faces: keep (warn), exclude (drop specimens), fail",
             {"keep", "exclude", "fail"});
    v.field("mds_ids", mds_ids, "write the specimen ids next to the points of the MDS figure");
    v.field("mds_hulls", mds_hulls, "draw the convex hull of each label in the MDS figure");
  }
  // Clustering stage (docs/analysis.md).
  std::string nmi = "geometric";       ///< NMI normalisation: geometric | arithmetic
  bool nested_loo = true;              ///< nested leave-one-out score of the β selection
  std::string non_bijective = "keep";  ///< maps with flipped faces: keep | exclude | fail
  bool mds_ids = false;                ///< specimen ids in the MDS figure
  bool mds_hulls = true;               ///< convex hull per label in the MDS figure
};

/// Options of the `map` task (paper §4.1): the FDA-QC map of one ordered pair.
struct MapTaskOptions {
  /// Specimen references: an id of dataset.manifest, or an outline file, image or
  /// `manifest.csv#id` (relative to the config file), as for `fdaqc map`.
  std::string source;
  std::string target;
  bool figures = true;  ///< correspondence and map figures (the paper's leaf-mapping figure)
  bool meshes = true;   ///< source and mapped meshes (PLY with |μ| per face, OBJ)
  template <class V>
  void visit(V& v) {
    v.field("source", source,
            "source specimen: an id of dataset.manifest, or an outline file, image or "
            "manifest.csv#id (relative to the config file)");
    v.field("target", target, "target specimen (as source)");
    v.field("figures", figures, "write the correspondence and map figures");
    v.field("meshes", meshes, "write the source and mapped meshes (PLY, OBJ)");
  }
};

/// Options of the `morph` task (paper §3.2, docs/method.md §6; docs/morphing.md): one pair, or a
/// series morphed pair by pair (series[0] → series[1] → ...), specimens named by their manifest id.
struct MorphTaskOptions {
  std::string source;               ///< id of the source specimen (with `target`)
  std::string target;               ///< id of the target specimen
  std::vector<std::string> series;  ///< ≥ 2 ids morphed consecutively (instead of source/target)
  int steps = 5;                    ///< K: frames at τ = k/K, k = 0..K
  int untangle_rounds = 50;         ///< MorphOptions::untangle_rounds (0 = off)
  bool figures = true;              ///< morph sequence and growth-map figures
  template <class V>
  void visit(V& v) {
    v.field("source", source, "source specimen id (manifest id); with target");
    v.field("target", target, "target specimen id (manifest id)");
    v.field("series", series, "specimen ids morphed consecutively (instead of source/target)");
    v.field("steps", steps, "number of morph steps K (frames at tau = k/K)",
            config::Range{1, 1000});
    v.field("untangle_rounds", untangle_rounds,
            "untangling sweeps for an intermediate frame that folds (0 = off, report only)",
            config::Range{0, 100000});
    v.field("figures", figures, "write the morph sequence and growth-map figures");
  }
};

/// Options of the `template` task (docs/template.md): the elastic mean outline, one FDA-QC map
/// template → specimen, the morphospace and its statistics.
struct TemplateTaskOptions {
  int max_iterations = 30;  ///< Karcher mean: exponential-map updates at most
  double tolerance = 1e-4;  ///< Karcher mean: stop when the mean shooting vector is shorter (rad)
  double step = 1.0;        ///< Karcher mean: step of the update (halved when the cost rises)
  double beta = 0.5;        ///< boundary weight of the joint PCA (paper's β)
  int components = 10;      ///< principal components kept
  int permutations = 999;   ///< PERMANOVA on the template dissimilarity (0 = none)
  std::vector<std::string>
      groups;           ///< two labels for the group-mean morph (empty = the two largest)
  std::string compare;  ///< all-pairs D matrix CSV of an analyze run (rank correlation); optional
  bool figures = true;
  /// Karcher mean: stop when the gradient is within this factor of its measured noise floor
  /// (0 = never measured; docs/template.md)
  double noise_factor = 2.0;
  /// mean landmarks: RMS change per round / mean perimeter at which they stop
  double landmark_tolerance = 1e-3;
  template <class V>
  void visit(V& v) {
    v.field("max_iterations", max_iterations, "Karcher mean: updates at most",
            config::Range{0, 10000});
    v.field("tolerance", tolerance, "Karcher mean: gradient norm at which it stops (rad)",
            config::Range{1e-12, 1});
    v.field("step", step, "Karcher mean: step of the exponential-map update",
            config::Range{1e-6, 1});
    v.field("noise_factor", noise_factor,
            "Karcher mean: stop when the gradient is within this factor of its noise floor "
            "(0 = off)",
            config::Range{0, 100});
    v.field("landmark_tolerance", landmark_tolerance,
            "mean landmarks: RMS change between rounds / mean perimeter at which they stop",
            config::Range{1e-12, 1});
    v.field("beta", beta, "boundary weight of the joint PCA", config::Range{0, 1});
    v.field("components", components, "principal components kept", config::Range{1, 1000});
    v.field("permutations", permutations, "PERMANOVA permutations (0 = no test)",
            config::Range{0, 1000000});
    v.field("groups", groups, "two labels whose group means are morphed (empty = two largest)");
    v.field("compare", compare,
            "all-pairs dissimilarity matrix CSV to rank-correlate with (relative to the config)");
    v.field("figures", figures, "write the mean, morphospace, deformation and growth figures");
  }
};

/// How a run draws its figures (docs/figures.md): page size, PNG resolution, font size, file
/// formats and colour maps. Only drawing: no number a run writes depends on these.
struct FiguresConfig {
  double width = 0;         ///< page width in `unit`; 0 = each figure's default size
  double height = 0;        ///< page height; 0 = from the width with the figure's own aspect ratio
  std::string unit = "mm";  ///< mm | in | px (1/96 inch)
  double dpi = 96;          ///< PNG pixels per inch
  double font_size = 0;     ///< pt; 0 = default (9.75 pt)
  std::vector<std::string> formats = {"png", "svg"};  ///< any of png, svg, pdf
  std::string colormap = "viridis";  ///< magnitudes (|μ|, distances); perceptually uniform
  std::string diverging = "RdBu_r";  ///< signed fields (Δ_A around 1, log₂ Δ_A, Δ_p)
  double area_range = 0;      ///< half range of the Δ_A / log₂ Δ_A scale; 0 = 99th percentile
  double rotation_range = 0;  ///< half range of the Δ_p scale (rad); 0 = 99th percentile
  int correspondence_lines = 40;  ///< correspondence lines drawn between the boundaries
  template <class V>
  void visit(V& v) {
    v.field("width", width, "figure width in `unit` (0 = each figure's default size)",
            config::Range{0, 10000});
    v.field("height", height, "figure height (0 = from the width, keeping the aspect ratio)",
            config::Range{0, 10000});
    v.choice("unit", unit, "unit of width and height", {"mm", "in", "px"});
    v.field("dpi", dpi, "PNG resolution, pixels per inch", config::Range{10, 2400});
    v.field("font_size", font_size, "font size in pt (0 = default, 9.75 pt)", config::Range{0, 72});
    v.field("formats", formats, "figure files written: any of png, svg, pdf");
    v.choice("colormap", colormap, "colour map of magnitudes (|mu|, distances)",
             {"viridis", "magma", "cividis", "greys"});
    v.choice("diverging", diverging, "colour map of signed fields (area and orientation change)",
             {"RdBu_r"});
    v.field("area_range", area_range,
            "half range of the area-change colour scale (0 = 99th percentile of the data)",
            config::Range{0, 1e6});
    v.field("rotation_range", rotation_range,
            "half range of the orientation-change scale in rad (0 = 99th percentile)",
            config::Range{0, 1e6});
    v.field("correspondence_lines", correspondence_lines,
            "boundary correspondence lines drawn in correspondence figures",
            config::Range{1, 100000});
  }
  /// Throws ConfigError for an empty or unknown format.
  void validate() const {
    if (formats.empty()) throw ConfigError("figures.formats: needs at least one of png, svg, pdf");
    for (const std::string& f : formats)
      if (f != "png" && f != "svg" && f != "pdf")
        throw ConfigError("figures.formats: unknown format '" + f + "' (use png, svg or pdf)");
  }
};

/// How a pairwise run registers the two directions of a pair (docs/registration.md "One
/// registration per unordered pair").
struct RegistrationOptions {
  /// j → i is the inverse of the registration i → j (i < j), so d_FDA(i, j) = d_FDA(j, i);
  /// false registers both directions (the paper).
  bool once_per_pair = true;
  /// Memory (MiB) for i → j results kept until their j → i is mapped; only speed depends on it.
  int pair_cache_mb = 256;
  /// With once_per_pair: a derived j → i whose map keeps flipped faces is registered directly
  /// too, and the map with fewer flipped faces is kept.
  bool register_folded_reverse = true;
  template <class V>
  void visit(V& v) {
    v.field("once_per_pair", once_per_pair,
            "derive j -> i from the registration i -> j (i < j) instead of registering it");
    v.field("register_folded_reverse", register_folded_reverse,
            "with once_per_pair: register a derived j -> i again directly when its map keeps "
            "flipped faces, and keep the map with fewer");
    v.field("pair_cache_mb", pair_cache_mb,
            "memory (MiB) for registrations waiting for their reverse direction (speed only)",
            config::Range{0, 1048576});
  }
};

struct RunConfig {
  std::string task = "inspect";  ///< inspect | map | morph | analyze | template
  DatasetConfig dataset;
  InspectOptions inspect;
  MapTaskOptions map;
  AnalysisOptions analysis;
  MorphTaskOptions morph;
  TemplateTaskOptions template_;
  FiguresConfig figures;
  config::PluginSlot registrar{"shift_sparse_dp", {}, {}, "registrar"};
  RegistrationOptions registration;
  config::PluginSlot mesher{"distmesh", {}, {}, "mesher"};
  config::PluginSlot beltrami_solver{"lbs_cholmod", {}, {}, "beltrami_solver"};
  /// Fills the keys a config does not set with a named set of choices (apply_preset): "none",
  /// or "paper" (the paper's algorithm: truncate_smooth without stall or infeasibility test,
  /// uniform mesh, both directions of a pair registered; docs/qc.md "The default corrector").
  std::string preset = "none";
  /// laplacian_smooth, chosen on the shipped collections (docs/qc.md "The default corrector");
  /// the paper's truncate_smooth by name or with `preset: paper`.
  config::PluginSlot overlap_corrector{"laplacian_smooth", {}, {}, "overlap_corrector"};
  std::vector<config::PluginSlot> metrics;
  config::PluginSlot clusterer{"gen_communities", {}, {}, "clusterer"};
  int threads = 0;  ///< worker threads; 0 = all cores
  int seed = 1;     ///< seed for every random choice of the run

  template <class V>
  void visit(V& v) {
    v.choice("task", task, "what the run does", {"inspect", "map", "morph", "analyze", "template"});
    v.choice("preset", preset,
             "fill unset keys with a named set of choices: none, or paper (the paper's "
             "truncate_smooth loop and uniform mesh)",
             {"none", "paper"});
    v.field("dataset", dataset, "the collection to load");
    v.field("inspect", inspect, "options of the inspect task");
    v.field("map", map, "options of the map task");
    v.field("analysis", analysis, "options of the analyze task");
    v.field("morph", morph, "options of the morph task");
    v.field("template", template_, "options of the template task");
    v.field("figures", figures, "how figures are drawn (size, dpi, font, formats, colour maps)");
    v.field("registrar", registrar, "boundary registrar plugin (fdaqc plugins)");
    v.field("registration", registration, "how the two directions of a pair are registered");
    v.field("mesher", mesher, "mesher plugin");
    v.field("beltrami_solver", beltrami_solver, "Linear Beltrami Solver plugin");
    v.field("overlap_corrector", overlap_corrector, "overlap corrector plugin");
    v.field("metrics", metrics, "extra pairwise metric plugins (d_FDA and d_QC are always on)");
    v.field("clusterer", clusterer, "clusterer plugin");
    v.field("threads", threads, "worker threads (0 = all cores)", config::Range{0, 1024});
    v.field("seed", seed, "seed of every random choice", config::Range{0, 2147483647});
  }
};

/// A config as loaded: the typed struct, the file it came from and its folder (base of the
/// relative paths in it).
struct LoadedConfig {
  RunConfig config;
  std::string file;      ///< path as given ("<defaults>" if none)
  std::string base_dir;  ///< folder relative paths are resolved against
};

/// Applies one `key.path=value` override to a YAML tree (value parsed as YAML). Throws
/// ConfigError for a malformed override.
void apply_override(YAML::Node& root, const std::string& assignment);

/// Applies the config's `preset` (RunConfig::preset) to a YAML tree after the file and the
/// overrides: every key of the preset the tree does not set is set (a plugin's params only when
/// the slot names the preset's plugin). "none" or no preset: unchanged. Throws ConfigError for
/// an unknown preset (with its location).
void apply_preset(YAML::Node& root, const std::string& file);

/// Reads and strictly checks a config file, applying `overrides` first. Throws IOError if the
/// file cannot be read, ConfigError for any problem in it (with file:line:col and key path).
LoadedConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides);
/// The same from YAML text (tests, defaults); `file` names it in error messages.
LoadedConfig parse_run_config(const std::string& yaml_text, const std::string& file,
                              const std::string& base_dir,
                              const std::vector<std::string>& overrides);

/// Makes a config-relative path absolute (unchanged if already absolute or empty).
std::string resolve_path(const LoadedConfig& loaded, const std::string& path);

/// A `key.path=value` override as a user typed it (the CLI's `--set`, the Python package's
/// keywords): a relative file path for a key that names a file (`dataset.manifest`,
/// `template.compare`) is made absolute against the current folder, as any path typed at a
/// prompt is; everything else is returned unchanged. Paths inside a config file, and in an
/// ablation's `set:` entries, stay relative to that file (they do not pass through here).
std::string user_override(const std::string& assignment);
std::vector<std::string> user_overrides(const std::vector<std::string>& assignments);

}  // namespace fdaqc
