// The figure renderer. Panels record primitives; Figure::Impl lays the grid out and replays the
// primitives on a Cairo context, the same code for the PNG (image surface) and SVG surfaces.
#include "fdaqc/viz/figure.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <variant>

#include "fdaqc/core/errors.h"
#include "fdaqc/viz/ticks.h"

namespace fdaqc::viz {
namespace {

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

std::uint32_t pack(const RGBA& c, double alpha = 1.0) {
  const double a = std::clamp(c.a * alpha, 0.0, 1.0);
  auto ch = [&](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * a * 255.0));
  };
  return (static_cast<std::uint32_t>(std::lround(a * 255.0)) << 24) | (ch(c.r) << 16) |
         (ch(c.g) << 8) | ch(c.b);
}

Bounds item_bounds(const Item& item) {
  Bounds b;
  std::visit(
      [&](const auto& it) {
        using T = std::decay_t<decltype(it)>;
        if constexpr (std::is_same_v<T, PathItem> || std::is_same_v<T, PointsItem>) {
          b.add(it.pts);
        } else if constexpr (std::is_same_v<T, LabelsItem>) {
          b.add(it.anchors);
        } else if constexpr (std::is_same_v<T, SegmentsItem>) {
          b.add(it.from), b.add(it.to);
        } else if constexpr (std::is_same_v<T, MeshItem>) {
          b.add(it.v);
        } else if constexpr (std::is_same_v<T, ImageItem>) {
          // Pixel centres are at integers, so the image covers [-0.5, w-0.5] × [-0.5, h-0.5].
          for (double px : {-0.5, it.w - 0.5})
            for (double py : {-0.5, it.h - 0.5}) {
              const Vec2 p = it.map(px, py);
              b.add(p.x(), p.y());
            }
        } else if constexpr (std::is_same_v<T, RefLineItem>) {
          it.vertical ? b.add_x(it.value) : b.add_y(it.value);
        }
      },
      item);
  return b;
}

void require_finite(const Points2& p, const char* what) {
  if (!p.allFinite())
    throw InputError(std::string("viz: ") + what + ": non-finite coordinate in the point set");
}

}  // namespace

struct PanelData {
  std::string title;
  bool axes = false;
  std::optional<bool> equal;
  std::optional<bool> grid;
  AxisSpec x, y;
  LegendPosition legend_pos = LegendPosition::Best;
  std::vector<LegendEntry> extra_legend;
  std::optional<ColorScale> cbar;
  std::string cbar_label;
  std::vector<Item> items;
  bool heatmap = false;
  int heat_rows = 0, heat_cols = 0;

  bool equal_aspect() const { return equal.value_or(!axes); }
  bool show_grid() const { return grid.value_or(axes && !heatmap); }
  bool clipped() const { return x.range || y.range; }

  Bounds content() const {
    Bounds b;
    for (const Item& it : items) b.add(item_bounds(it));
    return b;
  }

  std::vector<LegendEntry> legend_entries() const {
    std::vector<LegendEntry> out;
    for (const Item& it : items) {
      if (const auto* p = std::get_if<PathItem>(&it); p && !p->legend.empty()) {
        LegendEntry e{p->legend, std::nullopt, p->markers, false};
        if (p->style.width > 0) e.line = p->style;
        if (!e.line && !e.marker)
          e.marker = MarkerStyle{Marker::Square, 10.0, p->fill, colors::dark_grey, 0.5};
        out.push_back(std::move(e));
      } else if (const auto* q = std::get_if<PointsItem>(&it); q && !q->legend.empty()) {
        out.push_back({q->legend, std::nullopt, q->style, false});
      }
    }
    out.insert(out.end(), extra_legend.begin(), extra_legend.end());
    return out;
  }
};

// ------------------------------------------------------------------------------------------
// Panel: recording
// ------------------------------------------------------------------------------------------
Panel::Panel() : d_(std::make_unique<PanelData>()) {}
Panel::~Panel() = default;

Panel& Panel::set_title(std::string title) {
  d_->title = std::move(title);
  return *this;
}
Panel& Panel::set_axes(bool show) {
  d_->axes = show;
  return *this;
}
Panel& Panel::set_equal_aspect(bool equal) {
  d_->equal = equal;
  return *this;
}
Panel& Panel::set_grid(bool show) {
  d_->grid = show;
  return *this;
}
Panel& Panel::set_x_label(std::string label) {
  d_->x.label = std::move(label);
  return *this;
}
Panel& Panel::set_y_label(std::string label) {
  d_->y.label = std::move(label);
  return *this;
}

namespace {
void set_range(AxisSpec& a, double lo, double hi, const char* fn) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    throw InputError(std::string("viz: ") + fn + ": need finite lo < hi, got " +
                     std::to_string(lo) + ", " + std::to_string(hi));
  a.range = std::make_pair(lo, hi);
}
void set_ticks(AxisSpec& a, std::vector<double> v, std::vector<std::string> l, const char* fn) {
  if (!l.empty() && l.size() != v.size())
    throw InputError(std::string("viz: ") + fn + ": " + std::to_string(l.size()) + " labels for " +
                     std::to_string(v.size()) + " ticks");
  a.ticks = std::move(v);
  a.tick_labels = std::move(l);
}
}  // namespace

Panel& Panel::set_x_range(double lo, double hi) {
  set_range(d_->x, lo, hi, "set_x_range");
  return *this;
}
Panel& Panel::set_y_range(double lo, double hi) {
  set_range(d_->y, lo, hi, "set_y_range");
  return *this;
}
Panel& Panel::set_x_ticks(std::vector<double> values, std::vector<std::string> labels) {
  set_ticks(d_->x, std::move(values), std::move(labels), "set_x_ticks");
  return *this;
}
Panel& Panel::set_y_ticks(std::vector<double> values, std::vector<std::string> labels) {
  set_ticks(d_->y, std::move(values), std::move(labels), "set_y_ticks");
  return *this;
}
Panel& Panel::set_legend(LegendPosition position) {
  d_->legend_pos = position;
  return *this;
}
Panel& Panel::add_legend_entry(LegendEntry entry) {
  d_->extra_legend.push_back(std::move(entry));
  return *this;
}
Panel& Panel::colorbar(const ColorScale& scale, std::string label) {
  d_->cbar = scale;
  d_->cbar_label = std::move(label);
  return *this;
}

