#pragma once
// Internals of the figure renderer (not part of the API in fdaqc/viz/figure.h). Panels record
// primitives (figure_panel.cpp); Figure (figure.cpp) lays the grid out (figure_layout.cpp) and
// replays the primitives (figure_items.cpp) with the drawing helpers of figure_draw.cpp on a
// Cairo context, the same code for the PNG (image), PDF and SVG surfaces. Text is the one
// exception: Cairo's SVG surface would write glyph outlines, so for SVG the Painter records each
// label (a TextRecord) and figure.cpp writes them as <text> elements (figure_svg.cpp).
#include <cairo.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "fdaqc/viz/figure.h"
#include "fdaqc/viz/ticks.h"

namespace fdaqc::viz {
namespace detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
};

struct Bounds {
  double xmin = kInf, xmax = -kInf, ymin = kInf, ymax = -kInf;
  void add_x(double x) {
    if (std::isfinite(x)) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
  }
  void add_y(double y) {
    if (std::isfinite(y)) ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  }
  void add(double x, double y) {
    if (std::isfinite(x) && std::isfinite(y)) add_x(x), add_y(y);
  }
  void add(const Points2& p) {
    for (Eigen::Index i = 0; i < p.rows(); ++i) add(p(i, 0), p(i, 1));
  }
  void add(const Bounds& b) { add_x(b.xmin), add_x(b.xmax), add_y(b.ymin), add_y(b.ymax); }
  bool has_x() const { return xmin <= xmax; }
  bool has_y() const { return ymin <= ymax; }
};

// ---- recorded primitives ----
struct PathItem {
  Points2 pts;
  bool closed = false;
  LineStyle style;  // width 0 = no stroke
  RGBA fill = colors::transparent;
  std::optional<MarkerStyle> markers;
  std::string legend;
};
struct PointsItem {
  Points2 pts;
  MarkerStyle style;
  std::string legend;
};
struct LabelsItem {
  Points2 anchors;
  std::vector<std::string> texts;
  LabelStyle style;
  double clearance = 0;
  bool radial = true;  // false: centred on the anchor
  // Centred above the anchor, each text moved to the nearest spot (up or down in steps of its
  // height, then sideways) where it overlaps no text placed before it and stays in the plot.
  bool avoid_overlap = false;
};
struct SegmentsItem {
  Points2 from, to;
  LineStyle style;
};
struct MeshItem {
  Points2 v;
  Eigen::Matrix<int, Eigen::Dynamic, 3> f;
  std::vector<RGBA> face_colors;  // empty: uniform fill
  RGBA fill = colors::transparent;
  LineStyle wire;
};
struct ImageItem {  // also used for heatmaps (nearest-neighbour cells)
  int w = 0, h = 0;
  std::vector<std::uint32_t> argb;  // premultiplied ARGB32, row-major
  PixelToWorld map;
  double alpha = 1;
  bool nearest = false;
};
struct RefLineItem {
  bool vertical = true;
  double value = 0;
  LineStyle style;
  std::string label;
};
using Item =
    std::variant<PathItem, PointsItem, LabelsItem, SegmentsItem, MeshItem, ImageItem, RefLineItem>;

struct AxisSpec {
  std::optional<std::pair<double, double>> range;
  std::optional<std::vector<double>> ticks;
  std::vector<std::string> tick_labels;
  std::string label;
};

// `c` with its alpha scaled by `alpha`, as premultiplied ARGB32.
std::uint32_t pack(const RGBA& c, double alpha = 1.0);

// The data extent of one recorded item.
Bounds item_bounds(const Item& item);

// Throws InputError naming `what` if a coordinate of `p` is not finite.
void require_finite(const Points2& p, const char* what);

}  // namespace detail

/// What a Panel recorded: its settings and items, replayed by Figure.
struct PanelData {
  std::string title;
  bool axes = false;
  std::optional<bool> equal;
  std::optional<bool> grid;
  detail::AxisSpec x, y;
  LegendPosition legend_pos = LegendPosition::Best;
  std::vector<LegendEntry> extra_legend;
  std::optional<ColorScale> cbar;
  std::string cbar_label;
  Extend cbar_extend = Extend::Neither;
  std::vector<detail::Item> items;
  bool heatmap = false;
  int heat_rows = 0, heat_cols = 0;

  bool equal_aspect() const { return equal.value_or(!axes); }
  bool show_grid() const { return grid.value_or(axes && !heatmap); }
  bool clipped() const { return x.range || y.range; }

  detail::Bounds content() const;
  std::vector<LegendEntry> legend_entries() const;
};

namespace detail {

struct CairoDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
  void operator()(cairo_pattern_t* p) const { cairo_pattern_destroy(p); }
};
template <class T>
using CairoPtr = std::unique_ptr<T, CairoDeleter>;

// Sets `c` as the source colour of `cr`.
void set_color(cairo_t* cr, const RGBA& c);

// Sets colour, width, dash, round joins and caps of `s` as the stroke of `cr`.
void apply_line(cairo_t* cr, const LineStyle& s);

