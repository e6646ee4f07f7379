#include "fdaqc/pipeline/ablation.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/record_io.h"
#include "fdaqc/core/stopwatch.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/pipeline/analyze.h"
#include "fdaqc/pipeline/map_task.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/viz/figure.h"

namespace fdaqc {

namespace {

using config::fail;
using config::location;

const std::vector<std::string> kTopLevelKeys = {"base", "set", "grid", "metrics", "plot"};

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

std::string emit_flow(const YAML::Node& node) {
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

// Folder-safe text: letters, digits and ._+= kept, runs of anything else become one '_'.
std::string slug(const std::string& text, size_t max_length) {
  std::string out;
  for (char c : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' ||
                      c == '+' || c == '=' || c == '-';
    if (keep)
      out += c;
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  if (out.size() > max_length) out.resize(max_length);
  return out.empty() ? "value" : out;
}

std::vector<std::string> read_string_list(const YAML::Node& node, const std::string& file,
                                          const std::string& key) {
  if (!node.IsSequence()) fail(node, file, key, "expected a list of strings");
  std::vector<std::string> out;
  for (size_t k = 0; k < node.size(); ++k) {
    if (!node[k].IsScalar())
      fail(node[k], file, key + "." + std::to_string(k), "expected a string");
    out.push_back(node[k].Scalar());
  }
  return out;
}

LoadedConfig load_with(const AblationConfig& c, const std::vector<std::string>& overrides) {
  return load_run_config(c.base, overrides);
}

// Checks that a run config with these overrides loads and resolves; returns the error text.
std::string config_error(const AblationConfig& c, const std::vector<std::string>& overrides,
                         const Registries& registries) {
  try {
    const LoadedConfig loaded = load_with(c, overrides);
    resolve_pipeline(loaded, registries);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Resolved config without `threads`, which changes speed but not results: a variant run with
// other --threads is still the same variant on --resume.
std::string comparable_resolved(const YAML::Node& resolved) {
  YAML::Node copy = YAML::Clone(resolved);
  copy.remove("threads");
  return YAML::Dump(copy);
}

// ---- metrics of one finished variant ----

std::vector<std::string> map_metrics(const MapTaskSummary& s,
                                     const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const auto& n : names) out.push_back(record_cell(s, map_field_name(n)));
  return out;
}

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

// The analysis writes its results as tables; the ablation reads them back rather than reaching
// into the analysis, so the numbers in the ablation table are the ones in the run folder.
std::vector<std::string> analyze_metrics(const std::filesystem::path& dir,
                                         const std::vector<std::string>& names) {
  std::map<std::string, std::string> v;
  {
    const io::CsvTable t = io::read_csv(dir / "scores.csv", io::CsvHeader::kYes);
    if (t.rows.empty()) throw IOError((dir / "scores.csv").string() + ": no row");
    const auto& r = t.rows.front();
    for (const char* c : {"beta_star", "ari", "nmi", "purity", "loo_1nn"})
      v[c] = num(field_number(t, r, c));
    v["n_clusters"] = field_text(t, r, "n_clusters");
    v["n_singletons"] = field_text(t, r, "n_singletons");
  }
  {
    const io::CsvTable t = io::read_csv(dir / "beta_sweep.csv", io::CsvHeader::kYes);
    if (t.rows.empty()) throw IOError((dir / "beta_sweep.csv").string() + ": no row");
    // β = 0 is the interior (QC) term alone, β = 1 the boundary (FDA) term alone (paper Table 1).
    v["ari_qc_only"] = num(field_number(t, t.rows.front(), "ari"));
    v["ari_fda_only"] = num(field_number(t, t.rows.back(), "ari"));
  }
  if (std::filesystem::exists(dir / "permanova.csv")) {
    const io::CsvTable t = io::read_csv(dir / "permanova.csv", io::CsvHeader::kYes);
    for (const auto& r : t.rows)
      if (field_text(t, r, "matrix") == "d_combined_best_beta") {
        v["permanova_r2"] = num(field_number(t, r, "r_squared"));
        v["permanova_p"] = num(field_number(t, r, "p_value"));
      }
  }
  {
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
  std::vector<std::string> out;
  for (const auto& n : names) out.push_back(v.count(n) ? v[n] : "");
  return out;
}

// ---- the done marker of a variant: its row, written last and atomically ----

nlohmann::json row_to_json(const AblationConfig& c, const AblationRow& row,
                           const std::string& resolved) {
  nlohmann::json j;
  j["index"] = row.index;
  j["name"] = row.name;
  j["values"] = row.values;
  j["status"] = row.ok ? "ok" : "failed";
  j["reason"] = row.reason;
  nlohmann::json m = nlohmann::json::object();
  for (size_t k = 0; k < c.metrics.size() && k < row.metrics.size(); ++k)
    m[c.metrics[k]] = row.metrics[k];
  j["metrics"] = m;
  j["time_ms"] = row.time_ms;
  j["resolved_config"] = resolved;
  return j;
}

// A finished variant's row if its marker holds every metric asked for and was made from the
// same resolved config; nullopt otherwise (then the variant is run again).
std::optional<AblationRow> read_marker(const AblationConfig& c, const std::filesystem::path& path,
                                       const std::string& resolved) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  nlohmann::json j;
  try {
    in >> j;
    if (j.at("resolved_config").get<std::string>() != resolved) return std::nullopt;
    AblationRow row;
    row.index = j.at("index").get<int>();
    row.name = j.at("name").get<std::string>();
    row.values = j.at("values").get<std::vector<std::string>>();
    row.ok = j.at("status").get<std::string>() == "ok";
    row.reason = j.at("reason").get<std::string>();
    row.time_ms = j.at("time_ms").get<double>();
    const auto& m = j.at("metrics");
    for (const auto& name : c.metrics) {
      if (row.ok && !m.contains(name)) return std::nullopt;  // a column added since
      row.metrics.push_back(m.contains(name) ? m.at(name).get<std::string>() : "");
    }
    row.reused = true;
    return row;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable marker: redo the variant
  }
}

// ---- outputs ----

std::string md_cell(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

// Six significant digits in the Markdown table (the CSV keeps every digit).
std::string md_number(const std::string& text) {
  double v = 0.0;
  if (text.empty() || !io::parse_number(text, v)) return text;
  if (std::floor(v) == v && std::fabs(v) < 1e15) return text;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string axis_header(const std::string& key) {
  // "registrar.type" -> "registrar", "registrar.params.max_step" -> "registrar max_step"
  std::string out = key;
  const auto p = out.find(".params.");
  if (p != std::string::npos) out = out.substr(0, p) + " " + out.substr(p + 8);
  if (out.size() > 5 && out.compare(out.size() - 5, 5, ".type") == 0) out.resize(out.size() - 5);
  return out;
}

void write_figure(const AblationConfig& c, const std::vector<AblationRow>& rows,
                  const std::filesystem::path& stem) {
  const int n = static_cast<int>(rows.size());
  const auto metric_it = std::find(c.metrics.begin(), c.metrics.end(), c.plot_metric);
  const size_t metric_col = static_cast<size_t>(metric_it - c.metrics.begin());
  viz::Figure fig({.width = 1250,
                   .height = 130 + 26 * std::max(n, 3),
                   .cols = 2,
                   .title = "ablation of " + std::filesystem::path(c.base).filename().string() +
                            ": " + std::to_string(n) + " variants"});
  viz::Panel& time_panel = fig.panel(0);
  viz::Panel& quality_panel = fig.panel(1);
  std::vector<double> ticks;
  std::vector<std::string> labels, blanks;
  double max_time = 0.0, max_quality = 0.0, min_quality = 0.0;
  std::vector<double> quality(static_cast<size_t>(n), std::nan(""));
  for (int k = 0; k < n; ++k) {
    const auto& r = rows[static_cast<size_t>(k)];
    ticks.push_back(n - 1 - k);  // first variant at the top
    std::string label = std::to_string(r.index) + ": ";
    for (size_t a = 0; a < r.values.size(); ++a) label += (a ? " / " : "") + r.values[a];
    if (label.size() > 70) label = label.substr(0, 67) + "...";
    labels.push_back(label);
    blanks.push_back("");
    if (r.ok) {
      max_time = std::max(max_time, r.time_ms / 1000.0);
      double v = 0.0;
      if (metric_col < r.metrics.size() && io::parse_number(r.metrics[metric_col], v) &&
          std::isfinite(v)) {
        quality[static_cast<size_t>(k)] = v;
        max_quality = std::max(max_quality, v);
        min_quality = std::min(min_quality, v);
      }
    }
  }
  if (max_time <= 0.0) max_time = 1.0;
  if (max_quality <= min_quality) max_quality = min_quality + 1.0;
  // Colour = value of the first axis, so the main alternative reads at a glance.
  auto bar = [](viz::Panel& p, double y, double x0, double x1, const viz::RGBA& color) {
    Points2 box(4, 2);
    box << x0, y - 0.36, x1, y - 0.36, x1, y + 0.36, x0, y + 0.36;
    p.polygon(box, color, {.color = viz::colors::dark_grey, .width = 0.5});
  };
  for (int k = 0; k < n; ++k) {
    const auto& r = rows[static_cast<size_t>(k)];
    const double y = n - 1 - k;
    const int first_choice = [&] {
      const auto& axis = c.axes.front();
      for (size_t v = 0; v < axis.labels.size(); ++v)
        if (!r.values.empty() && axis.labels[v] == r.values.front()) return static_cast<int>(v);
      return 0;
    }();
    const viz::RGBA color = viz::category_color(first_choice);
    if (!r.ok) {
      time_panel.text({0.5 * max_time, y}, "failed", {.color = viz::colors::red});
      quality_panel.text({0.5 * (min_quality + max_quality), y}, "failed",
                         {.color = viz::colors::red});
      continue;
    }
    bar(time_panel, y, 0.0, r.time_ms / 1000.0, color);
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", r.time_ms / 1000.0);
    time_panel.text({r.time_ms / 1000.0 + 0.07 * max_time, y}, text);
    const double q = quality[static_cast<size_t>(k)];
    if (std::isfinite(q)) {
      bar(quality_panel, y, std::min(0.0, q), std::max(0.0, q), color);
      // Values next to the bars: quality differences between solvers are often far smaller
      // than the bars themselves.
      std::snprintf(text, sizeof text, "%.5g", q);
      quality_panel.text({std::max(0.0, q) + 0.1 * (max_quality - min_quality), y}, text);
    }
  }
  for (size_t v = 0; v < c.axes.front().labels.size() && v < 10; ++v) {
    viz::LegendEntry entry;
    entry.label = c.axes.front().labels[v];
    entry.marker = viz::MarkerStyle{.shape = viz::Marker::Square,
                                    .size = 10.0,
                                    .fill = viz::category_color(static_cast<int>(v)),
                                    .edge = viz::colors::dark_grey,
                                    .edge_width = 0.5};
    quality_panel.add_legend_entry(entry);  // outside the bars, right of the figure
  }
  time_panel.set_axes(true).set_grid(true).set_x_label("time per variant (s)");
  time_panel.set_x_range(0.0, 1.16 * max_time).set_y_range(-0.7, n - 0.3);
  time_panel.set_y_ticks(ticks, labels).set_legend(viz::LegendPosition::None);
  time_panel.set_title("time (colour: " + axis_header(c.axes.front().key) + ")");
  quality_panel.set_axes(true).set_grid(true).set_x_label(c.plot_metric);
  const double span = max_quality - min_quality;
  quality_panel.set_x_range(min_quality - (min_quality < 0 ? 0.05 * span : 0.0),
                            max_quality + 0.2 * span);
  quality_panel.set_y_range(-0.7, n - 0.3).set_y_ticks(ticks, blanks);
  quality_panel.set_title(c.plot_metric).set_legend(viz::LegendPosition::OutsideRight);
  fig.save_png_and_svg(stem);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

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

YAML::Node AblationConfig::resolved() const {
  YAML::Node n(YAML::NodeType::Map);
  n["base"] = base;
  n["task"] = task;
  YAML::Node s(YAML::NodeType::Sequence);
  for (const auto& x : set) s.push_back(x);
  n["set"] = s;
  YAML::Node grid(YAML::NodeType::Map);
  for (const auto& a : axes) {
    YAML::Node values(YAML::NodeType::Sequence);
    for (const auto& as : a.assignments) values.push_back(YAML::Load(as.substr(a.key.size() + 1)));
    values.SetStyle(YAML::EmitterStyle::Flow);
    grid[a.key] = values;
  }
  n["grid"] = grid;
  YAML::Node m(YAML::NodeType::Sequence);
  for (const auto& x : metrics) m.push_back(x);
  m.SetStyle(YAML::EmitterStyle::Flow);
  n["metrics"] = m;
  n["plot"]["metric"] = plot_metric;
  return n;
}

AblationConfig parse_ablation_config(const std::string& yaml_text, const std::string& file,
                                     const std::string& base_dir, const Registries& registries) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream s;
    s << file << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": invalid YAML: " << e.msg;
    throw ConfigError(s.str());
  }
  if (!root || !root.IsMap()) throw ConfigError(file + ": an ablation config must be a map");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (std::find(kTopLevelKeys.begin(), kTopLevelKeys.end(), key) == kTopLevelKeys.end())
      fail(kv.first, file, key, "unknown key; valid keys: " + config::join_choices(kTopLevelKeys));
  }
  AblationConfig c;
  c.file = file;

  // base: the run config every variant starts from.
  const YAML::Node base = root["base"];
  if (!base) throw ConfigError(file + ": base: missing (the run config to vary)");
  if (!base.IsScalar() || base.Scalar().empty())
    fail(base, file, "base", "expected the path of a run config");
  std::filesystem::path base_path(base.Scalar());
  if (base_path.is_relative()) base_path = std::filesystem::path(base_dir) / base_path;
  c.base = base_path.lexically_normal().string();
  if (const YAML::Node set = root["set"]) {
    c.set = read_string_list(set, file, "set");
    for (size_t k = 0; k < c.set.size(); ++k)
      if (c.set[k].find('=') == std::string::npos || c.set[k].front() == '=')
        fail(set[k], file, "set." + std::to_string(k), "expected key.path=value");
  }
  LoadedConfig base_loaded;
  std::vector<std::string> base_metrics;
  try {
    // A key below a plugin slot (`registrar.params.max_step`) set on a base that leaves the slot
    // at its default would create a slot without `type`, which the run config rejects. Such
    // keys refer to the base's plugin, so its type is stated first, as if the base spelled it.
    const LoadedConfig plain = load_with(c, {});
    std::vector<std::string> keys;
    for (const auto& a : c.set) keys.push_back(a.substr(0, a.find('=')));
    if (const YAML::Node g = root["grid"]; g && g.IsMap())
      for (const auto& kv : g) keys.push_back(kv.first.Scalar());
    const RunConfig& b = plain.config;
    std::vector<std::string> implied;
    for (const auto* slot :
         {&b.registrar, &b.mesher, &b.beltrami_solver, &b.overlap_corrector, &b.clusterer}) {
      const std::string& name = slot->key_path;
      const bool below = std::any_of(keys.begin(), keys.end(), [&](const std::string& k) {
        return k.rfind(name + ".", 0) == 0 && k != name + ".type";
      });
      if (below) implied.push_back(name + ".type=" + slot->type);
    }
    c.set.insert(c.set.begin(), implied.begin(), implied.end());
    base_loaded = load_with(c, c.set);
    base_metrics = resolve_pipeline(base_loaded, registries).metric_names();
  } catch (const Error& e) {
    fail(base, file, "base", std::string("the base config does not load: ") + e.what());
  }
  c.task = base_loaded.config.task;
  if (c.task != "map" && c.task != "analyze")
    fail(base, file, "base",
         "task '" + c.task + "' of the base config cannot be ablated; use a map or analyze task");

  // grid: key path -> list of alternatives.
  const YAML::Node grid = root["grid"];
  if (!grid) throw ConfigError(file + ": grid: missing (key path -> list of alternatives)");
  if (!grid.IsMap() || grid.size() == 0)
    fail(grid, file, "grid", "expected a map of key paths to lists of alternatives");
  std::vector<YAML::Node> key_nodes, value_lists;
  for (const auto& kv : grid) {
    const std::string key = kv.first.Scalar();
    const std::string where = "grid." + key;
    if (key.empty() || key.front() == '.' || key.back() == '.' ||
        key.find("..") != std::string::npos)
      fail(kv.first, file, where, "not a key path (a.b.c)");
    if (key == "task" || key.rfind("task.", 0) == 0)
      fail(kv.first, file, where, "the task cannot vary (its metrics differ); ablate one task");
    for (const auto& other : c.axes) {
      if (other.key == key) fail(kv.first, file, where, "duplicate grid key");
      const auto& [shorter, longer] =
          other.key.size() < key.size() ? std::pair{other.key, key} : std::pair{key, other.key};
      if (longer.rfind(shorter + ".", 0) == 0)
        fail(kv.first, file, where,
             "overlaps grid key '" + other.key + "' (one would overwrite the other)");
    }
    if (!kv.second.IsSequence() || kv.second.size() == 0)
      fail(kv.second, file, where, "expected a non-empty list of alternatives");
    AblationAxis axis;
    axis.key = key;
    for (size_t v = 0; v < kv.second.size(); ++v) {
      const YAML::Node value = kv.second[v];
      const std::string text = emit_flow(value);
      axis.labels.push_back(value.IsScalar() ? value.Scalar() : text);
      axis.assignments.push_back(key + "=" + text);
      axis.locations.push_back(location(value, file));
      for (size_t w = 0; w + 1 < axis.labels.size(); ++w)
        if (axis.assignments[w] == axis.assignments.back())
          fail(value, file, where, "duplicate alternative '" + axis.labels.back() + "'");
    }
    c.axes.push_back(axis);
    key_nodes.push_back(kv.first);
    value_lists.push_back(kv.second);
  }

  // metrics and plot.
  if (const YAML::Node m = root["metrics"]) {
    c.metrics = read_string_list(m, file, "metrics");
    const auto names = ablation_metric_names(c.task, base_metrics);
    for (size_t k = 0; k < c.metrics.size(); ++k) {
      if (std::find(names.begin(), names.end(), c.metrics[k]) == names.end())
        fail(m[k], file, "metrics." + std::to_string(k),
             "unknown metric '" + c.metrics[k] + "' for a " + c.task +
                 " base; valid choices: " + config::join_choices(names));
      if (std::find(c.metrics.begin(), c.metrics.begin() + static_cast<long>(k), c.metrics[k]) !=
          c.metrics.begin() + static_cast<long>(k))
        fail(m[k], file, "metrics." + std::to_string(k), "duplicate metric '" + c.metrics[k] + "'");
    }
    if (c.metrics.empty()) fail(m, file, "metrics", "expected at least one metric");
  } else {
    c.metrics = default_ablation_metrics(c.task);
  }
  for (const auto& f : ablation_columns(c.task, base_metrics))
    if ((f.kind == FieldKind::kText || f.kind == FieldKind::kBool) &&
        std::count(c.metrics.begin(), c.metrics.end(), f.name))
      c.text_metrics.push_back(f.name);
  c.plot_metric = c.task == "map" ? "d_qc" : "ari";
  if (const YAML::Node plot = root["plot"]) {
    if (!plot.IsMap()) fail(plot, file, "plot", "expected a map (metric)");
    for (const auto& kv : plot)
      if (kv.first.Scalar() != "metric")
        fail(kv.first, file, "plot." + kv.first.Scalar(), "unknown key; valid keys: metric");
    if (const YAML::Node pm = plot["metric"]) {
      if (!pm.IsScalar()) fail(pm, file, "plot.metric", "expected a metric name");
      c.plot_metric = pm.Scalar();
      if (std::find(c.metrics.begin(), c.metrics.end(), c.plot_metric) == c.metrics.end() ||
          std::count(c.text_metrics.begin(), c.text_metrics.end(), c.plot_metric))
        fail(pm, file, "plot.metric",
             "'" + c.plot_metric + "' is not a numeric column of this ablation; columns: " +
                 config::join_choices(c.metrics));
    }
  }
  if (std::find(c.metrics.begin(), c.metrics.end(), c.plot_metric) == c.metrics.end())
    c.metrics.push_back(c.plot_metric);  // the plotted measure is always tabulated

  // Each alternative must be acceptable to the run config: alone with the base, or else in at
  // least one variant of the grid (a parameter that only exists next to another axis's plugin).
  const std::vector<AblationVariant> variants = expand_grid(c);
  std::vector<std::string> variant_errors;
  for (const auto& v : variants) variant_errors.push_back(config_error(c, v.overrides, registries));
  for (size_t a = 0; a < c.axes.size(); ++a) {
    std::vector<std::string> alone(c.axes[a].assignments.size());
    bool all_fail = true;
    for (size_t k = 0; k < alone.size(); ++k) {
      std::vector<std::string> o = c.set;
      o.push_back(c.axes[a].assignments[k]);
      alone[k] = config_error(c, o, registries);
      bool rescued = false;
      for (size_t vi = 0; vi < variants.size() && !rescued; ++vi)
        rescued = variants[vi].choice[a] == static_cast<int>(k) && variant_errors[vi].empty();
      if (alone[k].empty() || rescued) {
        all_fail = false;
        alone[k].clear();
      }
    }
    if (all_fail)
      fail(key_nodes[a], file, "grid." + c.axes[a].key,
           "the base config rejects this key: " + alone.front());
    for (size_t k = 0; k < alone.size(); ++k)
      if (!alone[k].empty())
        fail(value_lists[a][k], file, "grid." + c.axes[a].key,
             "alternative '" + c.axes[a].labels[k] + "' is rejected in every variant: " + alone[k]);
  }
  return c;
}

AblationConfig load_ablation_config(const std::string& path, const Registries& registries) {
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot read the ablation config");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string base =
      std::filesystem::absolute(path).parent_path().lexically_normal().string();
  return parse_ablation_config(buffer.str(), path, base, registries);
}

std::vector<AblationVariant> expand_grid(const AblationConfig& c) {
  size_t total = 1;
  for (const auto& a : c.axes) total *= a.assignments.size();
  std::vector<AblationVariant> out;
  out.reserve(total);
  const int width = total > 1000 ? 4 : 3;
  for (size_t index = 0; index < total; ++index) {
    AblationVariant v;
    v.index = static_cast<int>(index);
    v.overrides = c.set;
    v.choice.assign(c.axes.size(), 0);
    size_t rest = index;
    for (size_t a = c.axes.size(); a-- > 0;) {  // last axis varies fastest
      const size_t n = c.axes[a].assignments.size();
      v.choice[a] = static_cast<int>(rest % n);
      rest /= n;
    }
    char number[32];
    std::snprintf(number, sizeof number, "%0*zu", width, index);
    v.name = number;
    for (size_t a = 0; a < c.axes.size(); ++a) {
      v.overrides.push_back(c.axes[a].assignments[static_cast<size_t>(v.choice[a])]);
      v.name += '-';
      v.name += slug(c.axes[a].labels[static_cast<size_t>(v.choice[a])], 24);
    }
    if (v.name.size() > 100) v.name.resize(100);
    out.push_back(std::move(v));
  }
  return out;
}

LoadedConfig variant_config(const AblationConfig& c, const AblationVariant& v) {
  return load_with(c, v.overrides);
}

AblationResult run_ablation(const AblationConfig& c, const Registries& registries,
                            const AblationRequest& request) {
  RunFolder top(request.out);
  write_file_atomic(top.file("ablation.resolved.yaml"), YAML::Dump(c.resolved()) + "\n");
  top.start(request.provenance);
  const std::vector<AblationVariant> variants = expand_grid(c);
  top.log("ablation of " + c.base + ": " + std::to_string(variants.size()) + " variants" +
          (request.resume ? " (resume)" : ""));
  AblationResult result;
  const auto say = [&](const std::string& line) {
    top.log(line);
    if (!request.quiet) std::cerr << "ablate: " << line << "\n";
  };
  for (const auto& v : variants) {
    AblationRow row;
    row.index = v.index;
    row.name = v.name;
    for (size_t a = 0; a < c.axes.size(); ++a)
      row.values.push_back(c.axes[a].labels[static_cast<size_t>(v.choice[a])]);
    const std::filesystem::path dir = request.out / "variants" / v.name;
    const std::string progress =
        "[" + std::to_string(v.index + 1) + "/" + std::to_string(variants.size()) + "] " + v.name;

    // Resolve first: a variant whose combination the config rejects is a failed variant.
    LoadedConfig loaded;
    ResolvedPipeline pipeline;
    std::string resolved_text, config_problem;
    try {
      loaded = variant_config(c, v);
      if (request.threads >= 0) loaded.config.threads = request.threads;
      pipeline = resolve_pipeline(loaded, registries);
      pipeline.resolved["threads"] = loaded.config.threads;
      resolved_text = comparable_resolved(pipeline.resolved);
    } catch (const ConfigError& e) {
      config_problem = e.what();
      resolved_text = "config error: " + config_problem;
    }

    if (request.resume) {
      if (auto done = read_marker(c, dir / "variant.json", resolved_text)) {
        say(progress + ": finished before, kept");
        ++result.reused;
        if (!done->ok) ++result.failed;
        result.rows.push_back(*done);
        continue;
      }
    }
    // Not finished (interrupted, changed since, or no --resume): start the variant afresh.
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    if (ec)
      throw IOError(dir.string() + ": cannot clear the variant folder (" + ec.message() + ")");

    if (!config_problem.empty()) {
      row.ok = false;
      row.reason = config_problem;
      row.metrics.assign(c.metrics.size(), "");
    } else {
      RunFolder folder(dir);
      folder.write_resolved_config(pipeline.resolved);
      Provenance provenance = request.provenance;
      provenance.seed = loaded.config.seed;
      provenance.threads =
          loaded.config.threads > 0
              ? loaded.config.threads
              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      folder.start(provenance);
      const auto start = std::chrono::steady_clock::now();
      try {
        if (c.task == "map") {
          const MapTaskSummary s = run_map_task(loaded, pipeline, folder);
          row.time_ms = ms_since(start);
          row.metrics = map_metrics(s, c.metrics);
        } else {
          AnalyzeRequest analyze;
          analyze.threads = provenance.threads;
          run_analyze(loaded, pipeline, analyze, folder);
          row.time_ms = ms_since(start);
          row.metrics = analyze_metrics(dir, c.metrics);
        }
        row.ok = true;
        folder.finish("success");
      } catch (const std::exception& e) {
        row.time_ms = ms_since(start);
        row.ok = false;
        row.reason = e.what();
        row.metrics.assign(c.metrics.size(), "");
        folder.log(std::string("error: ") + e.what());
        folder.finish("failed");
      }
    }
    write_file_atomic(dir / "variant.json", row_to_json(c, row, resolved_text).dump(2) + "\n");
    if (!row.ok) ++result.failed;
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.2f s", row.time_ms / 1000.0);
    say(progress + (row.ok ? ": ok, " + std::string(secs) : ": failed (" + row.reason + ")"));
    result.rows.push_back(std::move(row));
  }
  write_ablation_outputs(c, result.rows, request.out);
  top.log("ablation: " + std::to_string(result.rows.size()) + " variants, " +
          std::to_string(result.failed) + " failed, " + std::to_string(result.reused) +
          " kept from before");
  top.finish(result.failed == 0 ? "success" : "success_with_failed_variants");
  return result;
}

void write_ablation_outputs(const AblationConfig& c, const std::vector<AblationRow>& rows,
                            const std::filesystem::path& out) {
  std::ostringstream csv;
  csv << "index,variant";
  for (const auto& a : c.axes) csv << "," << io::csv_field(a.key);
  csv << ",status";
  for (const auto& m : c.metrics) csv << "," << m;
  csv << ",time_ms,reason\n";
  for (const auto& r : rows) {
    csv << r.index << "," << io::csv_field(r.name);
    for (const auto& v : r.values) csv << "," << io::csv_field(v);
    csv << "," << (r.ok ? "ok" : "failed");
    for (const auto& m : r.metrics) csv << "," << io::csv_field(m);
    csv << "," << num(std::round(r.time_ms * 1000.0) / 1000.0) << "," << io::csv_field(r.reason)
        << "\n";
  }
  write_file_atomic(out / "ablation.csv", csv.str());

  std::ostringstream md;
  md << "# Ablation of `" << std::filesystem::path(c.base).filename().string() << "` (" << c.task
     << ", " << rows.size() << " variants)\n\n";
  md << "| # |";
  for (const auto& a : c.axes) md << " " << md_cell(axis_header(a.key)) << " |";
  md << " status |";
  for (const auto& m : c.metrics) md << " " << m << " |";
  md << " time (s) |\n|---|";
  for (size_t k = 0; k < c.axes.size(); ++k) md << "---|";
  md << "---|";
  for (const auto& m : c.metrics)
    md << (std::count(c.text_metrics.begin(), c.text_metrics.end(), m) ? "---|" : "---:|");
  md << "---:|\n";
  bool any_failed = false;
  for (const auto& r : rows) {
    md << "| " << r.index << " |";
    for (const auto& v : r.values) md << " " << md_cell(v) << " |";
    md << " " << (r.ok ? "ok" : "**failed**") << " |";
    for (const auto& m : r.metrics) md << " " << md_cell(md_number(m)) << " |";
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.3f", r.time_ms / 1000.0);
    md << " " << secs << " |\n";
    any_failed = any_failed || !r.ok;
  }
  if (any_failed) {
    md << "\nFailed variants:\n\n";
    for (const auto& r : rows)
      if (!r.ok) md << "- " << r.index << " (`" << r.name << "`): " << md_cell(r.reason) << "\n";
  }
  write_file_atomic(out / "ablation.md", md.str());
  std::filesystem::create_directories(out / "figures");
  write_figure(c, rows, out / "figures" / "ablation");
}

}  // namespace fdaqc
