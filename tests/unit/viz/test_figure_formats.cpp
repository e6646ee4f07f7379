// Figure formats and page set-up: every figure type as PNG (pixel size from mm and DPI), SVG
// (real <text> elements, no glyph outlines) and PDF (header, page size, text extractable when
// poppler's pdfinfo/pdftotext are installed); colour maps by name; extend triangles; equal panel
// geometry with a colour-bar column; the pipeline's correspondence, map and growth figures.
#include <cairo/cairo.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <regex>
#include <sstream>

#include "../../test_support.h"
#include "fdaqc/config/run_config.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/morph/morph.h"
#include "fdaqc/pipeline/figures.h"
#include "fdaqc/pipeline/morph_run.h"
#include "fdaqc/viz/color.h"
#include "fdaqc/viz/figure.h"

namespace viz = fdaqc::viz;
using fdaqc::Points2;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

struct PngSize {
  int w = 0, h = 0;
};
PngSize png_size(const std::filesystem::path& p) {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> s(
      cairo_image_surface_create_from_png(p.c_str()), cairo_surface_destroy);
  REQUIRE(cairo_surface_status(s.get()) == CAIRO_STATUS_SUCCESS);
  return {cairo_image_surface_get_width(s.get()), cairo_image_surface_get_height(s.get())};
}

// The value of attribute `name` (a number followed by "px") of the <svg> element.
double svg_px(const std::string& svg, const std::string& name) {
  const std::regex re(name + "=\"([0-9.]+)px\"");
  std::smatch m;
  REQUIRE(std::regex_search(svg, m, re));
  return std::stod(m[1]);
}

// Output of a shell command ("" if it fails).
std::string run(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, decltype(&pclose)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) return out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe.get())) out += buf;
  return out;
}

bool have(const char* tool) {
  return std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) == 0;
}

Points2 square(double x0, double y0, double s) {
  Points2 p(4, 2);
  p << x0, y0, x0 + s, y0, x0 + s, y0 + s, x0, y0 + s;
  return p;
}

Points2 ellipse(int n, double a, double b) {
  Points2 p(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    p(i, 0) = a * std::cos(t), p(i, 1) = b * std::sin(t);
  }
  return p;
}

// A figure with every figure type and labels in several places.
viz::Figure all_types(const viz::FigureOptions& o) {
  viz::Figure fig(o);
  fdaqc::TriMesh m;
  m.vertices = square(0, 0, 1);
  m.faces.resize(2, 3);
  m.faces << 0, 1, 2, 0, 2, 3;
  fig.panel(0, 0).set_title("outline").outline(square(0, 0, 1)).landmarks(square(0.2, 0.2, 0.6));
  fig.panel(0, 1).mesh(m, Eigen::Vector2d(0.1, 0.9), {}).colorbar({}, "|μ|", viz::Extend::Max);
  fig.panel(0, 2).segments(square(0, 0, 1), square(0.1, 0.1, 1));
  fig.panel(1, 0).set_axes(true).set_x_label("β").line(
      Eigen::VectorXd::LinSpaced(11, 0, 1), Eigen::VectorXd::LinSpaced(11, 0, 1), {}, "ARI");
  fig.panel(1, 0).vline(0.3, {.dash = {4, 3}}, "β* = 0.3");
  fig.panel(1, 1).set_axes(true);
  viz::scatter_by_category(fig.panel(1, 1), square(0, 0, 1), {0, 0, 1, 1}, {0, 1, 0, 1});
  fig.panel(1, 2).heatmap(Eigen::Matrix2d::Identity(), {}, {"a", "b"}, {"a", "b"});
  return fig;
}

}  // namespace

