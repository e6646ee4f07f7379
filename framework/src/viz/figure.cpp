// The Figure: a grid of panels with an optional title and shared colour bars, saved as PNG, SVG
// or PDF (the panels' recorded items are replayed by figure_layout.cpp and figure_items.cpp).
#include "fdaqc/viz/figure.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>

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
  struct Bar {
    ColorScale scale;
    std::string label;
    Extend extend = Extend::Neither;
  };
  std::optional<Bar> cbar;      // one for the whole figure
  std::map<int, Bar> row_bars;  // one per grid row, in a column of their own

  struct Layout {
    std::vector<Rect> cells;
    std::optional<Rect> cbar;
    double bar_x = 0;  // left edge of the colour-bar column
  };

  Layout layout(const Painter& p) const {
    Layout L;
    Rect c{o.margin, o.margin, o.width - 2 * o.margin, o.height - 2 * o.margin};
    if (!o.title.empty()) {
      const double th = o.font_size * 1.3 * 1.7;
      c.y += th, c.h -= th;
    }
    // The colour-bar column is taken from the whole grid, so every panel keeps the same size.
    double column = 0;
    if (cbar) column = ColorbarGeom::reserve(p, cbar->scale, cbar->label);
    for (const auto& [row, bar] : row_bars)
      column = std::max(column, ColorbarGeom::reserve(p, bar.scale, bar.label));
    c.w -= column;
    L.bar_x = c.right() + ColorbarGeom::kGap;
    if (cbar) L.cbar = Rect{L.bar_x, c.y + 0.15 * c.h, ColorbarGeom::kBar, 0.7 * c.h};
    const double cw = (c.w - (o.cols - 1) * o.spacing) / o.cols;
    const double ch = (c.h - (o.rows - 1) * o.spacing) / o.rows;
    for (int r = 0; r < o.rows; ++r)
      for (int k = 0; k < o.cols; ++k)
        L.cells.push_back({c.x + k * (cw + o.spacing), c.y + r * (ch + o.spacing), cw, ch});
    return L;
  }

  void render(cairo_t* cr, std::vector<TextRecord>* texts = nullptr) const {
    Painter p(cr, o, texts);
    if (o.background.a > 0) {
      set_color(cr, o.background);
      cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
      cairo_paint(cr);
      cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
    }
    const Layout L = layout(p);
    if (!o.title.empty()) {
      // A title wider than the figure (long specimen ids on a narrow figure) shrinks to fit.
      double size = o.font_size * 1.3;
      const double room = o.width - 2 * o.margin;
      const double w = p.width(o.title, size, true);
      if (w > room) size *= room / w;
      p.text(o.title, o.width / 2.0, o.margin, 0.5, 0.0, size, colors::black, true);
    }
    // Row bars span the drawn plots of their row (the union of the plot boxes).
    std::map<int, std::pair<double, double>> row_span;
    for (std::size_t i = 0; i < panels.size(); ++i) {
      const PanelData& d = *panels[i]->d_;
      const PanelLayout pl = layout_panel(p, d, L.cells[i]);
      draw_panel(p, d, pl);
      const int row = static_cast<int>(i) / o.cols;
      auto [it, fresh] = row_span.try_emplace(row, pl.plot.y, pl.plot.bottom());
      if (!fresh)
        it->second = {std::min(it->second.first, pl.plot.y),
                      std::max(it->second.second, pl.plot.bottom())};
    }
    if (L.cbar) draw_colorbar(p, cbar->scale, cbar->label, *L.cbar, cbar->extend);
    for (const auto& [row, bar] : row_bars) {
      const Rect& cell = L.cells[static_cast<std::size_t>(row * o.cols)];
      auto [y0, y1] = row_span.at(row);
      const double h = std::max(y1 - y0, 0.6 * cell.h);
      const double mid = 0.5 * (y0 + y1);
      draw_colorbar(p, bar.scale, bar.label, Rect{L.bar_x, mid - h / 2, ColorbarGeom::kBar, h},
                    bar.extend);
    }
  }
};