Panel& Panel::outline(const Points2& points, const LineStyle& style, std::string legend) {
  if (points.rows() < 2) throw InputError("viz: outline: needs at least 2 points");
  require_finite(points, "outline");
  d_->items.emplace_back(PathItem{points, true, style, colors::transparent, {}, std::move(legend)});
  return *this;
}
Panel& Panel::polyline(const Points2& points, const LineStyle& style, std::string legend) {
  if (points.rows() < 2) throw InputError("viz: polyline: needs at least 2 points");
  require_finite(points, "polyline");
  d_->items.emplace_back(
      PathItem{points, false, style, colors::transparent, {}, std::move(legend)});
  return *this;
}
Panel& Panel::polygon(const Points2& points, const RGBA& fill, const LineStyle& edge) {
  if (points.rows() < 3) throw InputError("viz: polygon: needs at least 3 points");
  require_finite(points, "polygon");
  d_->items.emplace_back(PathItem{points, true, edge, fill, {}, ""});
  return *this;
}
Panel& Panel::points(const Points2& points, const MarkerStyle& style, std::string legend) {
  require_finite(points, "points");
  d_->items.emplace_back(PointsItem{points, style, std::move(legend)});
  return *this;
}
Panel& Panel::labels(const Points2& anchors, const std::vector<std::string>& texts,
                     const LabelStyle& style, double clearance) {
  if (static_cast<std::size_t>(anchors.rows()) != texts.size())
    throw InputError("viz: labels: " + std::to_string(texts.size()) + " texts for " +
                     std::to_string(anchors.rows()) + " anchors");
  require_finite(anchors, "labels");
  d_->items.emplace_back(LabelsItem{anchors, texts, style, clearance, true});
  return *this;
}
Panel& Panel::landmarks(const Points2& pts, const MarkerStyle& style, int first_number,
                        const LabelStyle& label_style) {
  points(pts, style);
  std::vector<std::string> numbers;
  for (Eigen::Index i = 0; i < pts.rows(); ++i)
    numbers.push_back(std::to_string(first_number + static_cast<int>(i)));
  LabelStyle ls = label_style;
  ls.bold = true;
  labels(pts, numbers, ls, style.size / 2 + 2.0);
  return *this;
}
Panel& Panel::segments(const Points2& from, const Points2& to, const LineStyle& style, int stride) {
  if (from.rows() != to.rows())
    throw InputError("viz: segments: " + std::to_string(from.rows()) + " start points but " +
                     std::to_string(to.rows()) + " end points");
  if (stride < 1) throw InputError("viz: segments: stride must be at least 1");
  require_finite(from, "segments");
  require_finite(to, "segments");
  SegmentsItem s;
  const Eigen::Index n = (from.rows() + stride - 1) / stride;
  s.from.resize(n, 2);
  s.to.resize(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) {
    s.from.row(k) = from.row(k * stride);
    s.to.row(k) = to.row(k * stride);
  }
  s.style = style;
  d_->items.emplace_back(std::move(s));
  return *this;
}

namespace {
void check_mesh(const TriMesh& mesh, const char* fn) {
  require_finite(mesh.vertices, fn);
  if (mesh.faces.size() > 0 &&
      (mesh.faces.minCoeff() < 0 || mesh.faces.maxCoeff() >= mesh.n_vertices()))
    throw InputError(std::string("viz: ") + fn + ": face index out of range [0, " +
                     std::to_string(mesh.n_vertices()) + ")");
}
}  // namespace

Panel& Panel::mesh(const TriMesh& mesh, const Eigen::VectorXd& face_values, const ColorScale& scale,
                   const LineStyle& wire) {
  check_mesh(mesh, "mesh");
  if (face_values.size() != mesh.n_faces())
    throw InputError("viz: mesh: " + std::to_string(face_values.size()) + " face values for " +
                     std::to_string(mesh.n_faces()) + " faces");
  MeshItem m{mesh.vertices, mesh.faces, {}, colors::transparent, wire};
  m.face_colors.reserve(face_values.size());
  for (Eigen::Index f = 0; f < face_values.size(); ++f)
    m.face_colors.push_back(scale(face_values(f)));
  d_->items.emplace_back(std::move(m));
  return *this;
}
Panel& Panel::mesh_wireframe(const TriMesh& mesh, const LineStyle& wire, const RGBA& fill) {
  check_mesh(mesh, "mesh_wireframe");
  d_->items.emplace_back(MeshItem{mesh.vertices, mesh.faces, {}, fill, wire});
  return *this;
}
Panel& Panel::image(const Eigen::MatrixXd& grey, const PixelToWorld& to_world, double vmin,
                    double vmax, double alpha) {
  if (grey.size() == 0) throw InputError("viz: image: empty image");
  if (!(vmin < vmax)) throw InputError("viz: image: need vmin < vmax");
  ImageItem im{static_cast<int>(grey.cols()), static_cast<int>(grey.rows()), {}, to_world, alpha};
  im.argb.resize(grey.size());
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const double t = std::clamp((grey(y, x) - vmin) / (vmax - vmin), 0.0, 1.0);
      im.argb[static_cast<std::size_t>(y) * im.w + x] = pack({t, t, t, 1.0});
    }
  d_->items.emplace_back(std::move(im));
  return *this;
}
Panel& Panel::image(const std::uint8_t* grey, int width, int height, int stride,
                    const PixelToWorld& to_world, double alpha) {
  if (grey == nullptr || width <= 0 || height <= 0 || stride < width)
    throw InputError("viz: image: need a buffer, width, height > 0 and stride >= width");
  ImageItem im{width, height, {}, to_world, alpha};
  im.argb.resize(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::uint32_t v = grey[static_cast<std::size_t>(y) * stride + x];
      im.argb[static_cast<std::size_t>(y) * width + x] = 0xFF000000u | (v << 16) | (v << 8) | v;
    }
  d_->items.emplace_back(std::move(im));
  return *this;
}
Panel& Panel::text(const Vec2& at, std::string text, const LabelStyle& style) {
  Points2 a(1, 2);
  a.row(0) = at.transpose();
  require_finite(a, "text");
  d_->items.emplace_back(LabelsItem{a, {std::move(text)}, style, 0.0, false});
  return *this;
}
Panel& Panel::line(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const LineStyle& style,
                   std::string legend, std::optional<MarkerStyle> markers) {
  if (x.size() != y.size())
    throw InputError("viz: line: " + std::to_string(x.size()) + " x values but " +
                     std::to_string(y.size()) + " y values");
  Points2 p(x.size(), 2);
  p.col(0) = x;
  p.col(1) = y;
  d_->items.emplace_back(
      PathItem{std::move(p), false, style, colors::transparent, markers, std::move(legend)});
  return *this;
}
Panel& Panel::vline(double x, const LineStyle& style, std::string label) {
  if (!std::isfinite(x)) throw InputError("viz: vline: non-finite position");
  d_->items.emplace_back(RefLineItem{true, x, style, std::move(label)});
  return *this;
}
Panel& Panel::hline(double y, const LineStyle& style, std::string label) {
  if (!std::isfinite(y)) throw InputError("viz: hline: non-finite position");
  d_->items.emplace_back(RefLineItem{false, y, style, std::move(label)});
  return *this;
}
Panel& Panel::heatmap(const Eigen::MatrixXd& values, const ColorScale& scale,
                      std::vector<std::string> row_labels, std::vector<std::string> col_labels) {
  if (values.size() == 0) throw InputError("viz: heatmap: empty matrix");
  if (!row_labels.empty() && row_labels.size() != static_cast<std::size_t>(values.rows()))
    throw InputError("viz: heatmap: " + std::to_string(row_labels.size()) + " row labels for " +
                     std::to_string(values.rows()) + " rows");
  if (!col_labels.empty() && col_labels.size() != static_cast<std::size_t>(values.cols()))
    throw InputError("viz: heatmap: " + std::to_string(col_labels.size()) + " column labels for " +
                     std::to_string(values.cols()) + " columns");
  const int rows = static_cast<int>(values.rows()), cols = static_cast<int>(values.cols());
  // Cell (i, j) covers x in [j, j+1], y in [rows-1-i, rows-i]: an image whose pixel centres
  // (j, i) map to (j + 0.5, rows - 0.5 - i).
  ImageItem im{cols, rows, {}, PixelToWorld{1, 0, 0.5, 0, -1, rows - 0.5}, 1.0, true};
  im.argb.resize(values.size());
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      im.argb[static_cast<std::size_t>(i) * cols + j] = pack(scale(values(i, j)));
  d_->items.emplace_back(std::move(im));
  d_->heatmap = true;
  d_->heat_rows = rows;
  d_->heat_cols = cols;
  d_->axes = true;
  d_->equal = true;
  if (!col_labels.empty()) {
    std::vector<double> at;
    for (int j = 0; j < cols; ++j) at.push_back(j + 0.5);
    set_x_ticks(at, std::move(col_labels));
  } else {
    set_x_ticks({}, {});
  }
  if (!row_labels.empty()) {
    std::vector<double> at;
    for (int i = 0; i < rows; ++i) at.push_back(rows - 0.5 - i);
    set_y_ticks(at, std::move(row_labels));
  } else {
    set_y_ticks({}, {});
  }
  return *this;
}