TEST_CASE("figures: a 180 mm page at 300 DPI in PNG, SVG (real text) and PDF", "[viz][figures]") {
  fdaqc::test::TempDir dir("viz-formats");
  const viz::PageSetup page{.width = 180, .height = 120, .unit = "mm", .dpi = 300, .font_size = 8};
  const viz::FigureOptions o = page.apply({.rows = 2, .cols = 3, .title = "all types & <more>"});
  CHECK(o.width == Approx(180 / 25.4 * 96));
  CHECK(o.height == Approx(120 / 25.4 * 96));
  CHECK(o.png_scale == Approx(300.0 / 96));
  CHECK(o.font_size == Approx(8.0 * 96 / 72));
  const viz::Figure fig = all_types(o);
  fig.save_formats(dir.path() / "all", {"png", "svg", "pdf"});

  // PNG: 180 mm at 300 DPI = 2126 px, 120 mm = 1417 px.
  const PngSize png = png_size(dir.path() / "all.png");
  CHECK(png.w == 2126);
  CHECK(png.h == 1417);

  // SVG: CSS px of 1/96 inch, labels as <text> (XML-escaped), no glyph outlines.
  const std::string svg = slurp(dir.path() / "all.svg");
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg_px(svg, "width") == Approx(o.width).margin(0.01));
  CHECK(svg_px(svg, "height") == Approx(o.height).margin(0.01));
  CHECK(svg.find("glyph") == std::string::npos);
  CHECK(count(svg, "<text") >= 20);  // title, panel title, ticks, labels, legend, numbers
  CHECK(svg.find(">all types &amp; &lt;more&gt;</text>") != std::string::npos);
  CHECK(svg.find(">β* = 0.3</text>") != std::string::npos);
  CHECK(svg.find(">|μ|</text>") != std::string::npos);
  CHECK(svg.find("rotate(-90)") != std::string::npos);             // the colour bar's label
  CHECK(svg.find("paint-order=\"stroke\"") != std::string::npos);  // landmark number halo
  CHECK(svg.rfind("</svg>") > svg.rfind("</text>"));

  // PDF: header, trailer and a 510.24 × 340.16 pt page (180 × 120 mm).
  const std::string pdf = slurp(dir.path() / "all.pdf");
  CHECK(pdf.rfind("%PDF-", 0) == 0);
  CHECK(pdf.find("%%EOF") != std::string::npos);
  const std::regex box(R"(/MediaBox \[\s*0 0 ([0-9.]+) ([0-9.]+)\s*\])");
  std::smatch m;
  REQUIRE(std::regex_search(pdf, m, box));
  CHECK(std::stod(m[1]) == Approx(180 / 25.4 * 72).margin(0.01));
  CHECK(std::stod(m[2]) == Approx(120 / 25.4 * 72).margin(0.01));
  if (have("pdfinfo") && have("pdftotext")) {
    const std::string info = run("pdfinfo '" + (dir.path() / "all.pdf").string() + "'");
    CHECK(std::regex_search(info, std::regex(R"(Pages:\s+1\n)")));
    CHECK(std::regex_search(info, std::regex(R"(Title:\s+all types & <more>\n)")));
    CHECK(std::regex_search(info, std::regex(R"(Page size:\s+510.2\d* x 340.1\d* pts)")));
    const std::string text = run("pdftotext '" + (dir.path() / "all.pdf").string() + "' -");
    CHECK(text.find("all types & <more>") != std::string::npos);  // real text, not paths
    CHECK(text.find("ARI") != std::string::npos);
  } else {
    WARN("pdfinfo/pdftotext (poppler-utils) not installed: PDF text not checked");
  }
}

TEST_CASE("figures: page set-up keeps the aspect ratio and rejects bad values", "[viz][figures]") {
  const viz::FigureOptions base{.width = 1500, .height = 560};
  const viz::FigureOptions w = viz::PageSetup{.width = 7.0, .unit = "in"}.apply(base);
  CHECK(w.width == Approx(672));
  CHECK(w.height == Approx(672 * 560.0 / 1500));
  CHECK(w.png_scale == Approx(1.0));
  CHECK(w.font_size == base.font_size);
  const viz::FigureOptions h = viz::PageSetup{.height = 280, .unit = "px", .dpi = 192}.apply(base);
  CHECK(h.width == Approx(750));
  CHECK(h.png_scale == Approx(2.0));
  const viz::FigureOptions same = viz::PageSetup{}.apply(base);
  CHECK(same.width == 1500);
  CHECK(same.height == 560);
  CHECK_THROWS_WITH(viz::PageSetup{.unit = "cm"}.apply(base), Catch::Contains("'cm'"));
  CHECK_THROWS_AS(viz::PageSetup{.dpi = 0}.apply(base), fdaqc::InputError);
  CHECK_THROWS_AS(viz::PageSetup{.width = -1}.apply(base), fdaqc::InputError);
  CHECK_THROWS_AS(viz::PageSetup{.font_size = std::nan("")}.apply(base), fdaqc::InputError);
  viz::Figure fig(base);
  fdaqc::test::TempDir dir("viz-formats");
  CHECK_THROWS_WITH(fig.save_formats(dir.path() / "x", {"png", "eps"}), Catch::Contains("'eps'"));
  CHECK(std::filesystem::is_empty(dir.path()));  // nothing written before the check
}

