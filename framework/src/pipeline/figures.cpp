#include "fdaqc/pipeline/figures.h"

#include <algorithm>
#include <cmath>

#include "fdaqc/io/image.h"
#include "fdaqc/viz/figure.h"

namespace fdaqc {

void write_specimen_figure(const Specimen& specimen, const ClosedCurve& resampled,
                           const std::filesystem::path& stem) {
  int width = 900, height = 700;
  if (specimen.frame && specimen.frame->width > 0 && specimen.frame->height > 0) {
    const double aspect =
        static_cast<double>(specimen.frame->height) / static_cast<double>(specimen.frame->width);
    height = std::clamp(static_cast<int>(width * aspect) + 90, 300, 1200);
  }
  viz::Figure fig(
      {.width = width,
       .height = height,
       .title = specimen.id + (specimen.label.empty() ? "" : "  (" + specimen.label + ")")});
  viz::Panel& p = fig.panel(0);
  if (specimen.frame && !specimen.frame->image_path.empty() &&
      std::filesystem::exists(specimen.frame->image_path)) {
    const io::GreyImage image = io::read_grey_image(specimen.frame->image_path);
    p.image(image.pixels.data(), image.width, image.height, image.width,
            viz::PixelToWorld::y_up(image.height, specimen.frame->scale), 0.9);
  }
  p.outline(specimen.outline.points, {.color = viz::colors::blue, .width = 1.8}, "outline");
  p.points(resampled.points, {.size = 3.5, .fill = viz::colors::orange, .edge_width = 0.0},
           "resampled (" + std::to_string(resampled.size()) + ")");
  if (specimen.landmarks.size() > 0) p.landmarks(specimen.landmarks.points);
  p.set_legend(viz::LegendPosition::BottomRight);
  fig.save_png_and_svg(stem);
}

void write_correspondence_figure(const SrvfCurve& source, const SrvfCurve& target,
                                 const RegistrationResult& registration, const std::string& title,
                                 const std::filesystem::path& stem, int n_lines) {
  const Points2& s = source.preshape.points;
  // Target pre-shape rotated as the registration aligned it (R_θ acts on the target).
  Points2 t = target.preshape.points * registration.rotation_matrix.transpose();
  const double gap = 0.15 * std::max(s.col(0).maxCoeff() - s.col(0).minCoeff(), 1e-9);
  const double dx = s.col(0).maxCoeff() - t.col(0).minCoeff() + gap;
  t.col(0).array() += dx;
  const Eigen::VectorXd u = registration.correspondence_at_samples();
  const int n = static_cast<int>(s.rows());
  const int lines = std::max(1, std::min(n_lines, n));
  Points2 from(lines, 2), to(lines, 2);
  for (int k = 0; k < lines; ++k) {
    const int i = static_cast<int>(std::lround(static_cast<double>(k) * n / lines)) % n;
    from.row(k) = s.row(i);
    const double x = u(i) * n;
    const int j = static_cast<int>(std::floor(x)) % n;
    const double w = x - std::floor(x);
    to.row(k) = (1 - w) * t.row(j) + w * t.row((j + 1) % n);
  }
  viz::Figure fig({.width = 1000, .height = 560, .title = title});
  viz::Panel& p = fig.panel(0);
  p.segments(from, to, {.color = viz::colors::black, .width = 0.8});
  p.outline(s, {.color = viz::colors::red, .width = 2.0}, "source");
  p.outline(t, {.color = viz::colors::blue, .width = 2.0}, "target (registered)");
  p.points(from, {.size = 4, .fill = viz::colors::black, .edge_width = 0});
  p.points(to, {.size = 4, .fill = viz::colors::black, .edge_width = 0});
  char buf[160];
  std::snprintf(buf, sizeof buf, "d_FDA = %.4f rad, rotation %.1f deg, shift %d samples",
                registration.distance, registration.rotation * 180.0 / M_PI,
                registration.shift_samples);
  p.set_title(buf);
  p.set_legend(viz::LegendPosition::BottomRight);
  fig.save_png_and_svg(stem);
}

void write_map_figure(const TriMesh& source_mesh, const MapResult& map,
                      const ClosedCurve& target_outline, const Points2& source_landmarks,
                      const Points2& target_landmarks, const std::string& title,
                      const std::filesystem::path& stem) {
  viz::Figure fig({.width = 1500, .height = 560, .cols = 3, .title = title});
  TriMesh image = source_mesh;
  image.vertices = map.mapped;
  viz::Panel& a = fig.panel(0);
  a.set_title("source mesh (" + std::to_string(source_mesh.n_vertices()) + " vertices)");
  a.mesh_wireframe(source_mesh, {.color = viz::colors::dark_grey, .width = 0.4});
  a.outline(source_mesh.vertices(source_mesh.boundary_loop, Eigen::all),
            {.color = viz::colors::red, .width = 1.5});
  if (source_landmarks.rows() > 0) a.landmarks(source_landmarks);
  viz::Panel& b = fig.panel(1);
  b.set_title("FDA-QC map onto the target");
  b.mesh_wireframe(image, {.color = viz::colors::dark_grey, .width = 0.4});
  b.outline(target_outline.points, {.color = viz::colors::blue, .width = 1.5});
  if (target_landmarks.rows() > 0) b.landmarks(target_landmarks);
  viz::Panel& c = fig.panel(2);
  Eigen::VectorXd abs_mu = map.mu.cwiseAbs();
  for (Eigen::Index f = 0; f < abs_mu.size(); ++f)
    if (!std::isfinite(abs_mu(f))) abs_mu(f) = 1.0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "|mu| (mean %.3f, max %.3f, flipped %d)", map.mean_abs_mu,
                map.max_abs_mu, map.flipped_faces);
  c.set_title(buf);
  const double vmax = std::max(1e-6, std::min(1.0, abs_mu.maxCoeff()));
  const viz::ColorScale scale{viz::Colormap::Viridis, 0.0, vmax};
  c.mesh(image, abs_mu, scale, {.color = viz::RGBA::hex(0x222222, 0.15), .width = 0.2});
  c.colorbar(scale, "|mu|");
  fig.save_png_and_svg(stem);
}

}  // namespace fdaqc
