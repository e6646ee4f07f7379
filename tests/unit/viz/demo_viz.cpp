// Hidden demo ([.viz-demo], not run by default): writes one figure of each type to
// $FDAQC_VIZ_DEMO_DIR (default /tmp/fdaqc-viz-demo) to look at by eye. Synthetic data only.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>

#include "fdaqc/viz/figure.h"

namespace viz = fdaqc::viz;
using fdaqc::Points2;

namespace {

constexpr double kPi = std::numbers::pi;

// A wing-like outline in pixel units (y up) centred at (cx, cy).
Points2 wing(int n, double cx, double cy, double sx, double sy, double warp = 0.0) {
  Points2 p(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * i / n;
    const double r = 1 + 0.12 * std::cos(2 * t) + 0.06 * std::sin(3 * t) + warp * std::cos(t);
    p(i, 0) = cx + sx * r * std::cos(t);
    p(i, 1) = cy + sy * r * std::sin(t) * (1 + 0.25 * std::cos(t));
  }
  return p;
}

// Rings of scaled outlines around the centre, triangulated ring to ring.
fdaqc::TriMesh disk_mesh(const Points2& outline, int rings) {
  const int n = static_cast<int>(outline.rows());
  const fdaqc::Vec2 c = outline.colwise().mean().transpose();
  fdaqc::TriMesh m;
  m.vertices.resize(1 + rings * n, 2);
  m.vertices.row(0) = c.transpose();
  for (int r = 1; r <= rings; ++r)
    for (int i = 0; i < n; ++i) {
      const double s = static_cast<double>(r) / rings;
      m.vertices.row(1 + (r - 1) * n + i) = (c + s * (outline.row(i).transpose() - c)).transpose();
    }
  std::vector<std::array<int, 3>> f;
  for (int i = 0; i < n; ++i) f.push_back({0, 1 + i, 1 + (i + 1) % n});
  for (int r = 1; r < rings; ++r)
    for (int i = 0; i < n; ++i) {
      const int a = 1 + (r - 1) * n + i, b = 1 + (r - 1) * n + (i + 1) % n;
      const int a2 = a + n, b2 = b + n;
      f.push_back({a, a2, b2});
      f.push_back({a, b2, b});
    }
  m.faces.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t k = 0; k < f.size(); ++k) m.faces.row(k) << f[k][0], f[k][1], f[k][2];
  for (int i = 0; i < n; ++i) m.boundary_loop.push_back(1 + (rings - 1) * n + i);
  return m;
}

bool inside_polygon(const Points2& p, double x, double y) {
  bool in = false;
  for (Eigen::Index i = 0, j = p.rows() - 1; i < p.rows(); j = i++)
    if ((p(i, 1) > y) != (p(j, 1) > y) &&
        x < p(j, 0) + (y - p(j, 1)) * (p(i, 0) - p(j, 0)) / (p(i, 1) - p(j, 1)))
      in = !in;
  return in;
}

Eigen::VectorXd face_area(const fdaqc::TriMesh& m) {
  Eigen::VectorXd a(m.n_faces());
  for (Eigen::Index f = 0; f < m.n_faces(); ++f) {
    const fdaqc::Vec2 p = m.vertices.row(m.faces(f, 0)), q = m.vertices.row(m.faces(f, 1)),
                      r = m.vertices.row(m.faces(f, 2));
    a(f) = 0.5 * ((q - p).x() * (r - p).y() - (q - p).y() * (r - p).x());
  }
  return a;
}

}  // namespace