/// One label as the SVG writer needs it: anchor in page px (device space), rotation, and the
/// offset of the baseline below the anchor in the text's own (rotated) frame.
struct TextRecord {
  std::string text;
  double x = 0, y = 0;  // anchor, page px
  double angle = 0;     // radians, clockwise on the page (Cairo's sense)
  double ha = 0;        // 0 / 0.5 / 1 = start / middle / end at the anchor
  double dx = 0;        // extra shift along the text for other ha values, px
  double baseline = 0;  // baseline below the anchor, px
  double size = 10;     // font size, px
  bool bold = false;
  RGBA color = colors::black;
  RGBA halo = colors::transparent;
  double halo_width = 0;
};

/// Text drawing and measuring with the figure's font. With a `record` list (SVG output), text is
/// recorded there instead of drawn, to become editable <text> elements; otherwise it is drawn
/// with cairo_show_text, which PDF surfaces keep as real (selectable, editable) text.
class Painter {
 public:
  Painter(cairo_t* cr, const FigureOptions& o, std::vector<TextRecord>* record = nullptr)
      : cr_(cr), o_(o), record_(record) {}
  cairo_t* cr() const { return cr_; }
  double fs() const { return o_.font_size; }
  double tick_fs() const { return 0.85 * o_.font_size; }

  void font(double size, bool bold) const {
    cairo_select_font_face(cr_, o_.font_family.c_str(), CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
  }
  double width(const std::string& s, double size, bool bold = false) const {
    font(size, bold);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    return e.x_advance;
  }
  /// Draws s with its anchor at (x, y): ha 0/0.5/1 = left/centre/right, va 0/0.5/1 =
  /// top/middle/bottom of the text line; rotated by `angle` (radians, about the anchor).
  /// Vertical placement uses fixed fractions of the font size, not glyph extents, so that
  /// labels of one axis share a baseline ("0.1" and "0.2" do not jump).
  void text(const std::string& s, double x, double y, double ha, double va, double size,
            const RGBA& color, bool bold = false, double angle = 0.0,
            const RGBA& halo = colors::transparent, double halo_width = 0.0) const;

 private:
  cairo_t* cr_;
  const FigureOptions& o_;
  std::vector<TextRecord>* record_;
};

// The SVG document Cairo wrote (`svg`) with `texts` added as <text> elements in a top layer
// (after all graphics, in drawing order), in font `family`.
std::string add_svg_text(const std::string& svg, const std::vector<TextRecord>& texts,
                         const std::string& family);

// Draws one marker centred at page position (x, y).
void draw_marker(cairo_t* cr, const MarkerStyle& st, double x, double y);

struct Ticks {
  std::vector<double> at;
  std::vector<std::string> labels;
};

// Ticks of axis `a` within [lo, hi]: its own values and labels if set, else nice ticks.
Ticks make_ticks(const AxisSpec& a, double lo, double hi, int max_ticks);

/// Geometry of a colour bar with its ticks and label, shared by panel and figure bars.
struct ColorbarGeom {
  static constexpr double kBar = 14.0, kGap = 10.0, kTick = 4.0;
  static double reserve(const Painter& p, const ColorScale& s, const std::string& label) {
    double w = 0;
    for (double v : nice_ticks(s.vmin, s.vmax, 7))
      w = std::max(w, p.width(format_tick(v, nice_tick_step(s.vmin, s.vmax, 7)), p.tick_fs()));
    return kGap + kBar + kTick + 3 + w + (label.empty() ? 0 : 6 + p.fs() * 1.1) + 4;
  }
};

// Draws a vertical colour bar in `bar` with its ticks and (rotated) label on the right, and
// extend triangles (as tall as the bar is wide) beyond the ends `extend` names.
void draw_colorbar(const Painter& p, const ColorScale& s, const std::string& label, Rect bar,
                   Extend extend = Extend::Neither);

/// A legend box: its entries, measured size and row height.
struct Legend {
  std::vector<LegendEntry> entries;
  double w = 0, h = 0, row = 0;
  static constexpr double kPad = 6.0, kSwatch = 24.0;

  void measure(const Painter& p);
  void draw(const Painter& p, double x, double y) const;
};

/// Where everything of one panel goes on the page.
struct PanelLayout {
  Rect cell, plot;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data range shown
  double sx = 1, sy = 1;                  // px per world unit
  Ticks xt, yt;
  double tick_fs = 10;
  bool rotate_x = false;
  std::optional<Rect> cbar;
  Legend legend;
  double legend_x = 0, legend_y = 0;

  Vec2 page(double x, double y) const {
    return {plot.x + (x - x0) * sx, plot.y + plot.h - (y - y0) * sy};
  }
};

// Where everything of panel `d` goes in `cell` (page pixels).
PanelLayout layout_panel(const Painter& p, const PanelData& d, Rect cell);

// Draws one recorded item of a panel laid out as `L`.
void draw_item(const Painter& p, const PanelLayout& L, const Item& item);

// Reference-line labels go on top of everything in the plot so curves never hide them.
void draw_refline_labels(const Painter& p, const PanelLayout& L, const PanelData& d);

// Draws panel `d` laid out as `L`: title, grid, items, axes, legend and colour bar.
void draw_panel(const Painter& p, const PanelData& d, const PanelLayout& L);

}  // namespace detail
}  // namespace fdaqc::viz