void scatter_by_category(Panel& panel, const Points2& xy, const std::vector<int>& shape_category,
                         const std::vector<int>& color_category,
                         const std::vector<std::string>& shape_names,
                         const std::vector<std::string>& color_names,
                         const std::string& shape_title, const std::string& color_title,
                         double marker_size) {
  const auto n = static_cast<std::size_t>(xy.rows());
  if (shape_category.size() != n || color_category.size() != n)
    throw InputError("viz: scatter_by_category: " + std::to_string(n) + " points but " +
                     std::to_string(shape_category.size()) + " shape and " +
                     std::to_string(color_category.size()) + " colour categories");
  int n_shape = 0, n_color = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (shape_category[i] < 0 || color_category[i] < 0)
      throw InputError("viz: scatter_by_category: negative category at point " + std::to_string(i));
    n_shape = std::max(n_shape, shape_category[i] + 1);
    n_color = std::max(n_color, color_category[i] + 1);
  }
  auto name = [](const std::vector<std::string>& names, int k) {
    return static_cast<std::size_t>(k) < names.size() ? names[k] : std::to_string(k);
  };
  // One points() call per (shape, colour) pair keeps the SVG grouped and the order stable.
  for (int s = 0; s < n_shape; ++s)
    for (int c = 0; c < n_color; ++c) {
      std::vector<Eigen::Index> rows;
      for (std::size_t i = 0; i < n; ++i)
        if (shape_category[i] == s && color_category[i] == c) rows.push_back(i);
      if (rows.empty()) continue;
      Points2 p(rows.size(), 2);
      for (std::size_t k = 0; k < rows.size(); ++k) p.row(k) = xy.row(rows[k]);
      panel.points(p, category_marker_style(s, category_color(c), marker_size));
    }
  panel.add_legend_entry({shape_title, std::nullopt, std::nullopt, true});
  for (int s = 0; s < n_shape; ++s)
    panel.add_legend_entry({name(shape_names, s), std::nullopt,
                            category_marker_style(s, colors::grey, marker_size), false});
  panel.add_legend_entry({color_title, std::nullopt, std::nullopt, true});
  for (int c = 0; c < n_color; ++c)
    panel.add_legend_entry(
        {name(color_names, c), std::nullopt,
         MarkerStyle{Marker::Circle, marker_size, category_color(c), colors::white, 0.8}, false});
  panel.set_legend(LegendPosition::OutsideRight);
}

MarkerStyle category_marker_style(int i, const RGBA& color, double size) {
  // The first cycle of shapes is filled with a white rim; the second is hollow (a ring in the
  // colour), so 14 categories stay distinct; the line shapes (plus, cross) have no hollow form
  // and repeat.
  const int n = kCategoryMarkers;
  const bool hollow = ((i % (2 * n)) + 2 * n) % (2 * n) >= n;
  if (hollow) return MarkerStyle{category_marker(i), size, colors::transparent, color, 1.8};
  return MarkerStyle{category_marker(i), size, color, colors::white, 0.8};
}

Marker category_marker(int i) {
  static constexpr Marker kOrder[] = {Marker::Circle,  Marker::Square,       Marker::TriangleUp,
                                      Marker::Diamond, Marker::TriangleDown, Marker::Plus,
                                      Marker::Cross};
  static_assert(std::size(kOrder) == kCategoryMarkers);
  const int n = static_cast<int>(std::size(kOrder));
  return kOrder[((i % n) + n) % n];
}

// ------------------------------------------------------------------------------------------
// Rendering
// ------------------------------------------------------------------------------------------
namespace {

struct CairoDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
  void operator()(cairo_pattern_t* p) const { cairo_pattern_destroy(p); }
};
template <class T>
using CairoPtr = std::unique_ptr<T, CairoDeleter>;

void set_color(cairo_t* cr, const RGBA& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void apply_line(cairo_t* cr, const LineStyle& s) {
  set_color(cr, s.color);
  cairo_set_line_width(cr, s.width);
  cairo_set_dash(cr, s.dash.empty() ? nullptr : s.dash.data(), static_cast<int>(s.dash.size()),
                 0.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
}

/// Text drawing and measuring with the figure's font.
class Painter {
 public:
  Painter(cairo_t* cr, const FigureOptions& o) : cr_(cr), o_(o) {}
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
            const RGBA& halo = colors::transparent, double halo_width = 0.0) const {
    if (s.empty()) return;
    cairo_save(cr_);
    font(size, bold);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_translate(cr_, x, y);
    cairo_rotate(cr_, angle);
    const double baseline = va <= 0.0 ? 0.74 * size : va >= 1.0 ? -0.22 * size : 0.36 * size;
    cairo_move_to(cr_, -ha * e.x_advance, baseline);
    cairo_text_path(cr_, s.c_str());
    if (halo.a > 0.0 && halo_width > 0.0) {
      set_color(cr_, halo);
      cairo_set_line_width(cr_, halo_width);
      cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
      cairo_set_dash(cr_, nullptr, 0, 0);
      cairo_stroke_preserve(cr_);
    }
    set_color(cr_, color);
    cairo_fill(cr_);
    cairo_restore(cr_);
  }

 private:
  cairo_t* cr_;
  const FigureOptions& o_;
};

void marker_path(cairo_t* cr, Marker m, double x, double y, double size) {
  const double r = size / 2;
  switch (m) {
    case Marker::Circle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0, 2 * std::numbers::pi);
      break;
    case Marker::Square: {
      const double s = r * 0.88;  // equal visual weight with the circle
      cairo_rectangle(cr, x - s, y - s, 2 * s, 2 * s);
      break;
    }
    case Marker::Diamond:
      cairo_move_to(cr, x, y - r * 1.1), cairo_line_to(cr, x + r * 0.8, y);
      cairo_line_to(cr, x, y + r * 1.1), cairo_line_to(cr, x - r * 0.8, y);
      cairo_close_path(cr);
      break;
    case Marker::TriangleUp:
    case Marker::TriangleDown: {
      const double sgn = m == Marker::TriangleUp ? 1.0 : -1.0;
      const double R = r * 1.15;
      cairo_move_to(cr, x, y - sgn * R);
      cairo_line_to(cr, x + R * 0.866, y + sgn * R * 0.5);
      cairo_line_to(cr, x - R * 0.866, y + sgn * R * 0.5);
      cairo_close_path(cr);
      break;
    }
    case Marker::Plus:
      cairo_move_to(cr, x - r, y), cairo_line_to(cr, x + r, y);
      cairo_move_to(cr, x, y - r), cairo_line_to(cr, x, y + r);
      break;
    case Marker::Cross: {
      const double s = r * 0.8;
      cairo_move_to(cr, x - s, y - s), cairo_line_to(cr, x + s, y + s);
      cairo_move_to(cr, x - s, y + s), cairo_line_to(cr, x + s, y - s);
      break;
    }
  }
}