TEST_CASE("figures: colour maps by name match matplotlib's tables", "[viz][figures]") {
  for (const std::string& name : viz::colormap_names())
    CHECK(viz::colormap_name(viz::colormap_by_name(name)) == name);
  CHECK_THROWS_WITH(viz::colormap_by_name("jet"),
                    Catch::Contains("'jet'") && Catch::Contains("viridis"));
  // Ends and middle (entry 128 = t 128/255) of matplotlib's _magma_data and _cividis_data.
  const auto near = [](const viz::RGBA& c, double r, double g, double b) {
    return std::abs(c.r - r) < 1e-6 && std::abs(c.g - g) < 1e-6 && std::abs(c.b - b) < 1e-6;
  };
  CHECK(near(viz::colormap(viz::Colormap::Magma, 0.0), 0.001462, 0.000466, 0.013866));
  CHECK(near(viz::colormap(viz::Colormap::Magma, 128 / 255.0), 0.716387, 0.214982, 0.47529));
  CHECK(near(viz::colormap(viz::Colormap::Magma, 1.0), 0.987053, 0.991438, 0.749504));
  CHECK(near(viz::colormap(viz::Colormap::Cividis, 0.0), 0.0, 0.135112, 0.304751));
  CHECK(near(viz::colormap(viz::Colormap::Cividis, 1.0), 0.995737, 0.909344, 0.217772));
  // Perceptually uniform maps have monotone luminance.
  for (const viz::Colormap map :
       {viz::Colormap::Viridis, viz::Colormap::Magma, viz::Colormap::Cividis}) {
    double last = -1;
    for (int k = 0; k <= 64; ++k) {
      const double y = viz::relative_luminance(viz::colormap(map, k / 64.0));
      CHECK(y > last);
      last = y;
    }
  }
  const std::vector<double> v = {-2.0, 0.5, 3.0};
  CHECK(viz::extend_for(v, -3, 4) == viz::Extend::Neither);
  CHECK(viz::extend_for(v, -1, 4) == viz::Extend::Min);
  CHECK(viz::extend_for(v, -3, 1) == viz::Extend::Max);
  CHECK(viz::extend_for(v, 0, 1) == viz::Extend::Both);
}

TEST_CASE("figures: extend triangles are drawn in the end colours", "[viz][figures]") {
  fdaqc::test::TempDir dir("viz-formats");
  // Pixels of exactly the top end colour of viridis (yellow): the gradient has few, a solid
  // extend triangle (14 px wide, ~15 px tall) adds about a hundred.
  auto end_pixels = [&](viz::Extend extend) {
    viz::Figure fig({.width = 200, .height = 300});
    fig.colorbar({viz::Colormap::Viridis, 0, 1}, "", extend);
    const auto path = dir.path() / "bar.png";
    fig.save(path);
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> s(
        cairo_image_surface_create_from_png(path.c_str()), cairo_surface_destroy);
    const viz::RGBA top = viz::colormap(viz::Colormap::Viridis, 1.0);
    int n = 0;
    for (int y = 0; y < cairo_image_surface_get_height(s.get()); ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(
          cairo_image_surface_get_data(s.get()) + y * cairo_image_surface_get_stride(s.get()));
      for (int x = 0; x < cairo_image_surface_get_width(s.get()); ++x) {
        const std::uint32_t v = row[x];
        if (std::abs(static_cast<int>((v >> 16) & 0xFF) - std::lround(255 * top.r)) <= 1 &&
            std::abs(static_cast<int>((v >> 8) & 0xFF) - std::lround(255 * top.g)) <= 1 &&
            std::abs(static_cast<int>(v & 0xFF) - std::lround(255 * top.b)) <= 1)
          ++n;
      }
    }
    return n;
  };
  const int plain = end_pixels(viz::Extend::Neither);
  const int min_only = end_pixels(viz::Extend::Min);
  const int max_only = end_pixels(viz::Extend::Max);
  CHECK(max_only > plain + 60);
  CHECK(std::abs(min_only - plain) < 30);  // a Min triangle is dark purple, not yellow
}

