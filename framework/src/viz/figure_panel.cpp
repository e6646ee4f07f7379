// Panel: recording. Every Panel call checks its input and records an item (or a setting);
// nothing is drawn until the Figure is saved.
#include <algorithm>
#include <cmath>
#include <variant>

#include "fdaqc/core/errors.h"
#include "fdaqc/viz/figure.h"
#include "figure_internal.h"

namespace fdaqc::viz {

namespace detail {

std::uint32_t pack(const RGBA& c, double alpha) {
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

}  // namespace detail

using namespace detail;

Bounds PanelData::content() const {
  Bounds b;
  for (const Item& it : items) b.add(item_bounds(it));
  return b;
}

std::vector<LegendEntry> PanelData::legend_entries() const {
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
Panel& Panel::colorbar(const ColorScale& scale, std::string label, Extend extend) {
  d_->cbar = scale;
  d_->cbar_extend = extend;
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
Panel& Panel::name_labels(const Points2& anchors, const std::vector<std::string>& texts,
                          const LabelStyle& style) {
  if (static_cast<std::size_t>(anchors.rows()) != texts.size())
    throw InputError("viz: name_labels: " + std::to_string(texts.size()) + " texts for " +
                     std::to_string(anchors.rows()) + " anchors");
  require_finite(anchors, "name_labels");
  LabelsItem item{anchors, texts, style, 0.0, false};
  item.avoid_overlap = true;
  d_->items.emplace_back(std::move(item));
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

}  // namespace fdaqc::viz