TEST_CASE("viz demo: one figure of each type", "[.viz-demo]") {
  const char* env = std::getenv("FDAQC_VIZ_DEMO_DIR");
  const std::filesystem::path out = env ? env : "/tmp/fdaqc-viz-demo";
  std::filesystem::create_directories(out);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);

  const int W = 420, H = 280;
  const Points2 outline = wing(200, 210, 140, 160, 85);
  // Landmarks: 19 points on a few "veins" inside the wing.
  Points2 lm(19, 2);
  for (int k = 0; k < 19; ++k) {
    const double t = 2 * kPi * k / 19;
    const double s = k % 2 ? 0.75 : 0.45;
    lm(k, 0) = 210 + s * 150 * std::cos(t);
    lm(k, 1) = 140 + s * 75 * std::sin(t) * (1 + 0.25 * std::cos(t));
  }

  {  // 1. outline + numbered landmarks over a grey image
    Eigen::MatrixXd img(H, W);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const double wy = (H - 1) - y;
        const double dx = (x - 210) / 160.0, dy = (wy - 140) / 85.0;
        const double inside = inside_polygon(outline, x, wy) ? 1.0 : 0.0;
        const double vein = std::abs(std::sin(6 * std::atan2(dy, dx))) < 0.05 ? 0.25 : 0.0;
        img(y, x) = 0.82 + 0.08 * x / W - inside * (0.35 + vein) + 0.03 * noise(rng);
      }
    viz::Figure fig({.width = 760, .height = 540, .title = "Specimen 12: outline and landmarks"});
    viz::Panel& p = fig.panel();
    p.image(img, viz::PixelToWorld::y_up(H));
    p.outline(outline, {.color = viz::RGBA::hex(0xF28E2B), .width = 2.0}, "outline");
    p.landmarks(lm, {.size = 8, .fill = viz::RGBA::hex(0xE15759)});
    p.set_legend(viz::LegendPosition::BottomRight);
    fig.save(out / "1_landmarks.png");
    fig.save(out / "1_landmarks.svg");
  }
  const Points2 target = wing(200, 230, 150, 140, 100, 0.08);
  {  // 2. boundary correspondence
    viz::Figure fig({.width = 760, .height = 520, .title = "Boundary correspondence 3 → 7"});
    viz::Panel& p = fig.panel();
    Points2 shifted(target.rows(), 2);  // target re-parametrised by a shift of 9 samples
    for (Eigen::Index i = 0; i < target.rows(); ++i)
      shifted.row(i) = target.row((i + 9) % target.rows());
    p.segments(outline, shifted, {.color = viz::RGBA::hex(0x777777, 0.7), .width = 0.8}, 5);
    p.outline(outline, {.color = viz::colors::blue, .width = 2.0}, "source (3)");
    p.outline(target, {.color = viz::colors::orange, .width = 2.0}, "target (7)");
    Points2 start(2, 2);
    start.row(0) = outline.row(0);
    start.row(1) = shifted.row(0);
    p.points(start, {.size = 9, .fill = viz::colors::black}, "t = 0");
    p.set_legend(viz::LegendPosition::TopLeft);
    fig.save(out / "2_correspondence.png");
  }
  const fdaqc::TriMesh mesh = disk_mesh(wing(72, 210, 140, 160, 85), 8);
  {  // 3. mesh coloured by a scalar with colour bar
    Eigen::VectorXd mu(mesh.n_faces());
    for (Eigen::Index f = 0; f < mesh.n_faces(); ++f) {
      const fdaqc::Vec2 c =
          (mesh.vertices.row(mesh.faces(f, 0)) + mesh.vertices.row(mesh.faces(f, 1)) +
           mesh.vertices.row(mesh.faces(f, 2))) /
          3.0;
      mu(f) = 0.35 * std::pow((c.x() - 50) / 320.0, 2) + 0.05 * std::abs(std::sin(c.y() / 20));
    }
    viz::Figure fig({.width = 760, .height = 480, .title = "|μ| of the map 3 → 7"});
    fig.panel().mesh(mesh, mu, {viz::Colormap::Viridis, 0.0, mu.maxCoeff()});
    fig.panel().colorbar({viz::Colormap::Viridis, 0.0, mu.maxCoeff()}, "|μ|");
    fig.save(out / "3_mesh_mu.png");
    fig.save(out / "3_mesh_mu.svg");
  }
  {  // 4. 2 × 3 morph sequence with Δ_A
    viz::Figure fig({.width = 960,
                     .height = 560,
                     .rows = 2,
                     .cols = 3,
                     .title = "Morph 3 → 7: area change Δ_A per step"});
    const fdaqc::TriMesh tmesh = disk_mesh(wing(72, 230, 150, 140, 100, 0.08), 8);
    const Eigen::VectorXd a0 = face_area(mesh);
    const viz::ColorScale scale = viz::ColorScale::centered(1.0, 0.4);
    for (int k = 0; k < 6; ++k) {
      const double tau = k / 5.0;
      fdaqc::TriMesh m = mesh;
      m.vertices = (1 - tau) * mesh.vertices + tau * tmesh.vertices;
      const Eigen::VectorXd ratio = face_area(m).cwiseQuotient(a0);
      viz::Panel& p = fig.panel(k);
      p.set_title("τ = " + std::to_string(tau).substr(0, 3));
      p.mesh(m, ratio, scale, {.color = viz::RGBA::hex(0x222222, 0.25), .width = 0.3});
      Points2 b(m.boundary_loop.size(), 2);
      for (std::size_t i = 0; i < m.boundary_loop.size(); ++i)
        b.row(i) = m.vertices.row(m.boundary_loop[i]);
      p.outline(b, {.color = viz::colors::dark_grey, .width = 1.0});
    }
    fig.share_bounds();
    fig.colorbar(scale, "Δ_A (area ratio)");
    fig.save(out / "4_morph_grid.png");
  }
  {  // 5. β sweep line chart
    const int n = 101;
    const Eigen::VectorXd beta = Eigen::VectorXd::LinSpaced(n, 0, 1);
    Eigen::VectorXd ari(n), nmi(n), pur(n);
    for (int i = 0; i < n; ++i) {
      const double b = beta(i);
      ari(i) = 0.55 + 0.35 * std::exp(-std::pow((b - 0.42) / 0.2, 2)) + 0.02 * std::sin(40 * b);
      nmi(i) = 0.62 + 0.28 * std::exp(-std::pow((b - 0.45) / 0.25, 2));
      pur(i) = 0.70 + 0.25 * std::exp(-std::pow((b - 0.40) / 0.3, 2));
    }
    viz::Figure fig({.width = 720, .height = 440, .title = "β sweep (48 shapes)"});
    viz::Panel& p = fig.panel();
    p.set_axes(true).set_x_label("β (weight of D_FDA)").set_y_label("score");
    p.line(beta, ari, {.color = viz::category_color(0), .width = 2.0}, "ARI");
    p.line(beta, nmi, {.color = viz::category_color(1), .width = 2.0, .dash = {6, 3}}, "NMI");
    p.line(beta, pur, {.color = viz::category_color(4), .width = 2.0, .dash = {2, 3}}, "purity");
    p.vline(0.42, {.color = viz::colors::dark_grey, .width = 1.0, .dash = {4, 3}}, "β* = 0.42");
    fig.save(out / "5_beta_sweep.png");
    fig.save(out / "5_beta_sweep.svg");
  }
  {  // 6. MDS scatter: marker = label, colour = cluster
    const int n = 48;
    Points2 xy(n, 2);
    std::vector<int> label(n), cluster(n);
    const double cx[] = {-1.0, 1.1, 0.2, -0.1}, cy[] = {0.6, 0.7, -1.0, 0.1};
    for (int i = 0; i < n; ++i) {
      label[i] = i % 4;
      cluster[i] = (i % 11 == 5) ? (label[i] + 1) % 4 : label[i];
      xy(i, 0) = cx[label[i]] + 0.28 * noise(rng);
      xy(i, 1) = cy[label[i]] + 0.28 * noise(rng);
    }
    viz::Figure fig({.width = 760, .height = 520, .title = "Classical MDS of D(β*)"});
    viz::Panel& p = fig.panel();
    p.set_axes(true).set_equal_aspect(true).set_x_label("MDS 1").set_y_label("MDS 2");
    viz::scatter_by_category(p, xy, label, cluster, {"bat", "bird", "fish", "leaf"}, {}, "label",
                             "cluster");
    fig.save(out / "6_mds.png");
  }
  {  // 7. dissimilarity heatmap
    const int n = 12;
    Eigen::MatrixXd d(n, n);
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) {
      names.push_back("spec_" + std::to_string(i));
      for (int j = 0; j < n; ++j)
        d(i, j) = i == j ? 0 : (i / 4 == j / 4 ? 0.3 : 1.0) + 0.1 * std::abs(std::sin(i * j));
    }
    viz::Figure fig({.width = 640, .height = 560, .title = "D_FDA (normalised)"});
    const viz::ColorScale s{viz::Colormap::Viridis, 0, d.maxCoeff()};
    fig.panel().heatmap(d, s, names, names).colorbar(s, "dissimilarity");
    fig.save(out / "7_heatmap.png");
  }
}
