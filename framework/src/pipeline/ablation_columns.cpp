// The columns of an ablation table: which columns a map or analyze base offers, their defaults,
// and how one finished variant's cells are read (from the map task's record, or back from the
// tables the analysis wrote).
#include <algorithm>
#include <cmath>
#include <map>

#include "ablation_internal.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/record_io.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/pipeline/ablation.h"

namespace fdaqc {

using ablation_detail::ablation_columns;
using ablation_detail::num;

namespace {

// Default columns of a map base, in order; any field of MapTaskSummary or metric of the base
// run can be asked for (map_columns).
const std::vector<std::string> kDefaultMapColumns = {"d_fda",
                                                     "d_qc",
                                                     "max_abs_mu",
                                                     "flipped_faces",
                                                     "iterations",
                                                     "branch",
                                                     "landmark_residual_max",
                                                     "registration_ms",
                                                     "map_ms"};

// Columns of an analyze base (read back from the variant's scores, sweep, PERMANOVA and pair
// tables, which are the analysis's own outputs), besides mean_<metric> for every metric of the
// run. The first kDefaultAnalyzeMetrics are the defaults.
const std::vector<std::string> kAnalyzeMetrics = {"beta_star",
                                                  "n_clusters",
                                                  "ari",
                                                  "nmi",
                                                  "purity",
                                                  "ari_qc_only",
                                                  "ari_fda_only",
                                                  "failed_pairs",
                                                  "pairs_with_flips",
                                                  "mean_iterations",
                                                  "max_landmark_residual",
                                                  "mean_pair_ms",
                                                  "loo_1nn",
                                                  "n_singletons",
                                                  "permanova_r2",
                                                  "permanova_p",
                                                  "pairs"};
constexpr size_t kDefaultAnalyzeMetrics = 12;

// `map_status` names the map record's `status` (the ablation row has a status of its own).
std::string map_field_name(const std::string& column) {
  return column == "map_status" ? "status" : column;
}

}  // namespace

namespace ablation_detail {

// Every column a base can tabulate, with its kind: the map record's fields (metrics of the base
// run expanded), or the analysis table above plus mean_<metric>.
std::vector<FieldInfo> ablation_columns(const std::string& task,
                                        const std::vector<std::string>& metric_names) {
  std::vector<FieldInfo> out;
  if (task == "map") {
    MapTaskSummary s;
    for (const auto& m : metric_names) s.metrics.push_back({m});
    out = record_fields(s);
    out.push_back({"map_status", FieldKind::kText, "the map's status"});
  } else if (task == "analyze") {
    for (const auto& n : kAnalyzeMetrics) out.push_back({n, FieldKind::kNumber, ""});
    for (const auto& m : metric_names)
      out.push_back({"mean_" + m, FieldKind::kNumber, "mean over the mapped pairs"});
  } else {
    throw ConfigError("ablation: task '" + task + "' cannot be ablated (map or analyze)");
  }
  return out;
}

std::string num(double x) { return config::shortest_double(x); }

std::vector<std::string> map_metrics(const MapTaskSummary& s,
                                     const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const auto& n : names) out.push_back(record_cell(s, map_field_name(n)));
  return out;
}

}  // namespace ablation_detail