TEST_CASE("figures: row colour bars keep every panel the same size", "[viz][figures]") {
  auto scale_of = [](bool row_bars, int index) {
    viz::Figure fig({.width = 900, .height = 500, .rows = 2, .cols = 3});
    for (int k = 0; k < 6; ++k) fig.panel(k).outline(square(0, 0, 1));
    if (row_bars) {
      fig.row_colorbar(0, {}, "Δ_A", viz::Extend::Both);
      fig.row_colorbar(1, {}, "Δ_p");
    } else {
      fig.panel(2).colorbar({}, "Δ_A");
      fig.panel(5).colorbar({}, "Δ_p");
    }
    return (fig.world_to_page(index, {1, 0}) - fig.world_to_page(index, {0, 0})).norm();
  };
  // A panel's own colour bar shrinks that panel; a bar column leaves all panels equal.
  CHECK(scale_of(false, 2) < 0.95 * scale_of(false, 0));
  for (int k = 1; k < 6; ++k) CHECK(scale_of(true, k) == Approx(scale_of(true, 0)));
  viz::Figure fig({.rows = 2});
  CHECK_THROWS_AS(fig.row_colorbar(2, {}), fdaqc::InputError);
}

TEST_CASE("figures: correspondence, map and growth figures in every format", "[viz][figures]") {
  fdaqc::test::TempDir dir("viz-formats");
  fdaqc::ClosedCurve a, b;
  a.points = ellipse(64, 3.0, 1.0);  // elongated: the target is stacked below the source
  b.points = ellipse(64, 2.5, 1.0);
  const fdaqc::SrvfCurve sa = fdaqc::prepare_srvf_curve(a, 64);
  const fdaqc::SrvfCurve sb = fdaqc::prepare_srvf_curve(b, 64);
  fdaqc::RegistrationResult reg;
  reg.n_samples = 64;
  reg.gamma = Eigen::VectorXd::LinSpaced(65, 0, 1);
  reg.rotation = -1e-9;  // prints as 0.0°, never -0.0°
  reg.distance = 0.123456;
  fdaqc::FiguresConfig cfg;
  cfg.formats = {"png", "svg", "pdf"};
  cfg.width = 120;
  cfg.correspondence_lines = 16;
  Points2 la(2, 2), lb(2, 2);
  la << 3.0, 0.0, -3.0, 0.0;
  lb << 2.5, 0.0, -2.5, 0.0;
  fdaqc::write_correspondence_figure(sa, sb, reg, "a → b", dir.path() / "corr", cfg, la, lb);
  const std::string svg = slurp(dir.path() / "corr.svg");
  CHECK(svg.find("rotation 0.0°") != std::string::npos);
  CHECK(svg.find("-0.0") == std::string::npos);
  CHECK(svg.find("d_FDA = 0.1235 rad") != std::string::npos);
  CHECK(svg.find("16 of 64 lines") != std::string::npos);
  CHECK(svg.find(">landmark pair</text>") != std::string::npos);
  CHECK(count(svg, ">1</text>") == 2);  // landmark 1 numbered on both shapes
  CHECK(png_size(dir.path() / "corr.png").w == std::lround(120 / 25.4 * 96));
  CHECK(slurp(dir.path() / "corr.pdf").rfind("%PDF-", 0) == 0);

  // A two-triangle mesh: the map figure and a one-step morph with Δ_A beyond a fixed range.
  fdaqc::TriMesh mesh;
  mesh.vertices = square(0, 0, 1);
  mesh.faces.resize(2, 3);
  mesh.faces << 0, 1, 2, 0, 2, 3;
  mesh.boundary_loop = {0, 1, 2, 3};
  fdaqc::MapResult map;
  map.mapped = square(0, 0, 1.2);
  map.mu = Eigen::VectorXcd::Constant(2, std::complex<double>(0.1, 0.05));
  map.mean_abs_mu = map.max_abs_mu = std::abs(map.mu(0));
  fdaqc::ClosedCurve target;
  target.points = square(0, 0, 1.2);
  fdaqc::write_map_figure(mesh, map, target, Points2(0, 2), Points2(0, 2), "map",
                          dir.path() / "map", cfg);
  const std::string map_svg = slurp(dir.path() / "map.svg");
  CHECK(map_svg.find(">|μ|</text>") != std::string::npos);
  CHECK(map_svg.find(">|μ|: mean 0.112, max 0.112, 0 flipped</text>") != std::string::npos);

  fdaqc::MorphResult morph;
  for (int k = 0; k < 2; ++k) {
    fdaqc::MorphFrame f;
    f.tau = k;
    f.vertices = square(0, 0, 1.0 + 0.2 * k);
    f.boundary = f.vertices;
    f.mu = Eigen::VectorXcd::Zero(2);
    morph.frames.push_back(f);
  }
  fdaqc::MorphTransition t;
  t.area_change = Eigen::Vector2d(1.44, 1.44);
  t.rotation_change = Eigen::Vector2d(0.0, 0.01);
  t.outline_area_ratio = 1.44;
  t.mean_abs_rotation = 0.005;
  morph.transitions.push_back(t);
  cfg.area_range = 0.25;  // Δ_A 1.44 exceeds 1 ± 0.25: an extend triangle, clamped colour
  fdaqc::write_growth_maps_figure(mesh, morph, "growth", dir.path() / "growth", 8, cfg);
  const std::string g = slurp(dir.path() / "growth.svg");
  CHECK(g.find(">τ 0 → 1: area ×1.440</text>") != std::string::npos);
  CHECK(g.find(">Δ_A = det J (area change)</text>") != std::string::npos);
  CHECK(g.find(">Δ_p (rad, orientation change)</text>") != std::string::npos);
  CHECK(g.find("dA") == std::string::npos);  // no ASCII stand-ins for Δ_A, Δ_p
  CHECK(g.find("dp ") == std::string::npos);
  CHECK(slurp(dir.path() / "growth.pdf").rfind("%PDF-", 0) == 0);
}

