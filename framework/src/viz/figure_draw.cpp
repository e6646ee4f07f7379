// Cairo drawing helpers of the figure renderer: line styles, markers, ticks, colour bars and
// legend boxes.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "figure_internal.h"

namespace fdaqc::viz::detail {

void set_color(cairo_t* cr, const RGBA& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void apply_line(cairo_t* cr, const LineStyle& s) {
  set_color(cr, s.color);
  cairo_set_line_width(cr, s.width);
  cairo_set_dash(cr, s.dash.empty() ? nullptr : s.dash.data(), static_cast<int>(s.dash.size()),
                 0.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
}

namespace {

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

}  // namespace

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

void draw_colorbar(const Painter& p, const ColorScale& s, const std::string& label, Rect bar,
                   Extend extend) {
  cairo_t* cr = p.cr();
  const double span = s.vmax - s.vmin;
  if (!(span > 0)) return;
  // Extend triangles (as matplotlib's extend=): the end colour continues beyond the range.
  const bool ext_lo = extend == Extend::Min || extend == Extend::Both;
  const bool ext_hi = extend == Extend::Max || extend == Extend::Both;
  const double tri = std::min(bar.w * 1.1, 0.15 * bar.h);
  const Rect full = bar;
  if (ext_hi) bar.y += tri, bar.h -= tri;
  if (ext_lo) bar.h -= tri;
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
  // Outline of bar plus triangles as one path.
  cairo_new_path(cr);
  cairo_move_to(cr, bar.x, bar.y);
  if (ext_hi) cairo_line_to(cr, bar.x + bar.w / 2, full.y);
  cairo_line_to(cr, bar.right(), bar.y);
  cairo_line_to(cr, bar.right(), bar.bottom());
  if (ext_lo) cairo_line_to(cr, bar.x + bar.w / 2, full.bottom());
  cairo_line_to(cr, bar.x, bar.bottom());
  cairo_close_path(cr);
  auto triangle = [&](double base_y, double tip_y, const RGBA& c) {
    cairo_move_to(cr, bar.x, base_y);
    cairo_line_to(cr, bar.right(), base_y);
    cairo_line_to(cr, bar.x + bar.w / 2, tip_y);
    cairo_close_path(cr);
    set_color(cr, c);
    cairo_fill(cr);
  };
  {
    cairo_path_t* outline = cairo_copy_path(cr);
    cairo_new_path(cr);
    if (ext_hi) triangle(bar.y, full.y, colormap(s.map, 1.0));
    if (ext_lo) triangle(bar.bottom(), full.bottom(), colormap(s.map, 0.0));
    cairo_append_path(cr, outline);
    cairo_path_destroy(outline);
  }
  apply_line(cr, {colors::dark_grey, 0.8});
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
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
  if (!label.empty()) {
    // Rotated a quarter turn counter-clockwise (reads bottom to top), its top facing the ticks;
    // a label longer than the bar shrinks to the bar's length (short bars of small figures).
    const double w = p.width(label, p.fs());
    const double size = w > full.h ? p.fs() * std::max(0.6, full.h / w) : p.fs();
    p.text(label, bar.right() + ColorbarGeom::kTick + 3 + label_w + 6, full.y + full.h / 2, 0.5,
           0.0, size, colors::black, false, -std::numbers::pi / 2);
  }
}

void Legend::measure(const Painter& p) {
  row = p.tick_fs() * 1.55;
  double lw = 0;
  for (const auto& e : entries)
    lw = std::max(lw, p.width(e.label, p.tick_fs(), e.header) + (e.header ? 0 : kSwatch + 6));
  w = lw + 2 * kPad;
  h = entries.size() * row + 2 * kPad;
}

void Legend::draw(const Painter& p, double x, double y) const {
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

}  // namespace fdaqc::viz::detail