void draw_marker(cairo_t* cr, const MarkerStyle& st, double x, double y) {
  cairo_new_path(cr);
  if (st.shape == Marker::Plus || st.shape == Marker::Cross) {
    // Stroked shapes: a white underlay line stands in for the rim.
    marker_path(cr, st.shape, x, y, st.size);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    if (st.edge_width > 0 && st.edge.a > 0) {
      set_color(cr, st.edge);
      cairo_set_line_width(cr, std::max(1.0, st.size / 4.5) + 2 * st.edge_width);
      cairo_stroke_preserve(cr);
    }
    set_color(cr, st.fill);
    cairo_set_line_width(cr, std::max(1.0, st.size / 4.5));
    cairo_stroke(cr);
    return;
  }
  marker_path(cr, st.shape, x, y, st.size);
  set_color(cr, st.fill);
  if (st.edge_width > 0 && st.edge.a > 0) {
    cairo_fill_preserve(cr);
    set_color(cr, st.edge);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_line_width(cr, st.edge_width);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

struct Ticks {
  std::vector<double> at;
  std::vector<std::string> labels;
};

Ticks make_ticks(const AxisSpec& a, double lo, double hi, int max_ticks) {
  Ticks t;
  if (a.ticks) {
    for (std::size_t i = 0; i < a.ticks->size(); ++i) {
      const double v = (*a.ticks)[i];
      if (v < lo - 1e-9 * (hi - lo) || v > hi + 1e-9 * (hi - lo)) continue;
      t.at.push_back(v);
      t.labels.push_back(i < a.tick_labels.size() ? a.tick_labels[i]
                                                  : format_tick(v, nice_tick_step(lo, hi)));
    }
    return t;
  }
  const double step = nice_tick_step(lo, hi, max_ticks);
  t.at = nice_ticks(lo, hi, max_ticks);
  for (double v : t.at) t.labels.push_back(format_tick(v, step));
  return t;
}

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

void draw_colorbar(const Painter& p, const ColorScale& s, const std::string& label, Rect bar) {
  cairo_t* cr = p.cr();
  const double span = s.vmax - s.vmin;
  if (!(span > 0)) return;
  CairoPtr<cairo_pattern_t> grad(cairo_pattern_create_linear(0, bar.bottom(), 0, bar.y));
  constexpr int kStops = 48;
  for (int k = 0; k <= kStops; ++k) {
    const double t = static_cast<double>(k) / kStops;
    const RGBA c = colormap(s.map, t);
    cairo_pattern_add_color_stop_rgb(grad.get(), t, c.r, c.g, c.b);
  }
  cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
  cairo_set_source(cr, grad.get());
  cairo_fill(cr);
  cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
  apply_line(cr, {colors::dark_grey, 0.8});
  cairo_stroke(cr);
  const int max_ticks = std::clamp(static_cast<int>(bar.h / 38), 3, 8);
  const double step = nice_tick_step(s.vmin, s.vmax, max_ticks);
  double label_w = 0;
  for (double v : nice_ticks(s.vmin, s.vmax, max_ticks)) {
    const double y = bar.bottom() - (v - s.vmin) / span * bar.h;
    cairo_move_to(cr, bar.right(), y);
    cairo_line_to(cr, bar.right() + ColorbarGeom::kTick, y);
    apply_line(cr, {colors::dark_grey, 0.8});
    cairo_stroke(cr);
    const std::string txt = format_tick(v, step);
    label_w = std::max(label_w, p.width(txt, p.tick_fs()));
    p.text(txt, bar.right() + ColorbarGeom::kTick + 3, y, 0.0, 0.5, p.tick_fs(), colors::dark_grey);
  }
  if (!label.empty())
    // Rotated a quarter turn counter-clockwise (reads bottom to top), its top facing the ticks.
    p.text(label, bar.right() + ColorbarGeom::kTick + 3 + label_w + 6, bar.y + bar.h / 2, 0.5, 0.0,
           p.fs(), colors::black, false, -std::numbers::pi / 2);
}

struct Legend {
  std::vector<LegendEntry> entries;
  double w = 0, h = 0, row = 0;
  static constexpr double kPad = 6.0, kSwatch = 24.0;

  void measure(const Painter& p) {
    row = p.tick_fs() * 1.55;
    double lw = 0;
    for (const auto& e : entries)
      lw = std::max(lw, p.width(e.label, p.tick_fs(), e.header) + (e.header ? 0 : kSwatch + 6));
    w = lw + 2 * kPad;
    h = entries.size() * row + 2 * kPad;
  }
  void draw(const Painter& p, double x, double y) const {
    cairo_t* cr = p.cr();
    cairo_rectangle(cr, x, y, w, h);
    set_color(cr, RGBA{1, 1, 1, 0.88});
    cairo_fill_preserve(cr);
    apply_line(cr, {colors::light_grey, 0.8});
    cairo_stroke(cr);
    double cy = y + kPad + row / 2;
    for (const auto& e : entries) {
      if (e.header) {
        p.text(e.label, x + kPad, cy, 0.0, 0.5, p.tick_fs(), colors::black, true);
      } else {
        const double sx = x + kPad;
        if (e.line) {
          LineStyle ls = *e.line;
          ls.width = std::min(ls.width, 4.0);
          apply_line(cr, ls);
          cairo_move_to(cr, sx + 1, cy);
          cairo_line_to(cr, sx + kSwatch - 1, cy);
          cairo_stroke(cr);
        }
        if (e.marker) {
          MarkerStyle ms = *e.marker;
          ms.size = std::min(ms.size, row * 0.8);
          draw_marker(cr, ms, sx + kSwatch / 2, cy);
        }
        p.text(e.label, sx + kSwatch + 6, cy, 0.0, 0.5, p.tick_fs(), colors::dark_grey);
      }
      cy += row;
    }
  }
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

void resolve_range(const std::optional<std::pair<double, double>>& fixed, double bmin, double bmax,
                   bool has, double pad_frac, double pad_abs, double& lo, double& hi) {
  if (fixed) {
    lo = fixed->first, hi = fixed->second;
    return;
  }
  if (!has) {
    lo = 0, hi = 1;
    return;
  }
  lo = bmin, hi = bmax;
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double w = std::max(std::abs(lo) * 0.1, 0.5);
    lo -= w, hi += w;
    return;
  }
  const double pad = pad_abs > 0 ? pad_abs : pad_frac * (hi - lo);
  lo -= pad, hi += pad;
}

/// The inside corner whose legend box covers the fewest data points (vertices of lines and
/// outlines, markers), ties broken top-right, top-left, bottom-right, bottom-left.
LegendPosition best_corner(const PanelData& d, const PanelLayout& L, double inset) {
  const LegendPosition order[] = {LegendPosition::TopRight, LegendPosition::TopLeft,
                                  LegendPosition::BottomRight, LegendPosition::BottomLeft};
  const double w = L.legend.w, h = L.legend.h;
  const Rect boxes[] = {{L.plot.right() - w - inset, L.plot.y + inset, w, h},
                        {L.plot.x + inset, L.plot.y + inset, w, h},
                        {L.plot.right() - w - inset, L.plot.bottom() - h - inset, w, h},
                        {L.plot.x + inset, L.plot.bottom() - h - inset, w, h}};
  std::size_t best = 0, best_count = std::numeric_limits<std::size_t>::max();
  for (std::size_t k = 0; k < 4; ++k) {
    std::size_t count = 0;
    auto tally = [&](const Points2& pts) {
      for (Eigen::Index i = 0; i + 1 <= pts.rows(); ++i) {
        // Vertices plus segment midpoints, so sparse lines through a box still count.
        for (int half = 0; half < 2; ++half) {
          if (half == 1 && i + 1 == pts.rows()) break;
          const Eigen::RowVector2d q =
              half == 0 ? Eigen::RowVector2d(pts.row(i)) : 0.5 * (pts.row(i) + pts.row(i + 1));
          if (!q.allFinite()) continue;
          const Vec2 pg = L.page(q(0), q(1));
          const Rect& b = boxes[k];
          if (pg.x() >= b.x - 4 && pg.x() <= b.right() + 4 && pg.y() >= b.y - 4 &&
              pg.y() <= b.bottom() + 4)
            ++count;
        }
      }
    };
    for (const Item& it : d.items) {
      if (const auto* a = std::get_if<PathItem>(&it)) tally(a->pts);
      if (const auto* b = std::get_if<PointsItem>(&it)) tally(b->pts);
    }
    if (count < best_count) best = k, best_count = count;
  }
  return order[best];
}

PanelLayout layout_panel(const Painter& p, const PanelData& d, Rect cell) {
  PanelLayout L;
  L.cell = cell;
  L.tick_fs = p.tick_fs();
  Rect r = cell;
  if (!d.title.empty()) {
    r.y += p.fs() * 1.6;
    r.h -= p.fs() * 1.6;
  }
  // Data range: shapes get one margin on both axes (4 % of the larger extent) so the 1:1
  // aspect is not distorted by the padding; charts pad each axis on its own.
  const Bounds b = d.content();
  if (d.heatmap) {
    L.x0 = 0, L.x1 = d.heat_cols, L.y0 = 0, L.y1 = d.heat_rows;
  } else {
    double pad = 0;
    if (d.equal_aspect() && b.has_x() && b.has_y())
      pad = 0.04 * std::max(b.xmax - b.xmin, b.ymax - b.ymin);
    resolve_range(d.x.range, b.xmin, b.xmax, b.has_x(), 0.04, pad, L.x0, L.x1);
    resolve_range(d.y.range, b.ymin, b.ymax, b.has_y(), 0.04, pad, L.y0, L.y1);
  }
  if (d.cbar) {
    const double w = ColorbarGeom::reserve(p, *d.cbar, d.cbar_label);
    r.w -= w;
    L.cbar = Rect{r.right() + ColorbarGeom::kGap, r.y, ColorbarGeom::kBar, r.h};
  }
  L.legend.entries =
      d.legend_pos == LegendPosition::None ? std::vector<LegendEntry>{} : d.legend_entries();
  L.legend.measure(p);
  const bool legend_outside = d.legend_pos == LegendPosition::OutsideRight;
  if (!L.legend.entries.empty() && legend_outside) {
    r.w -= L.legend.w + 10;
    L.legend_x = r.right() + 10;
  }
  if (d.axes) {
    if (d.heatmap) {
      // Cell labels shrink with the cells so that 48 specimen names still fit.
      const double cell_px = std::min(r.w / d.heat_cols, r.h / d.heat_rows) * 0.8;
      L.tick_fs = std::clamp(cell_px * 0.8, 4.0, p.tick_fs());
    }
    const int ny = std::clamp(static_cast<int>(r.h / 45), 3, 9);
    L.yt = make_ticks(d.y, L.y0, L.y1, ny);
    double yw = 0;
    for (const auto& s : L.yt.labels) yw = std::max(yw, p.width(s, L.tick_fs));
    const double left = 4 + 4 + yw + (d.y.label.empty() ? 0 : p.fs() * 1.5);
    const int nx = std::clamp(static_cast<int>((r.w - left) / 75), 3, 9);
    L.xt = make_ticks(d.x, L.x0, L.x1, nx);
    double xw = 0;
    for (const auto& s : L.xt.labels) xw = std::max(xw, p.width(s, L.tick_fs));
    if (d.heatmap && L.xt.at.size() > 1 && xw > 0.9 * (r.w - left) / L.xt.at.size())
      L.rotate_x = true;
    const double label_h = L.rotate_x ? xw : L.tick_fs * 1.1;
    const double bottom = 4 + 4 + label_h + (d.x.label.empty() ? 0 : p.fs() * 1.6);
    const double right =
        L.rotate_x || L.xt.labels.empty() ? 4 : p.width(L.xt.labels.back(), L.tick_fs) / 2;
    const double top = L.tick_fs * 0.6;
    r = Rect{r.x + left, r.y + top, r.w - left - right, r.h - top - bottom};
  }
  r.w = std::max(r.w, 1.0), r.h = std::max(r.h, 1.0);
  const double dx = L.x1 - L.x0, dy = L.y1 - L.y0;
  if (d.equal_aspect()) {
    const double s = std::min(r.w / dx, r.h / dy);
    L.sx = L.sy = s;
    L.plot = Rect{r.x + (r.w - s * dx) / 2, r.y + (r.h - s * dy) / 2, s * dx, s * dy};
  } else {
    L.sx = r.w / dx, L.sy = r.h / dy;
    L.plot = r;
  }
  if (L.cbar) {
    // The bar spans the drawn data box (at least 60 % of the cell) and is centred on it.
    const double h = std::max(L.plot.h, 0.6 * L.cbar->h);
    L.cbar->y = L.plot.y + L.plot.h / 2 - h / 2;
    L.cbar->h = h;
  }
  if (!L.legend.entries.empty()) {
    constexpr double kInset = 6.0;
    LegendPosition pos = d.legend_pos;
    if (pos == LegendPosition::Best) pos = best_corner(d, L, kInset);
    switch (pos) {
      case LegendPosition::TopLeft:
        L.legend_x = L.plot.x + kInset, L.legend_y = L.plot.y + kInset;
        break;
      case LegendPosition::BottomRight:
        L.legend_x = L.plot.right() - L.legend.w - kInset;
        L.legend_y = L.plot.bottom() - L.legend.h - kInset;
        break;
      case LegendPosition::BottomLeft:
        L.legend_x = L.plot.x + kInset, L.legend_y = L.plot.bottom() - L.legend.h - kInset;
        break;
      case LegendPosition::OutsideRight:
        L.legend_y = L.plot.y;
        break;
      default:
        L.legend_x = L.plot.right() - L.legend.w - kInset, L.legend_y = L.plot.y + kInset;
        break;
    }
  }
  return L;
}

void draw_path(cairo_t* cr, const PanelLayout& L, const Points2& pts, bool closed) {
  bool pen = false;
  for (Eigen::Index i = 0; i < pts.rows(); ++i) {
    if (!std::isfinite(pts(i, 0)) || !std::isfinite(pts(i, 1))) {
      pen = false;  // a NaN breaks a chart line
      continue;
    }
    const Vec2 q = L.page(pts(i, 0), pts(i, 1));
    pen ? cairo_line_to(cr, q.x(), q.y()) : cairo_move_to(cr, q.x(), q.y());
    pen = true;
  }
  if (closed) cairo_close_path(cr);
}

void draw_item(const Painter& p, const PanelLayout& L, const Item& item) {
  cairo_t* cr = p.cr();
  std::visit(
      [&](const auto& it) {
        using T = std::decay_t<decltype(it)>;
        if constexpr (std::is_same_v<T, PathItem>) {
          cairo_new_path(cr);
          draw_path(cr, L, it.pts, it.closed);
          if (it.fill.a > 0) {
            set_color(cr, it.fill);
            cairo_fill_preserve(cr);
          }
          if (it.style.width > 0) {
            apply_line(cr, it.style);
            cairo_stroke(cr);
          }
          cairo_new_path(cr);
          if (it.markers)
            for (Eigen::Index i = 0; i < it.pts.rows(); ++i)
              if (std::isfinite(it.pts(i, 0)) && std::isfinite(it.pts(i, 1))) {
                const Vec2 q = L.page(it.pts(i, 0), it.pts(i, 1));
                draw_marker(cr, *it.markers, q.x(), q.y());
              }
        } else if constexpr (std::is_same_v<T, PointsItem>) {
          for (Eigen::Index i = 0; i < it.pts.rows(); ++i) {
            const Vec2 q = L.page(it.pts(i, 0), it.pts(i, 1));
            draw_marker(cr, it.style, q.x(), q.y());
          }
        } else if constexpr (std::is_same_v<T, LabelsItem>) {
          const double size = it.style.font_size > 0 ? it.style.font_size : p.tick_fs();
          Vec2 c = Vec2::Zero();
          for (Eigen::Index i = 0; i < it.anchors.rows(); ++i)
            c += L.page(it.anchors(i, 0), it.anchors(i, 1));
          if (it.anchors.rows() > 0) c /= static_cast<double>(it.anchors.rows());
          for (Eigen::Index i = 0; i < it.anchors.rows(); ++i) {
            const Vec2 a = L.page(it.anchors(i, 0), it.anchors(i, 1));
            Vec2 at = a;
            if (it.radial) {
              Vec2 dir = a - c;
              // Near the centroid (or a single label): up and to the right, as by hand.
              dir = dir.norm() > 1e-6 ? dir.normalized() : Vec2(0.7071, -0.7071);
              const double tw = p.width(it.texts[i], size, it.style.bold);
              const double th = 0.72 * size;
              const double reach =
                  it.clearance + 1.5 + 0.5 * (std::abs(dir.x()) * tw + std::abs(dir.y()) * th);
              at = a + reach * dir;
            }
            p.text(it.texts[i], at.x(), at.y(), 0.5, 0.5, size, it.style.color, it.style.bold, 0.0,
                   it.style.halo, it.style.halo_width);
          }
        } else if constexpr (std::is_same_v<T, SegmentsItem>) {
          cairo_new_path(cr);
          for (Eigen::Index i = 0; i < it.from.rows(); ++i) {
            const Vec2 a = L.page(it.from(i, 0), it.from(i, 1));
            const Vec2 b = L.page(it.to(i, 0), it.to(i, 1));
            cairo_move_to(cr, a.x(), a.y());
            cairo_line_to(cr, b.x(), b.y());
          }
          apply_line(cr, it.style);
          cairo_stroke(cr);
        } else if constexpr (std::is_same_v<T, MeshItem>) {
          auto tri = [&](Eigen::Index f) {
            for (int k = 0; k < 3; ++k) {
              const int v = it.f(f, k);
              const Vec2 q = L.page(it.v(v, 0), it.v(v, 1));
              k == 0 ? cairo_move_to(cr, q.x(), q.y()) : cairo_line_to(cr, q.x(), q.y());
            }
            cairo_close_path(cr);
          };
          cairo_new_path(cr);
          cairo_set_dash(cr, nullptr, 0, 0);
          cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
          if (!it.face_colors.empty()) {
            for (Eigen::Index f = 0; f < it.f.rows(); ++f) {
              tri(f);
              const RGBA& c = it.face_colors[f];
              set_color(cr, c);
              if (c.a >= 1.0) {
                // Stroking each face in its own colour hides the hairline seams that
                // antialiasing leaves between abutting filled triangles.
                cairo_fill_preserve(cr);
                cairo_set_line_width(cr, 0.6);
                cairo_stroke(cr);
              } else {
                cairo_fill(cr);
              }
            }
          } else if (it.fill.a > 0) {
            for (Eigen::Index f = 0; f < it.f.rows(); ++f) tri(f);
            set_color(cr, it.fill);
            cairo_fill(cr);
          }
          if (it.wire.width > 0) {
            // One path for all faces: shared edges are painted once, so a translucent wire
            // colour stays uniform.
            for (Eigen::Index f = 0; f < it.f.rows(); ++f) tri(f);
            apply_line(cr, it.wire);
            cairo_stroke(cr);
          }
        } else if constexpr (std::is_same_v<T, ImageItem>) {
          CairoPtr<cairo_surface_t> img(
              cairo_image_surface_create(CAIRO_FORMAT_ARGB32, it.w, it.h));
          cairo_surface_flush(img.get());
          unsigned char* data = cairo_image_surface_get_data(img.get());
          const int stride = cairo_image_surface_get_stride(img.get());
          for (int y = 0; y < it.h; ++y)
            std::copy_n(
                it.argb.data() + static_cast<std::size_t>(y) * it.w, it.w,
                reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride));
          cairo_surface_mark_dirty(img.get());
          // Surface coordinate u covers pixel column floor(u), whose centre is at u = x + 0.5:
          // page = S·(A·(u - 0.5, v - 0.5) + t) + T with S = diag(sx, -sy).
          const PixelToWorld& m = it.map;
          const Vec2 o = L.page(0, 0);
          const double wx = m.x0 - 0.5 * (m.xx + m.xy), wy = m.y0 - 0.5 * (m.yx + m.yy);
          cairo_matrix_t mat;
          cairo_matrix_init(&mat, L.sx * m.xx, -L.sy * m.yx, L.sx * m.xy, -L.sy * m.yy,
                            o.x() + L.sx * wx, o.y() - L.sy * wy);
          cairo_save(cr);
          cairo_transform(cr, &mat);
          cairo_set_source_surface(cr, img.get(), 0, 0);
          cairo_pattern_set_filter(cairo_get_source(cr),
                                   it.nearest ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
          cairo_pattern_set_extend(cairo_get_source(cr), CAIRO_EXTEND_PAD);
          cairo_rectangle(cr, 0, 0, it.w, it.h);
          cairo_clip(cr);
          cairo_paint_with_alpha(cr, it.alpha);
          cairo_restore(cr);
        } else if constexpr (std::is_same_v<T, RefLineItem>) {
          cairo_new_path(cr);
          if (it.vertical) {
            const double x = L.page(it.value, 0).x();
            cairo_move_to(cr, x, L.plot.y), cairo_line_to(cr, x, L.plot.bottom());
          } else {
            const double y = L.page(0, it.value).y();
            cairo_move_to(cr, L.plot.x, y), cairo_line_to(cr, L.plot.right(), y);
          }
          apply_line(cr, it.style);
          cairo_stroke(cr);
        }
      },
      item);
}

// Reference-line labels go on top of everything in the plot so curves never hide them.
void draw_refline_labels(const Painter& p, const PanelLayout& L, const PanelData& d) {
  for (const Item& item : d.items) {
    const auto* it = std::get_if<RefLineItem>(&item);
    if (!it || it->label.empty()) continue;
    if (it->vertical) {
      const double x = L.page(it->value, 0).x();
      const bool flip = x > L.plot.x + 0.75 * L.plot.w;  // keep the label inside the plot
      p.text(it->label, flip ? x - 4 : x + 4, L.plot.y + 3, flip ? 1.0 : 0.0, 0.0, L.tick_fs,
             it->style.color.with_alpha(1.0), false, 0.0, colors::white, 3.0);
    } else {
      const double y = L.page(0, it->value).y();
      p.text(it->label, L.plot.right() - 4, y - 3, 1.0, 1.0, L.tick_fs,
             it->style.color.with_alpha(1.0), false, 0.0, colors::white, 3.0);
    }
  }
}

void draw_panel(const Painter& p, const PanelData& d, const PanelLayout& L) {
  cairo_t* cr = p.cr();
  if (!d.title.empty())
    p.text(d.title, L.plot.x + L.plot.w / 2, L.cell.y, 0.5, 0.0, p.fs(), colors::black, true);
  const RGBA axis_color = RGBA::hex(0x444444);
  if (d.axes && d.show_grid()) {
    cairo_new_path(cr);
    for (double v : L.xt.at) {
      const double x = L.page(v, 0).x();
      cairo_move_to(cr, x, L.plot.y), cairo_line_to(cr, x, L.plot.bottom());
    }
    for (double v : L.yt.at) {
      const double y = L.page(0, v).y();
      cairo_move_to(cr, L.plot.x, y), cairo_line_to(cr, L.plot.right(), y);
    }
    apply_line(cr, {RGBA::hex(0xE6E6E6), 0.8});
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_stroke(cr);
  }
  cairo_save(cr);
  if (d.clipped()) {
    cairo_rectangle(cr, L.plot.x, L.plot.y, L.plot.w, L.plot.h);
    cairo_clip(cr);
  }
  for (const Item& item : d.items) draw_item(p, L, item);
  draw_refline_labels(p, L, d);
  cairo_restore(cr);

  if (d.axes) {
    cairo_new_path(cr);
    const bool spines = !d.heatmap;
    if (spines) {
      // Left and bottom spines only: the open box reads as cleaner in print.
      cairo_move_to(cr, L.plot.x, L.plot.y);
      cairo_line_to(cr, L.plot.x, L.plot.bottom());
      cairo_line_to(cr, L.plot.right(), L.plot.bottom());
    }
    const double tick = spines ? 4.0 : 0.0;
    for (double v : L.xt.at) {
      const double x = L.page(v, 0).x();
      cairo_move_to(cr, x, L.plot.bottom()), cairo_line_to(cr, x, L.plot.bottom() + tick);
    }
    for (double v : L.yt.at) {
      const double y = L.page(0, v).y();
      cairo_move_to(cr, L.plot.x, y), cairo_line_to(cr, L.plot.x - tick, y);
    }
    apply_line(cr, {axis_color, 0.9});
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
    cairo_stroke(cr);
    double xlab_h = L.tick_fs * 1.1;
    for (std::size_t i = 0; i < L.xt.at.size(); ++i) {
      const double x = L.page(L.xt.at[i], 0).x();
      if (L.rotate_x) {
        p.text(L.xt.labels[i], x, L.plot.bottom() + tick + 4, 1.0, 0.5, L.tick_fs, axis_color,
               false, -std::numbers::pi / 2);
        xlab_h = std::max(xlab_h, p.width(L.xt.labels[i], L.tick_fs));
      } else {
        p.text(L.xt.labels[i], x, L.plot.bottom() + tick + 4, 0.5, 0.0, L.tick_fs, axis_color);
      }
    }
    double ylab_w = 0;
    for (std::size_t i = 0; i < L.yt.at.size(); ++i) {
      const double y = L.page(0, L.yt.at[i]).y();
      p.text(L.yt.labels[i], L.plot.x - tick - 4, y, 1.0, 0.5, L.tick_fs, axis_color);
      ylab_w = std::max(ylab_w, p.width(L.yt.labels[i], L.tick_fs));
    }
    if (!d.x.label.empty())
      p.text(d.x.label, L.plot.x + L.plot.w / 2, L.plot.bottom() + tick + 4 + xlab_h + 5, 0.5, 0.0,
             p.fs(), colors::black);
    if (!d.y.label.empty())
      p.text(d.y.label, L.plot.x - tick - 4 - ylab_w - 6, L.plot.y + L.plot.h / 2, 0.5, 1.0, p.fs(),
             colors::black, false, -std::numbers::pi / 2);
  }
  if (!L.legend.entries.empty()) L.legend.draw(p, L.legend_x, L.legend_y);
  if (L.cbar) draw_colorbar(p, *d.cbar, d.cbar_label, *L.cbar);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Figure
// ------------------------------------------------------------------------------------------
struct Figure::Impl {
  FigureOptions o;
  std::vector<std::unique_ptr<Panel>> panels;
  std::optional<ColorScale> cbar;
  std::string cbar_label;

  struct Layout {
    std::vector<Rect> cells;
    std::optional<Rect> cbar;
  };

  Layout layout(const Painter& p) const {
    Layout L;
    Rect c{o.margin, o.margin, o.width - 2 * o.margin, o.height - 2 * o.margin};
    if (!o.title.empty()) {
      const double th = o.font_size * 1.3 * 1.7;
      c.y += th, c.h -= th;
    }
    if (cbar) {
      const double w = ColorbarGeom::reserve(p, *cbar, cbar_label);
      c.w -= w;
      L.cbar =
          Rect{c.right() + ColorbarGeom::kGap, c.y + 0.15 * c.h, ColorbarGeom::kBar, 0.7 * c.h};
    }
    const double cw = (c.w - (o.cols - 1) * o.spacing) / o.cols;
    const double ch = (c.h - (o.rows - 1) * o.spacing) / o.rows;
    for (int r = 0; r < o.rows; ++r)
      for (int k = 0; k < o.cols; ++k)
        L.cells.push_back({c.x + k * (cw + o.spacing), c.y + r * (ch + o.spacing), cw, ch});
    return L;
  }

  void render(cairo_t* cr) const {
    Painter p(cr, o);
    set_color(cr, o.background);
    cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
    cairo_paint(cr);
    cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
    const Layout L = layout(p);
    if (!o.title.empty())
      p.text(o.title, o.width / 2.0, o.margin, 0.5, 0.0, o.font_size * 1.3, colors::black, true);
    for (std::size_t i = 0; i < panels.size(); ++i) {
      const PanelData& d = *panels[i]->d_;
      draw_panel(p, d, layout_panel(p, d, L.cells[i]));
    }
    if (L.cbar) draw_colorbar(p, *cbar, cbar_label, *L.cbar);
  }
};

Figure::Figure(FigureOptions options) : impl_(std::make_unique<Impl>()) {
  if (options.width <= 0 || options.height <= 0)
    throw InputError("viz: Figure: width and height must be positive");
  if (options.rows < 1 || options.cols < 1)
    throw InputError("viz: Figure: rows and cols must be at least 1");
  if (!(options.png_scale > 0) || !(options.font_size > 0))
    throw InputError("viz: Figure: png_scale and font_size must be positive");
  impl_->o = std::move(options);
  for (int i = 0; i < impl_->o.rows * impl_->o.cols; ++i)
    impl_->panels.push_back(std::unique_ptr<Panel>(new Panel()));
}
Figure::~Figure() = default;
Figure::Figure(Figure&&) noexcept = default;
Figure& Figure::operator=(Figure&&) noexcept = default;

const FigureOptions& Figure::options() const { return impl_->o; }

Panel& Figure::panel(int row, int col) {
  if (row < 0 || row >= impl_->o.rows || col < 0 || col >= impl_->o.cols)
    throw InputError("viz: Figure::panel: (" + std::to_string(row) + ", " + std::to_string(col) +
                     ") outside the " + std::to_string(impl_->o.rows) + " × " +
                     std::to_string(impl_->o.cols) + " grid");
  return *impl_->panels[static_cast<std::size_t>(row * impl_->o.cols + col)];
}
Panel& Figure::panel(int index) {
  if (index < 0 || index >= static_cast<int>(impl_->panels.size()))
    throw InputError("viz: Figure::panel: index " + std::to_string(index) + " outside the " +
                     std::to_string(impl_->panels.size()) + " panels");
  return *impl_->panels[static_cast<std::size_t>(index)];
}

void Figure::share_bounds() {
  Bounds all;
  for (const auto& pn : impl_->panels) all.add(pn->d_->content());
  if (!all.has_x() || !all.has_y()) return;
  const double pad = 0.04 * std::max(all.xmax - all.xmin, all.ymax - all.ymin);
  for (auto& pn : impl_->panels) {
    pn->d_->x.range = std::make_pair(all.xmin - pad, all.xmax + pad);
    pn->d_->y.range = std::make_pair(all.ymin - pad, all.ymax + pad);
  }
}

void Figure::colorbar(const ColorScale& scale, std::string label) {
  impl_->cbar = scale;
  impl_->cbar_label = std::move(label);
}

Vec2 Figure::world_to_page(int index, const Vec2& world) const {
  const_cast<Figure*>(this)->panel(index);  // range check
  CairoPtr<cairo_surface_t> s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
  CairoPtr<cairo_t> cr(cairo_create(s.get()));
  Painter p(cr.get(), impl_->o);
  const auto L = impl_->layout(p);
  const PanelData& d = *impl_->panels[static_cast<std::size_t>(index)]->d_;
  return layout_panel(p, d, L.cells[static_cast<std::size_t>(index)]).page(world.x(), world.y());
}

void Figure::save(const std::filesystem::path& path) const {
  namespace fs = std::filesystem;
  const std::string where = "cannot write figure '" + path.string() + "': ";
  const std::string ext = lower(path.extension().string());
  if (ext != ".png" && ext != ".svg")
    throw IOError(where + "unknown extension '" + ext + "' (use .png or .svg)");
  const fs::path parent = path.parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw IOError(where + "folder '" + parent.string() + "' does not exist");
  fs::path tmp = path;
  tmp += ".tmp";
  auto fail = [&](const std::string& why) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw IOError(where + why);
  };
  const FigureOptions& o = impl_->o;
  if (ext == ".png") {
    CairoPtr<cairo_surface_t> s(cairo_image_surface_create(
        CAIRO_FORMAT_ARGB32, static_cast<int>(std::lround(o.width * o.png_scale)),
        static_cast<int>(std::lround(o.height * o.png_scale))));
    if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
      fail(cairo_status_to_string(cairo_surface_status(s.get())));
    {
      CairoPtr<cairo_t> cr(cairo_create(s.get()));
      cairo_scale(cr.get(), o.png_scale, o.png_scale);
      impl_->render(cr.get());
    }
    const cairo_status_t st = cairo_surface_write_to_png(s.get(), tmp.c_str());
    if (st != CAIRO_STATUS_SUCCESS) fail(cairo_status_to_string(st));
  } else {
    CairoPtr<cairo_surface_t> s(cairo_svg_surface_create(tmp.c_str(), o.width, o.height));
    if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
      fail(cairo_status_to_string(cairo_surface_status(s.get())));
    cairo_svg_surface_set_document_unit(s.get(), CAIRO_SVG_UNIT_PX);
    {
      CairoPtr<cairo_t> cr(cairo_create(s.get()));
      impl_->render(cr.get());
    }
    cairo_surface_finish(s.get());
    if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
      fail(cairo_status_to_string(cairo_surface_status(s.get())));
  }
  fs::rename(tmp, path, ec);
  if (ec) fail("rename from .tmp failed: " + ec.message());
}

void Figure::save_png_and_svg(const std::filesystem::path& stem) const {
  std::filesystem::path png = stem, svg = stem;
  png += ".png";
  svg += ".svg";
  save(png);
  save(svg);
}

}  // namespace fdaqc::viz