TEST_CASE("figures: the figures config section is read strictly", "[viz][figures][config]") {
  const fdaqc::LoadedConfig ok = fdaqc::parse_run_config(
      "figures: {width: 180, unit: mm, dpi: 300, font_size: 8, formats: [png, pdf],\n"
      "          colormap: magma, area_range: 0.5}\n",
      "fig.yaml", ".", {});
  const fdaqc::FiguresConfig& f = ok.config.figures;
  CHECK(f.width == 180);
  CHECK(f.dpi == 300);
  CHECK(f.formats == std::vector<std::string>{"png", "pdf"});
  CHECK(f.colormap == "magma");
  CHECK(f.area_range == 0.5);
  CHECK(f.correspondence_lines == 40);  // default kept
  CHECK_THROWS_WITH(fdaqc::parse_run_config("figures: {formats: [eps]}\n", "fig.yaml", ".", {}),
                    Catch::Contains("fig.yaml") && Catch::Contains("'eps'"));
  CHECK_THROWS_WITH(fdaqc::parse_run_config("figures: {formats: []}\n", "fig.yaml", ".", {}),
                    Catch::Contains("figures.formats"));
  CHECK_THROWS_WITH(fdaqc::parse_run_config("figures:\n  unit: cm\n", "fig.yaml", ".", {}),
                    Catch::Contains("fig.yaml:2") && Catch::Contains("'cm'"));
  CHECK_THROWS_AS(fdaqc::parse_run_config("figures: {dpi: 5}\n", "fig.yaml", ".", {}),
                  fdaqc::ConfigError);
  // Every colour map the config offers is one viz knows.
  for (const char* name : {"viridis", "magma", "cividis", "greys", "RdBu_r"})
    CHECK_NOTHROW(viz::colormap_by_name(name));
}