Figure::Figure(FigureOptions options) : impl_(std::make_unique<Impl>()) {
  if (options.width <= 0 || options.height <= 0)
    throw InputError("viz: Figure: width and height must be positive");
  if (options.rows < 1 || options.cols < 1)
    throw InputError("viz: Figure: rows and cols must be at least 1");
  if (!std::isfinite(options.width) || !std::isfinite(options.height))
    throw InputError("viz: Figure: width and height must be finite");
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

void Figure::colorbar(const ColorScale& scale, std::string label, Extend extend) {
  impl_->cbar = Impl::Bar{scale, std::move(label), extend};
}

void Figure::row_colorbar(int row, const ColorScale& scale, std::string label, Extend extend) {
  if (row < 0 || row >= impl_->o.rows)
    throw InputError("viz: Figure::row_colorbar: row " + std::to_string(row) + " outside the " +
                     std::to_string(impl_->o.rows) + " rows");
  impl_->row_bars[row] = Impl::Bar{scale, std::move(label), extend};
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

namespace {

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

constexpr double kPtPerPx = 72.0 / 96.0;  // PDF points per figure px (CSS px of 1/96 inch)

}  // namespace

void Figure::save(const std::filesystem::path& path) const {
  namespace fs = std::filesystem;
  const std::string where = "cannot write figure '" + path.string() + "': ";
  const std::string ext = lower(path.extension().string());
  if (ext != ".png" && ext != ".svg" && ext != ".pdf")
    throw IOError(where + "unknown extension '" + ext + "' (use .png, .svg or .pdf)");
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
  auto check = [&](cairo_surface_t* s) {
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS)
      fail(cairo_status_to_string(cairo_surface_status(s)));
  };
  const FigureOptions& o = impl_->o;
  if (ext == ".png") {
    CairoPtr<cairo_surface_t> s(cairo_image_surface_create(
        CAIRO_FORMAT_ARGB32, static_cast<int>(std::lround(o.width * o.png_scale)),
        static_cast<int>(std::lround(o.height * o.png_scale))));
    check(s.get());
    {
      CairoPtr<cairo_t> cr(cairo_create(s.get()));
      cairo_scale(cr.get(), o.png_scale, o.png_scale);
      impl_->render(cr.get());
    }
    const cairo_status_t st = cairo_surface_write_to_png(s.get(), tmp.c_str());
    if (st != CAIRO_STATUS_SUCCESS) fail(cairo_status_to_string(st));
  } else if (ext == ".pdf") {
    // Same physical size as the SVG; cairo_show_text keeps labels as real text.
    CairoPtr<cairo_surface_t> s(
        cairo_pdf_surface_create(tmp.c_str(), o.width * kPtPerPx, o.height * kPtPerPx));
    check(s.get());
    cairo_pdf_surface_set_metadata(s.get(), CAIRO_PDF_METADATA_CREATOR, "fdaqc");
    if (!o.title.empty())
      cairo_pdf_surface_set_metadata(s.get(), CAIRO_PDF_METADATA_TITLE, o.title.c_str());
    {
      CairoPtr<cairo_t> cr(cairo_create(s.get()));
      cairo_scale(cr.get(), kPtPerPx, kPtPerPx);
      impl_->render(cr.get());
    }
    cairo_surface_finish(s.get());
    check(s.get());
  } else {
    // Cairo draws the geometry into memory; the labels it would outline are recorded and added
    // as <text> elements, so they stay editable.
    std::string svg;
    std::vector<TextRecord> texts;
    {
      CairoPtr<cairo_surface_t> s(
          cairo_svg_surface_create_for_stream(append_to_string, &svg, o.width, o.height));
      check(s.get());
      cairo_svg_surface_set_document_unit(s.get(), CAIRO_SVG_UNIT_PX);
      {
        CairoPtr<cairo_t> cr(cairo_create(s.get()));
        impl_->render(cr.get(), &texts);
      }
      cairo_surface_finish(s.get());
      check(s.get());
    }
    const std::string doc = add_svg_text(svg, texts, o.font_family);
    std::ofstream out(tmp, std::ios::binary);
    out.write(doc.data(), static_cast<std::streamsize>(doc.size()));
    out.close();
    if (!out) fail("write failed");
  }
  fs::rename(tmp, path, ec);
  if (ec) fail("rename from .tmp failed: " + ec.message());
}

void Figure::save_png_and_svg(const std::filesystem::path& stem) const {
  save_formats(stem, {"png", "svg"});
}

void Figure::save_formats(const std::filesystem::path& stem,
                          const std::vector<std::string>& formats) const {
  for (const std::string& f : formats)
    if (f != "png" && f != "svg" && f != "pdf")
      throw IOError("cannot write figure '" + stem.string() + "': unknown format '" + f +
                    "' (use png, svg or pdf)");
  for (const std::string& f : formats) {
    std::filesystem::path p = stem;
    p += "." + f;
    save(p);
  }
}

double PageSetup::px_per_unit(const std::string& unit) {
  if (unit == "px") return 1.0;
  if (unit == "in") return 96.0;
  if (unit == "mm") return 96.0 / 25.4;
  throw InputError("viz: PageSetup: unknown unit '" + unit + "' (use mm, in or px)");
}

FigureOptions PageSetup::apply(FigureOptions o) const {
  const double per = px_per_unit(unit);
  for (const double v : {width, height, dpi, font_size})
    if (!std::isfinite(v) || v < 0)
      throw InputError("viz: PageSetup: width, height, dpi and font_size must be finite and >= 0");
  if (!(dpi > 0)) throw InputError("viz: PageSetup: dpi must be positive");
  const double w = width * per, h = height * per;
  if (w > 0 && h > 0) {
    o.width = w, o.height = h;
  } else if (w > 0) {
    o.height *= w / o.width, o.width = w;  // keep the figure's own aspect ratio
  } else if (h > 0) {
    o.width *= h / o.height, o.height = h;
  }
  o.png_scale = dpi / 96.0;
  if (font_size > 0) o.font_size = font_size * 96.0 / 72.0;
  return o;
}

}  // namespace fdaqc::viz
