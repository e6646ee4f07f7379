// The outputs of an ablation: the table (ablation.csv with every digit, ablation.md for
// reading) and the figure comparing time and quality across variants.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "ablation_internal.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/pipeline/ablation.h"
#include "fdaqc/viz/figure.h"

namespace fdaqc {

using ablation_detail::num;

namespace {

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

// The variants as the figure shows them: one y tick per variant with its label (blanks for the
// second panel), the time and quality ranges, and the plotted quality (NaN if none).
struct FigureRows {
  std::vector<double> ticks;
  std::vector<std::string> labels, blanks;
  double max_time = 0.0, max_quality = 0.0, min_quality = 0.0;
  std::vector<double> quality;
};

FigureRows figure_rows(const AblationConfig& c, const std::vector<AblationRow>& rows) {
  const int n = static_cast<int>(rows.size());
  const auto metric_it = std::find(c.metrics.begin(), c.metrics.end(), c.plot_metric);
  const size_t metric_col = static_cast<size_t>(metric_it - c.metrics.begin());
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
  return {std::move(ticks), std::move(labels), std::move(blanks), max_time,
          max_quality,      min_quality,       std::move(quality)};
}

// The bar of one variant, from x0 to x1 at height y.
void bar(viz::Panel& p, double y, double x0, double x1, const viz::RGBA& color) {
  Points2 box(4, 2);
  box << x0, y - 0.36, x1, y - 0.36, x1, y + 0.36, x0, y + 0.36;
  p.polygon(box, color, {.color = viz::colors::dark_grey, .width = 0.5});
}

// Colour = value of the first axis, so the main alternative reads at a glance: time and quality
// bars with their values, or "failed", one row per variant.
void draw_bars(const AblationConfig& c, const std::vector<AblationRow>& rows, const FigureRows& f,
               viz::Panel& time_panel, viz::Panel& quality_panel) {
  const int n = static_cast<int>(rows.size());
  const double max_time = f.max_time, max_quality = f.max_quality, min_quality = f.min_quality;
  const std::vector<double>& quality = f.quality;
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
}

// The first axis's alternatives as colour swatches (at most 10).
void add_colour_legend(const AblationConfig& c, viz::Panel& quality_panel) {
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
}

// Ranges, ticks, labels and titles of the time and quality panels.
void set_panel_axes(const AblationConfig& c, int n, const FigureRows& f, viz::Panel& time_panel,
                    viz::Panel& quality_panel) {
  const double max_time = f.max_time, max_quality = f.max_quality, min_quality = f.min_quality;
  const std::vector<double>& ticks = f.ticks;
  time_panel.set_axes(true).set_grid(true).set_x_label("time per variant (s)");
  time_panel.set_x_range(0.0, 1.16 * max_time).set_y_range(-0.7, n - 0.3);
  time_panel.set_y_ticks(ticks, f.labels).set_legend(viz::LegendPosition::None);
  time_panel.set_title("time (colour: " + axis_header(c.axes.front().key) + ")");
  quality_panel.set_axes(true).set_grid(true).set_x_label(c.plot_metric);
  const double span = max_quality - min_quality;
  quality_panel.set_x_range(min_quality - (min_quality < 0 ? 0.05 * span : 0.0),
                            max_quality + 0.2 * span);
  quality_panel.set_y_range(-0.7, n - 0.3).set_y_ticks(ticks, f.blanks);
  quality_panel.set_title(c.plot_metric).set_legend(viz::LegendPosition::OutsideRight);
}

void write_figure(const AblationConfig& c, const std::vector<AblationRow>& rows,
                  const std::filesystem::path& stem) {
  const int n = static_cast<int>(rows.size());
  viz::Figure fig({.width = 1250,
                   .height = 130.0 + 26.0 * std::max(n, 3),
                   .cols = 2,
                   .title = "ablation of " + std::filesystem::path(c.base).filename().string() +
                            ": " + std::to_string(n) + " variants"});
  viz::Panel& time_panel = fig.panel(0);
  viz::Panel& quality_panel = fig.panel(1);
  const FigureRows f = figure_rows(c, rows);
  draw_bars(c, rows, f, time_panel, quality_panel);
  add_colour_legend(c, quality_panel);
  set_panel_axes(c, n, f, time_panel, quality_panel);
  fig.save_png_and_svg(stem);
}

// ablation.csv: one row per variant, every digit of the metrics.
void write_csv(const AblationConfig& c, const std::vector<AblationRow>& rows,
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
}

// ablation.md: the same table for reading (six significant digits), then the failed variants.
void write_markdown(const AblationConfig& c, const std::vector<AblationRow>& rows,
                    const std::filesystem::path& out) {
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
}

}  // namespace

void write_ablation_outputs(const AblationConfig& c, const std::vector<AblationRow>& rows,
                            const std::filesystem::path& out) {
  write_csv(c, rows, out);
  write_markdown(c, rows, out);
  std::filesystem::create_directories(out / "figures");
  write_figure(c, rows, out / "figures" / "ablation");
}

}  // namespace fdaqc
