#pragma once
// Ablation runs (`fdaqc ablate`): one YAML names a base run config (a `map` or `analyze` task)
// and a grid of alternatives for any config key path — a plugin slot's type or params, a
// dataset option, anything `--set` can reach. Every variant of the cartesian product runs in
// its own run folder with its resolved config; a finished variant is kept on --resume; a
// variant that fails is recorded with its reason; one table (CSV and Markdown) and one figure
// compare quality and time across variants.
//
//   base: leaf_mapping_acer.yaml            # relative to this file
//   set: [dataset.n_samples=100]            # optional, applied to every variant first
//   grid:                                   # key path -> alternatives (first key varies slowest)
//     registrar.type: [full_dp, shift_sparse_dp, ceres_continuous]
//     beltrami_solver.type: [lbs_cholmod, lbs_iterative]
//   metrics: [d_fda, d_qc, flipped_faces]   # optional: table columns (defaults by task)
//   plot: {metric: d_qc}                    # optional: quality measure of the figure
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fdaqc/config/run_config.h"
#include "fdaqc/pipeline/run_folder.h"
#include "fdaqc/registry/registries.h"

namespace fdaqc {

/// One axis of the grid: a config key path and its alternatives (in file order).
struct AblationAxis {
  std::string key;                       ///< dotted key path, as for --set
  std::vector<std::string> labels;       ///< short text of each value (table, folder names)
  std::vector<std::string> assignments;  ///< "key=value" for apply_override, one per value
  std::vector<std::string> locations;    ///< "file:line:col" of each value, for messages
};

/// A parsed, checked ablation config.
struct AblationConfig {
  std::string file;                       ///< the ablation config as given (messages)
  std::string base;                       ///< absolute path of the base run config
  std::string task;                       ///< task of the base: map | analyze
  std::vector<std::string> set;           ///< overrides applied to every variant before the grid
  std::vector<AblationAxis> axes;         ///< at least one
  std::vector<std::string> metrics;       ///< table columns after the axes and status
  std::vector<std::string> text_metrics;  ///< the columns of `metrics` that are not numbers
  std::string plot_metric;                ///< numeric metric drawn next to the time

  /// The config with every default filled in (ablation.resolved.yaml).
  YAML::Node resolved() const;
};

/// One point of the grid.
struct AblationVariant {
  int index = 0;                       ///< 0-based, cartesian order (first axis slowest)
  std::string name;                    ///< folder name, e.g. "003-full_dp-lbs_iterative"
  std::vector<int> choice;             ///< value index per axis
  std::vector<std::string> overrides;  ///< set, then one assignment per axis
};

/// Column names a task can tabulate: for a map base every field of the map record
/// (MapTaskSummary, with the run's metrics `metric_names`) and `map_status`; for an analyze base
/// the scores, sweep, PERMANOVA and pair statistics and mean_<metric> for every metric.
/// Throws ConfigError for another task.
std::vector<std::string> ablation_metric_names(const std::string& task,
                                               const std::vector<std::string>& metric_names);
/// The default columns of a task.
std::vector<std::string> default_ablation_metrics(const std::string& task);

/// Reads and strictly checks an ablation config: unknown top-level keys, a base that does not
/// load or whose task is neither map nor analyze, a grid key or value the run config rejects
/// (unknown key, wrong type, out of range, unknown plugin), duplicate or nested grid keys,
/// unknown metrics — each a ConfigError naming the file, line, column and key. A grid value
/// that is rejected with the base alone but accepted together with another axis's value (e.g.
/// a corrector parameter next to a corrector type) is not an error here: the variants where it
/// is invalid are recorded as failed when run. Throws IOError if a file cannot be read.
AblationConfig load_ablation_config(const std::string& path, const Registries& registries);
/// The same from YAML text; `base_dir` is the folder the base path is relative to.
AblationConfig parse_ablation_config(const std::string& yaml_text, const std::string& file,
                                     const std::string& base_dir, const Registries& registries);

/// Every variant of the grid, in cartesian order (the first axis varies slowest).
std::vector<AblationVariant> expand_grid(const AblationConfig& config);

/// The run config of a variant: the base with the variant's overrides. Throws ConfigError.
LoadedConfig variant_config(const AblationConfig& config, const AblationVariant& variant);

/// One row of the ablation table.
struct AblationRow {
  int index = 0;
  std::string name;
  std::vector<std::string> values;  ///< label of the chosen value, per axis
  bool ok = false;
  std::string reason;                ///< why it failed (empty when ok)
  std::vector<std::string> metrics;  ///< one text per AblationConfig::metrics ("" = missing)
  double time_ms = 0.0;              ///< wall time of the variant's run
  bool reused = false;               ///< taken from a finished variant on --resume
};

struct AblationRequest {
  std::filesystem::path out;  ///< the ablation folder
  bool resume = false;        ///< keep finished variants whose resolved config is unchanged
  int threads = -1;           ///< worker threads per variant; -1 = each variant's config
  Provenance provenance;      ///< command line, extra dependency versions
  bool quiet = false;         ///< no per-variant lines on stderr
};

struct AblationResult {
  std::vector<AblationRow> rows;  ///< one per variant, in index order
  int failed = 0;
  int reused = 0;
};

/// Runs every variant (one after the other, so that their times compare) into
/// `request.out/variants/<name>/` and writes ablation.csv, ablation.md and figures/ablation
/// (.png, .svg) into `request.out`. A variant's failure is recorded, never thrown. Throws
/// IOError if the folder cannot be written.
AblationResult run_ablation(const AblationConfig& config, const Registries& registries,
                            const AblationRequest& request);

/// The table (CSV and Markdown) and the figure of a finished ablation.
void write_ablation_outputs(const AblationConfig& config, const std::vector<AblationRow>& rows,
                            const std::filesystem::path& out);

}  // namespace fdaqc
