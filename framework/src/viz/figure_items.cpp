// Replaying a panel's recorded items on the page: one drawing function per item kind.
#include <algorithm>
#include <cmath>
#include <variant>

#include "figure_internal.h"

namespace fdaqc::viz::detail {

namespace {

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

void draw_one(const Painter& p, const PanelLayout& L, const PathItem& it) {
  cairo_t* cr = p.cr();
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
}

void draw_one(const Painter& p, const PanelLayout& L, const PointsItem& it) {
  cairo_t* cr = p.cr();
  for (Eigen::Index i = 0; i < it.pts.rows(); ++i) {
    const Vec2 q = L.page(it.pts(i, 0), it.pts(i, 1));
    draw_marker(cr, it.style, q.x(), q.y());
  }
}

// Centres for texts of size w[i] × h[i] px wanted at want[i]: the candidate nearest to the
// wanted spot (shifts by quarters of the text's width and whole heights, up to a width and six
// heights away) whose box, 2 px apart, meets no box placed before it and lies in `plot`; the
// wanted spot moved into `plot` if none does.
std::vector<Vec2> place_without_overlap(const std::vector<Vec2>& want, const std::vector<double>& w,
                                        const std::vector<double>& h, const Rect& plot) {
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> placed;
  std::vector<Vec2> out;
  auto box_at = [&](const Vec2& c, size_t i) {
    return Box{c.x() - 0.5 * w[i] - 1.0, c.y() - 0.5 * h[i] - 1.0, c.x() + 0.5 * w[i] + 1.0,
               c.y() + 0.5 * h[i] + 1.0};
  };
  auto inside = [&](const Box& b) {
    return b.x0 >= plot.x && b.x1 <= plot.x + plot.w && b.y0 >= plot.y && b.y1 <= plot.y + plot.h;
  };
  auto clamp_into = [&](Vec2 c, size_t i) {
    const double hw = 0.5 * w[i] + 1.0, hh = 0.5 * h[i] + 1.0;
    if (plot.w > 2 * hw) c.x() = std::clamp(c.x(), plot.x + hw, plot.x + plot.w - hw);
    if (plot.h > 2 * hh) c.y() = std::clamp(c.y(), plot.y + hh, plot.y + plot.h - hh);
    return c;
  };
  for (size_t i = 0; i < want.size(); ++i) {
    std::vector<Vec2> shifts;
    for (int kx = -4; kx <= 4; ++kx)
      for (int ky = -6; ky <= 6; ++ky) shifts.emplace_back(0.25 * kx * w[i], ky * h[i]);
    std::stable_sort(shifts.begin(), shifts.end(), [](const Vec2& a, const Vec2& b) {
      return a.squaredNorm() < b.squaredNorm();
    });
    const Vec2 base = clamp_into(want[i], i);
    Vec2 chosen = base;
    for (const Vec2& d : shifts) {
      const Vec2 c = base + d;
      const Box b = box_at(c, i);
      if (!inside(b)) continue;
      bool free = true;
      for (const Box& o : placed)
        free = free && (b.x1 <= o.x0 || o.x1 <= b.x0 || b.y1 <= o.y0 || o.y1 <= b.y0);
      if (free) {
        chosen = c;
        break;
      }
    }
    placed.push_back(box_at(chosen, i));
    out.push_back(chosen);
  }
  return out;
}

void draw_one(const Painter& p, const PanelLayout& L, const LabelsItem& it) {
  const double size = it.style.font_size > 0 ? it.style.font_size : p.tick_fs();
  const auto n = static_cast<size_t>(it.anchors.rows());
  std::vector<Vec2> anchor(n), want(n);
  std::vector<double> w(n), h(n, 1.2 * size);
  Vec2 c = Vec2::Zero();
  for (size_t i = 0; i < n; ++i) {
    anchor[i] = L.page(it.anchors(static_cast<Eigen::Index>(i), 0),
                       it.anchors(static_cast<Eigen::Index>(i), 1));
    c += anchor[i];
    w[i] = p.width(it.texts[i], size, it.style.bold);
  }
  if (n > 0) c /= static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) {
    want[i] = anchor[i];
    if (it.avoid_overlap) {
      want[i] -= Vec2(0.0, 0.5 * h[i] + 6.0);  // just above the anchor
    } else if (it.radial) {
      Vec2 dir = anchor[i] - c;
      // Near the centroid (or a single label): up and to the right, as by hand.
      dir = dir.norm() > 1e-6 ? dir.normalized() : Vec2(0.7071, -0.7071);
      const double th = 0.72 * size;
      const double reach =
          it.clearance + 1.5 + 0.5 * (std::abs(dir.x()) * w[i] + std::abs(dir.y()) * th);
      want[i] = anchor[i] + reach * dir;
    }
  }
  // Group names and radial labels (landmark numbers, specimen ids) are kept apart: two
  // neighbouring landmarks' numbers would otherwise read as one ("1" and "2" as "12"). A label
  // moved away from its spot gets a thin leader from its box to its anchor.
  const bool spread = it.avoid_overlap || it.radial;
  const std::vector<Vec2> at = spread ? place_without_overlap(want, w, h, L.plot) : want;
  if (spread) {
    cairo_t* cr = p.cr();
    for (size_t i = 0; i < n; ++i) {
      if ((at[i] - want[i]).norm() <= 0.75 * h[i]) continue;
      const Vec2& a = anchor[i];
      const Vec2 edge(std::clamp(a.x(), at[i].x() - 0.5 * w[i], at[i].x() + 0.5 * w[i]),
                      std::clamp(a.y(), at[i].y() - 0.5 * h[i], at[i].y() + 0.5 * h[i]));
      cairo_new_path(cr);
      cairo_move_to(cr, edge.x(), edge.y());
      cairo_line_to(cr, a.x(), a.y());
      apply_line(cr, LineStyle{.color = it.style.color.with_alpha(0.6), .width = 0.7});
      cairo_stroke(cr);
    }
  }
  for (size_t i = 0; i < n; ++i)
    p.text(it.texts[i], at[i].x(), at[i].y(), 0.5, 0.5, size, it.style.color, it.style.bold, 0.0,
           it.style.halo, it.style.halo_width);
}

void draw_one(const Painter& p, const PanelLayout& L, const SegmentsItem& it) {
  cairo_t* cr = p.cr();
  cairo_new_path(cr);
  for (Eigen::Index i = 0; i < it.from.rows(); ++i) {
    const Vec2 a = L.page(it.from(i, 0), it.from(i, 1));
    const Vec2 b = L.page(it.to(i, 0), it.to(i, 1));
    cairo_move_to(cr, a.x(), a.y());
    cairo_line_to(cr, b.x(), b.y());
  }
  apply_line(cr, it.style);
  cairo_stroke(cr);
}

void draw_one(const Painter& p, const PanelLayout& L, const MeshItem& it) {
  cairo_t* cr = p.cr();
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
}

void draw_one(const Painter& p, const PanelLayout& L, const ImageItem& it) {
  cairo_t* cr = p.cr();
  CairoPtr<cairo_surface_t> img(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, it.w, it.h));
  cairo_surface_flush(img.get());
  unsigned char* data = cairo_image_surface_get_data(img.get());
  const int stride = cairo_image_surface_get_stride(img.get());
  for (int y = 0; y < it.h; ++y)
    std::copy_n(it.argb.data() + static_cast<std::size_t>(y) * it.w, it.w,
                reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride));
  cairo_surface_mark_dirty(img.get());
  // Surface coordinate u covers pixel column floor(u), whose centre is at u = x + 0.5:
  // page = S·(A·(u - 0.5, v - 0.5) + t) + T with S = diag(sx, -sy).
  const PixelToWorld& m = it.map;
  const Vec2 o = L.page(0, 0);
  const double wx = m.x0 - 0.5 * (m.xx + m.xy), wy = m.y0 - 0.5 * (m.yx + m.yy);
  cairo_matrix_t mat;
  cairo_matrix_init(&mat, L.sx * m.xx, -L.sy * m.yx, L.sx * m.xy, -L.sy * m.yy, o.x() + L.sx * wx,
                    o.y() - L.sy * wy);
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
}

void draw_one(const Painter& p, const PanelLayout& L, const RefLineItem& it) {
  cairo_t* cr = p.cr();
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

}  // namespace

void draw_item(const Painter& p, const PanelLayout& L, const Item& item) {
  std::visit([&](const auto& it) { draw_one(p, L, it); }, item);
}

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

}  // namespace fdaqc::viz::detail
