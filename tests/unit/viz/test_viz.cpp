// Figures: files are valid PNG/SVG of the requested size, world coordinates land where they
// should (y up), colour maps and ticks are right, writes are atomic and errors name the file.
#include <cairo/cairo.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "../../test_support.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/viz/color.h"
#include "fdaqc/viz/figure.h"
#include "fdaqc/viz/ticks.h"

namespace viz = fdaqc::viz;
using fdaqc::Points2;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Png {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> s{nullptr,
                                                                       cairo_surface_destroy};
  int width() const { return cairo_image_surface_get_width(s.get()); }
  int height() const { return cairo_image_surface_get_height(s.get()); }
  /// Un-premultiplied (r, g, b) of pixel (x, y) in 0..255.
  std::array<int, 3> rgb(int x, int y) const {
    const auto* row = cairo_image_surface_get_data(s.get()) +
                      static_cast<std::size_t>(y) * cairo_image_surface_get_stride(s.get());
    const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(row)[x];
    return {static_cast<int>((v >> 16) & 0xFF), static_cast<int>((v >> 8) & 0xFF),
            static_cast<int>(v & 0xFF)};
  }
};

Png read_png(const std::filesystem::path& p) {
  Png png;
  png.s.reset(cairo_image_surface_create_from_png(p.c_str()));
  REQUIRE(cairo_surface_status(png.s.get()) == CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(png.s.get());
  return png;
}

Points2 square(double x0, double y0, double s) {
  Points2 p(4, 2);
  p << x0, y0, x0 + s, y0, x0 + s, y0 + s, x0, y0 + s;
  return p;
}

bool no_tmp_left(const std::filesystem::path& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".tmp") return false;
  return true;
}

}  // namespace