namespace {

double field_number(const io::CsvTable& t, const io::CsvRow& row, const std::string& column) {
  const int c = t.column(column);
  double v = std::nan("");
  if (c < 0 || c >= static_cast<int>(row.fields.size()) ||
      !io::parse_number(row.fields[static_cast<size_t>(c)], v))
    throw IOError(t.where(row) + ": column '" + column + "' is missing or not a number");
  return v;
}

std::string field_text(const io::CsvTable& t, const io::CsvRow& row, const std::string& column) {
  const int c = t.column(column);
  if (c < 0 || c >= static_cast<int>(row.fields.size()))
    throw IOError(t.where(row) + ": column '" + column + "' is missing");
  return row.fields[static_cast<size_t>(c)];
}

// scores.csv: the clustering at the chosen β.
void read_scores(const std::filesystem::path& dir, std::map<std::string, std::string>& v) {
  const io::CsvTable t = io::read_csv(dir / "scores.csv", io::CsvHeader::kYes);
  if (t.rows.empty()) throw IOError((dir / "scores.csv").string() + ": no row");
  const auto& r = t.rows.front();
  for (const char* c : {"beta_star", "ari", "nmi", "purity", "loo_1nn"})
    v[c] = num(field_number(t, r, c));
  v["n_clusters"] = field_text(t, r, "n_clusters");
  v["n_singletons"] = field_text(t, r, "n_singletons");
}

// beta_sweep.csv: its first and last rows are the single-term clusterings.
void read_sweep(const std::filesystem::path& dir, std::map<std::string, std::string>& v) {
  const io::CsvTable t = io::read_csv(dir / "beta_sweep.csv", io::CsvHeader::kYes);
  if (t.rows.empty()) throw IOError((dir / "beta_sweep.csv").string() + ": no row");
  // β = 0 is the interior (QC) term alone, β = 1 the boundary (FDA) term alone (paper Table 1).
  v["ari_qc_only"] = num(field_number(t, t.rows.front(), "ari"));
  v["ari_fda_only"] = num(field_number(t, t.rows.back(), "ari"));
}

// permanova.csv (optional): the test of the combined distance at the chosen β.
void read_permanova(const std::filesystem::path& dir, std::map<std::string, std::string>& v) {
  if (std::filesystem::exists(dir / "permanova.csv")) {
    const io::CsvTable t = io::read_csv(dir / "permanova.csv", io::CsvHeader::kYes);
    for (const auto& r : t.rows)
      if (field_text(t, r, "matrix") == "d_combined_best_beta") {
        v["permanova_r2"] = num(field_number(t, r, "r_squared"));
        v["permanova_p"] = num(field_number(t, r, "p_value"));
      }
  }
}

// pairs.csv: counts, means and maxima over the mapped pairs, and mean_<metric> for the metric
// columns among `names`.
void read_pairs(const std::filesystem::path& dir, const std::vector<std::string>& names,
                std::map<std::string, std::string>& v) {
  const io::CsvTable t = io::read_csv(dir / "pairs.csv", io::CsvHeader::kYes);
  long pairs = 0, failed = 0, flips = 0;
  double iterations = 0, residual = 0, ms = 0;
  long ok = 0;
  // mean_<metric> for every metric column of pairs.csv (missing values are left out).
  std::map<std::string, std::pair<double, long>> metric_sums;
  for (const auto& r : t.rows) {
    ++pairs;
    if (field_text(t, r, "status") == "error") {
      ++failed;
      continue;
    }
    ++ok;
    if (field_number(t, r, "flipped_faces") > 0) ++flips;
    iterations += field_number(t, r, "iterations");
    residual = std::max(residual, field_number(t, r, "landmark_residual_max"));
    ms += field_number(t, r, "ms");
    for (const auto& n : names) {
      if (n.rfind("mean_", 0) != 0) continue;
      const int col = t.column(n.substr(5));
      double value = 0.0;
      if (col < 0 || col >= static_cast<int>(r.fields.size())) continue;
      if (!io::parse_number(r.fields[static_cast<size_t>(col)], value)) continue;
      auto& [sum, count] = metric_sums[n];
      sum += value;
      ++count;
    }
  }
  v["pairs"] = std::to_string(pairs);
  v["failed_pairs"] = std::to_string(failed);
  v["pairs_with_flips"] = std::to_string(flips);
  if (ok > 0) {
    v["mean_iterations"] = num(iterations / static_cast<double>(ok));
    v["max_landmark_residual"] = num(residual);
    v["mean_pair_ms"] = num(ms / static_cast<double>(ok));
  }
  for (const auto& [name, sum_count] : metric_sums)
    if (sum_count.second > 0)
      v[name] = num(sum_count.first / static_cast<double>(sum_count.second));
}

}  // namespace

namespace ablation_detail {

// The analysis writes its results as tables; the ablation reads them back rather than reaching
// into the analysis, so the numbers in the ablation table are the ones in the run folder.
std::vector<std::string> analyze_metrics(const std::filesystem::path& dir,
                                         const std::vector<std::string>& names) {
  std::map<std::string, std::string> v;
  read_scores(dir, v);
  read_sweep(dir, v);
  read_permanova(dir, v);
  read_pairs(dir, names, v);
  std::vector<std::string> out;
  for (const auto& n : names) out.push_back(v.count(n) ? v[n] : "");
  return out;
}

}  // namespace ablation_detail

std::vector<std::string> ablation_metric_names(const std::string& task,
                                               const std::vector<std::string>& metric_names) {
  std::vector<std::string> names;
  for (const auto& f : ablation_columns(task, metric_names)) names.push_back(f.name);
  return names;
}

std::vector<std::string> default_ablation_metrics(const std::string& task) {
  if (task == "map") return kDefaultMapColumns;
  if (task == "analyze")
    return {kAnalyzeMetrics.begin(), kAnalyzeMetrics.begin() + kDefaultAnalyzeMetrics};
  throw ConfigError("ablation: task '" + task + "' cannot be ablated (map or analyze)");
}

}  // namespace fdaqc
