// The Figure: a grid of panels with an optional title and shared colour bar, saved as PNG or SVG
// (the panels' recorded items are replayed by figure_layout.cpp and figure_items.cpp).
#include "fdaqc/viz/figure.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <cctype>
#include <cmath>

#include "fdaqc/core/errors.h"
#include "figure_internal.h"

namespace fdaqc::viz {

using namespace detail;

namespace {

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