TEST_CASE("viz: PNG has the signature and the requested size", "[viz]") {
  fdaqc::test::TempDir dir("viz");
  viz::Figure fig({.width = 321, .height = 123});
  fig.panel().outline(square(0, 0, 1));
  const auto path = dir.path() / "f.png";
  fig.save(path);
  const std::string bytes = slurp(path);
  REQUIRE(bytes.size() > 8);
  CHECK(bytes.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  const Png png = read_png(path);
  CHECK(png.width() == 321);
  CHECK(png.height() == 123);

  viz::Figure hi({.width = 100, .height = 50, .png_scale = 2.0});
  hi.save(dir.path() / "hi.png");
  CHECK(read_png(dir.path() / "hi.png").width() == 200);
  CHECK(no_tmp_left(dir.path()));
}

TEST_CASE("viz: SVG is XML with the expected elements and size", "[viz]") {
  fdaqc::test::TempDir dir("viz");
  viz::Figure fig({.width = 400, .height = 300, .title = "a title"});
  fig.panel().set_axes(true).set_x_label("β").line(Eigen::VectorXd::LinSpaced(5, 0, 1),
                                                   Eigen::VectorXd::LinSpaced(5, 1, 0));
  const auto path = dir.path() / "f.SVG";  // extension case does not matter
  fig.save(path);
  const std::string svg = slurp(path);
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("width=\"400px\"") != std::string::npos);
  CHECK(svg.find("height=\"300px\"") != std::string::npos);
  CHECK(svg.find("<path") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(no_tmp_left(dir.path()));
}

TEST_CASE("viz: a red triangle in world coordinates lands where expected (y up)", "[viz]") {
  fdaqc::test::TempDir dir("viz");
  // No margins: the 10 × 10 world square fills the 200 × 200 page, 20 px per unit.
  viz::Figure fig({.width = 200, .height = 200, .margin = 0.0});
  viz::Panel& p = fig.panel();
  p.set_x_range(0, 10).set_y_range(0, 10);
  Points2 tri(3, 2);
  tri << 2, 2, 8, 2, 5, 8;
  p.polygon(tri, viz::RGBA{1, 0, 0, 1});
  // The layout query agrees with the hand computation.
  const fdaqc::Vec2 q = fig.world_to_page(0, {5, 4});
  CHECK(q.x() == Approx(100.0));
  CHECK(q.y() == Approx(120.0));

  const auto path = dir.path() / "tri.png";
  fig.save(path);
  const Png png = read_png(path);
  auto is_red = [&](int x, int y) {
    const auto c = png.rgb(x, y);
    return c[0] > 240 && c[1] < 15 && c[2] < 15;
  };
  auto is_white = [&](int x, int y) {
    const auto c = png.rgb(x, y);
    return c[0] > 240 && c[1] > 240 && c[2] > 240;
  };
  CHECK(is_red(100, 120));   // centroid region
  CHECK(is_red(100, 150));   // near the base (world y = 2.5)
  CHECK(is_red(100, 52));    // near the apex (world y = 7.4)
  CHECK(is_white(30, 150));  // left of the base
  // World (3, 7.5) is outside; with y flipped the wrong way it would be (3, 2.5), inside.
  CHECK(is_white(60, 50));
  CHECK(is_white(5, 5));
}

TEST_CASE("viz: image underlay maps pixel (x, y_down) to world", "[viz]") {
  fdaqc::test::TempDir dir("viz");
  // A 4 × 4 image, black except pixel (x=0, y_down=0): top-left in the image, which is world
  // (0, 3) with y_up = (height-1) - y.
  Eigen::MatrixXd img = Eigen::MatrixXd::Zero(4, 4);
  img(0, 0) = 1.0;
  viz::Figure fig({.width = 100, .height = 100, .margin = 0.0});
  fig.panel().set_x_range(-0.5, 3.5).set_y_range(-0.5, 3.5);
  fig.panel().image(img, viz::PixelToWorld::y_up(4));
  fig.save(dir.path() / "img.png");
  const Png png = read_png(dir.path() / "img.png");
  CHECK(png.rgb(12, 12)[0] > 200);  // top-left cell is white
  CHECK(png.rgb(87, 87)[0] < 40);   // bottom-right is black
  CHECK(png.rgb(87, 12)[0] < 40);
}

TEST_CASE("viz: colour maps have the right endpoints; viridis luminance is monotone", "[viz]") {
  const viz::RGBA v0 = viz::colormap(viz::Colormap::Viridis, 0.0);
  const viz::RGBA v1 = viz::colormap(viz::Colormap::Viridis, 1.0);
  CHECK(v0.r == Approx(0.267004));
  CHECK(v0.g == Approx(0.004874));
  CHECK(v0.b == Approx(0.329415));
  CHECK(v1.r == Approx(0.993248));
  CHECK(v1.g == Approx(0.906157));
  CHECK(v1.b == Approx(0.143936));
  double last = -1.0;
  for (int k = 0; k <= 200; ++k) {
    const double l = viz::relative_luminance(viz::colormap(viz::Colormap::Viridis, k / 200.0));
    CHECK(l > last);
    last = l;
  }
  // Clamping and NaN.
  CHECK(viz::colormap(viz::Colormap::Viridis, -3.0) == v0);
  CHECK(viz::colormap(viz::Colormap::Viridis, 7.0) == v1);
  const viz::RGBA nan = viz::colormap(viz::Colormap::Viridis, std::nan(""));
  CHECK(nan.r == Approx(nan.g));

  // Diverging: blue end, white-ish centre, red end.
  const viz::RGBA lo = viz::colormap(viz::Colormap::BlueWhiteRed, 0.0);
  const viz::RGBA mid = viz::colormap(viz::Colormap::BlueWhiteRed, 0.5);
  const viz::RGBA hi = viz::colormap(viz::Colormap::BlueWhiteRed, 1.0);
  CHECK(lo.b > lo.r);
  CHECK(hi.r > hi.b);
  CHECK(mid.r > 0.95);
  CHECK(mid.g > 0.95);
  CHECK(mid.b > 0.95);
  const viz::ColorScale s = viz::ColorScale::centered(1.0, 0.5);
  CHECK(s(1.0) == mid);
  CHECK(s(0.5) == lo);
  CHECK(s(9.0) == hi);
}

TEST_CASE("viz: nice ticks for known ranges", "[viz]") {
  using V = std::vector<double>;
  auto approx_eq = [](const V& a, const V& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::abs(a[i] - b[i]) > 1e-12) return false;
    return true;
  };
  CHECK(approx_eq(viz::nice_ticks(0, 1), V{0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  CHECK(approx_eq(viz::nice_ticks(0, 100), V{0, 20, 40, 60, 80, 100}));
  CHECK(approx_eq(viz::nice_ticks(-3.7, 12.2), V{-2.5, 0, 2.5, 5, 7.5, 10}));
  CHECK(approx_eq(viz::nice_ticks(1, 0), V{0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  CHECK(approx_eq(viz::nice_ticks(0.0013, 0.0061, 5), V{0.002, 0.003, 0.004, 0.005, 0.006}));
  CHECK(approx_eq(viz::nice_ticks(-1, 1, 5), V{-1, -0.5, 0, 0.5, 1}));
  CHECK(viz::nice_ticks(3, 3).size() >= 2);  // degenerate range widened
  CHECK(viz::format_tick(0.30000000000000004, 0.1) == "0.3");
  CHECK(viz::format_tick(7.5, 2.5) == "7.5");
  CHECK(viz::format_tick(-1e-17, 0.5) == "0");
  CHECK(viz::format_tick(40, 20) == "40");
  CHECK_THROWS_AS(viz::nice_ticks(0, INFINITY), fdaqc::InputError);
}

TEST_CASE("viz: a bad path throws IOError naming the file and leaves nothing behind", "[viz]") {
  fdaqc::test::TempDir dir("viz");
  viz::Figure fig;
  const auto missing = dir.path() / "no_such_folder" / "fig.png";
  try {
    fig.save(missing);
    FAIL("no exception");
  } catch (const fdaqc::IOError& e) {
    CHECK_THAT(e.what(), Catch::Contains(missing.string()));
  }
  const auto bad_ext = dir.path() / "fig.jpg";
  CHECK_THROWS_WITH(fig.save(bad_ext),
                    Catch::Contains(bad_ext.string()) && Catch::Contains(".png, .svg or .pdf"));
  // A folder in the place of the file: the rename fails, the .tmp is cleaned up.
  std::filesystem::create_directories(dir.path() / "taken.svg" / "x");
  CHECK_THROWS_AS(fig.save(dir.path() / "taken.svg"), fdaqc::IOError);
  CHECK(no_tmp_left(dir.path()));
}

TEST_CASE("viz: primitives reject mismatched input", "[viz]") {
  viz::Figure fig({.rows = 1, .cols = 2});
  CHECK_THROWS_AS(fig.panel(0, 2), fdaqc::InputError);
  CHECK_THROWS_AS(fig.panel(2), fdaqc::InputError);
  viz::Panel& p = fig.panel(0, 1);
  CHECK_THROWS_AS(p.segments(square(0, 0, 1), Points2(3, 2)), fdaqc::InputError);
  fdaqc::TriMesh m;
  m.vertices = square(0, 0, 1);
  m.faces.resize(1, 3);
  m.faces << 0, 1, 4;
  CHECK_THROWS_AS(p.mesh_wireframe(m), fdaqc::InputError);
  m.faces << 0, 1, 2;
  CHECK_THROWS_AS(p.mesh(m, Eigen::VectorXd::Zero(2), {}), fdaqc::InputError);
  Points2 nan = square(0, 0, 1);
  nan(1, 1) = std::nan("");
  CHECK_THROWS_AS(p.outline(nan), fdaqc::InputError);
  CHECK_THROWS_AS(p.heatmap(Eigen::MatrixXd::Zero(2, 2), {}, {"a"}), fdaqc::InputError);
  CHECK_THROWS_AS(viz::Figure({.width = 0}), fdaqc::InputError);
}

TEST_CASE("viz: every figure type saves as PNG and SVG", "[viz]") {
  fdaqc::test::TempDir dir("viz");
  viz::Figure fig({.width = 900, .height = 600, .rows = 2, .cols = 3, .title = "all types"});
  fdaqc::TriMesh m;
  m.vertices = square(0, 0, 1);
  m.faces.resize(2, 3);
  m.faces << 0, 1, 2, 0, 2, 3;
  fig.panel(0, 0).outline(square(0, 0, 1)).landmarks(square(0.2, 0.2, 0.6));
  fig.panel(0, 1).mesh(m, Eigen::Vector2d(0.1, 0.9), {}).colorbar({}, "|μ|");
  fig.panel(0, 2).segments(square(0, 0, 1), square(0.1, 0.1, 1));
  fig.panel(1, 0).set_axes(true).line(Eigen::VectorXd::LinSpaced(11, 0, 1),
                                      Eigen::VectorXd::LinSpaced(11, 0, 1), {}, "ARI");
  fig.panel(1, 0).vline(0.3, {.dash = {4, 3}}, "β* = 0.3");
  fig.panel(1, 1).set_axes(true);
  viz::scatter_by_category(fig.panel(1, 1), square(0, 0, 1), {0, 0, 1, 1}, {0, 1, 0, 1});
  fig.panel(1, 2).heatmap(Eigen::Matrix2d::Identity(), {}, {"a", "b"}, {"a", "b"});
  fig.save_png_and_svg(dir.path() / "all");
  CHECK(read_png(dir.path() / "all.png").width() == 900);
  CHECK(std::filesystem::file_size(dir.path() / "all.svg") > 1000);
  CHECK(no_tmp_left(dir.path()));
}

TEST_CASE("viz: group names at crowded anchors do not overlap and stay in the plot", "[viz]") {
  fdaqc::test::TempDir dir("viz");
  // No margins and no axes: the world square [0, 10]² is the whole 300 × 300 page (30 px per
  // unit). Four names at one anchor and one near the left edge, where a centred text would stick
  // out of the page.
  viz::Figure fig({.width = 300, .height = 300, .margin = 0.0});
  viz::Panel& p = fig.panel();
  p.set_x_range(0, 10).set_y_range(0, 10);
  Points2 anchors(5, 2);
  anchors << 5, 5, 5, 5, 5.1, 5, 4.9, 5.05, 0.2, 2;
  const std::vector<std::string> names{"Olea_Europaea", "Eucalyptus_Glaucescens", "Salix",
                                       "Quercus_Rubra", "Liriodendron_Tulipifera"};
  p.name_labels(anchors, names, {.font_size = 10.0});
  const auto path = dir.path() / "names.svg";
  fig.save(path);
  const std::string svg = slurp(path);
  struct Placed {
    double x, y;
    size_t length;
  };
  std::vector<Placed> placed;
  for (const std::string& name : names) {
    const auto end = svg.find(">" + name + "</text>");
    REQUIRE(end != std::string::npos);
    const auto start = svg.rfind("<text", end);
    const std::string el = svg.substr(start, end - start);
    const auto x_at = el.find(" x=\""), y_at = el.find(" y=\"");
    REQUIRE(x_at != std::string::npos);
    REQUIRE(y_at != std::string::npos);
    placed.push_back({std::stod(el.substr(x_at + 4)), std::stod(el.substr(y_at + 4)), name.size()});
  }
  // Centred texts (text-anchor middle) of 10 px: rows at least one text height apart, or
  // columns far enough apart for the shorter of the two names (≥ 4.5 px per character).
  for (size_t a = 0; a < placed.size(); ++a)
    for (size_t b = a + 1; b < placed.size(); ++b) {
      INFO(names[a] << " at (" << placed[a].x << ", " << placed[a].y << "), " << names[b] << " at ("
                    << placed[b].x << ", " << placed[b].y << ")");
      const bool apart_vertically = std::abs(placed[a].y - placed[b].y) >= 10.0;
      const bool apart_horizontally =
          std::abs(placed[a].x - placed[b].x) >=
          4.5 * 0.5 * static_cast<double>(placed[a].length + placed[b].length);
      CHECK((apart_vertically || apart_horizontally));
    }
  // The name at the left edge starts inside the page: its centre is at least half its width in.
  CHECK(placed[4].x >= 4.5 * 0.5 * static_cast<double>(names[4].size()));
  for (const Placed& q : placed) {
    CHECK(q.y > 0.0);
    CHECK(q.y < 300.0);
  }
}
