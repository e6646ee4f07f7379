// Panel layout (data range, room for colour bar, legend and axes, the plot box, the legend's
// corner) and drawing a laid-out panel with its grid and axes.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "figure_internal.h"

namespace fdaqc::viz::detail {

namespace {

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

// Data range: shapes get one margin on both axes (4 % of the larger extent) so the 1:1
// aspect is not distorted by the padding; charts pad each axis on its own.
void set_data_range(const PanelData& d, PanelLayout& L) {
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
}

// Takes the room of the colour bar and of an outside legend from the right of `r`.
void reserve_colorbar_and_legend(const Painter& p, const PanelData& d, PanelLayout& L, Rect& r) {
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
}

// Chooses the ticks and takes the room of tick labels and axis labels from `r`.
void reserve_axes(const Painter& p, const PanelData& d, PanelLayout& L, Rect& r) {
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

// The plot box in `r` (centred at 1:1 aspect for shapes) and the colour bar beside it.
void fit_plot(const PanelData& d, PanelLayout& L, Rect r) {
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
}

// Puts the legend in its corner (the best one if asked), or beside the plot.
void place_legend(const PanelData& d, PanelLayout& L) {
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

// Grid lines at the ticks, under everything else.
void draw_grid(const Painter& p, const PanelLayout& L) {
  cairo_t* cr = p.cr();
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

// The spines (left and bottom; none for a heatmap) and tick marks; returns the tick length.
double draw_axis_lines(const Painter& p, const PanelData& d, const PanelLayout& L,
                       const RGBA& axis_color) {
  cairo_t* cr = p.cr();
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
  return tick;
}

// Tick labels (x rotated if they would overlap) and axis labels.
void draw_axis_labels(const Painter& p, const PanelData& d, const PanelLayout& L,
                      const RGBA& axis_color, double tick) {
  double xlab_h = L.tick_fs * 1.1;
  for (std::size_t i = 0; i < L.xt.at.size(); ++i) {
    const double x = L.page(L.xt.at[i], 0).x();
    if (L.rotate_x) {
      p.text(L.xt.labels[i], x, L.plot.bottom() + tick + 4, 1.0, 0.5, L.tick_fs, axis_color, false,
             -std::numbers::pi / 2);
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

}  // namespace

PanelLayout layout_panel(const Painter& p, const PanelData& d, Rect cell) {
  PanelLayout L;
  L.cell = cell;
  L.tick_fs = p.tick_fs();
  Rect r = cell;
  if (!d.title.empty()) {
    r.y += p.fs() * 1.6;
    r.h -= p.fs() * 1.6;
  }
  set_data_range(d, L);
  reserve_colorbar_and_legend(p, d, L, r);
  if (d.axes) reserve_axes(p, d, L, r);
  fit_plot(d, L, r);
  if (!L.legend.entries.empty()) place_legend(d, L);
  return L;
}

void draw_panel(const Painter& p, const PanelData& d, const PanelLayout& L) {
  cairo_t* cr = p.cr();
  if (!d.title.empty()) {
    // A title longer than its cell shrinks to fit (narrow panels of a paper-sized figure), and
    // stays inside the cell while centred over the plot as far as it can.
    double size = p.fs();
    const double room = 0.98 * L.cell.w;
    double w = p.width(d.title, size, true);
    if (w > room) size *= room / w, w = room;
    const double x = std::clamp(L.plot.x + L.plot.w / 2, L.cell.x + w / 2, L.cell.right() - w / 2);
    p.text(d.title, x, L.cell.y, 0.5, 0.0, size, colors::black, true);
  }
  const RGBA axis_color = RGBA::hex(0x444444);
  if (d.axes && d.show_grid()) draw_grid(p, L);
  cairo_save(cr);
  if (d.clipped()) {
    cairo_rectangle(cr, L.plot.x, L.plot.y, L.plot.w, L.plot.h);
    cairo_clip(cr);
  }
  for (const Item& item : d.items) draw_item(p, L, item);
  draw_refline_labels(p, L, d);
  cairo_restore(cr);

  if (d.axes) {
    const double tick = draw_axis_lines(p, d, L, axis_color);
    draw_axis_labels(p, d, L, axis_color, tick);
  }
  if (!L.legend.entries.empty()) L.legend.draw(p, L.legend_x, L.legend_y);
  if (L.cbar) draw_colorbar(p, *d.cbar, d.cbar_label, *L.cbar, d.cbar_extend);
}

}  // namespace fdaqc::viz::detail
