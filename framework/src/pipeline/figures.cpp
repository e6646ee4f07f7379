#include "fdaqc/pipeline/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fdaqc/io/image.h"
#include "fdaqc/viz/figure.h"
#include "figure_style.h"

namespace fdaqc {

viz::FigureOptions figure_options(const FiguresConfig& figures, viz::FigureOptions defaults) {
  const viz::PageSetup page{.width = figures.width,
                            .height = figures.height,
                            .unit = figures.unit,
                            .dpi = figures.dpi,
                            .font_size = figures.font_size};
  return page.apply(std::move(defaults));
}

void save_figure(const viz::Figure& fig, const std::filesystem::path& stem,
                 const FiguresConfig& figures) {
  fig.save_formats(stem, figures.formats);
}

viz::Colormap sequential_map(const FiguresConfig& figures) {
  return viz::colormap_by_name(figures.colormap);
}
viz::Colormap diverging_map(const FiguresConfig& figures) {
  return viz::colormap_by_name(figures.diverging);
}

std::string format_fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  // "-0.0", "-0.00": every digit zero, so the sign says nothing.
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

void write_specimen_figure(const Specimen& specimen, const ClosedCurve& resampled,
                           const std::filesystem::path& stem, const FiguresConfig& figures) {
  int width = 900, height = 700;
  if (specimen.frame && specimen.frame->width > 0 && specimen.frame->height > 0) {
    const double aspect =
        static_cast<double>(specimen.frame->height) / static_cast<double>(specimen.frame->width);
    height = std::clamp(static_cast<int>(width * aspect) + 90, 300, 1200);
  }
  viz::Figure fig(figure_options(
      figures,
      {.width = static_cast<double>(width),
       .height = static_cast<double>(height),
       .title = specimen.id + (specimen.label.empty() ? "" : "  (" + specimen.label + ")")}));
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
  save_figure(fig, stem, figures);
}

namespace {

// The point of closed polyline `pts` at parameter u ∈ [0, 1) (samples at i / n).
Eigen::RowVector2d at_parameter(const Points2& pts, double u) {
  const int n = static_cast<int>(pts.rows());
  const double x = u * n;
  const int j = static_cast<int>(std::floor(x)) % n;
  const double w = x - std::floor(x);
  return (1 - w) * pts.row(j) + w * pts.row((j + 1) % n);
}

}  // namespace

void write_correspondence_figure(const SrvfCurve& source, const SrvfCurve& target,
                                 const RegistrationResult& registration, const std::string& title,
                                 const std::filesystem::path& stem, const FiguresConfig& figures,
                                 const Points2& source_landmarks, const Points2& target_landmarks) {
  const Points2& s = source.preshape.points;
  // Target pre-shape rotated as the registration aligned it (R_θ acts on the target).
  Points2 t = target.preshape.points * registration.rotation_matrix.transpose();
  // Landmarks in the same pre-shape frames (centroid removed, unit length, target rotated).
  auto to_preshape = [](const Points2& lm, const SrvfCurve& c) {
    Points2 out = (lm.rowwise() - c.centroid.transpose()) / c.length;
    return out;
  };
  const bool with_landmarks =
      source_landmarks.rows() > 0 && source_landmarks.rows() == target_landmarks.rows();
  Points2 ls = with_landmarks ? to_preshape(source_landmarks, source) : Points2(0, 2);
  Points2 lt = with_landmarks ? Points2(to_preshape(target_landmarks, target) *
                                        registration.rotation_matrix.transpose())
                              : Points2(0, 2);
  // Offset the target across the pair's long axis: elongated shapes (a wing, a long leaf) are
  // stacked, so the lines cross the gap roughly perpendicular to the outlines and stay apart.
  const double wx = std::max(s.col(0).maxCoeff(), t.col(0).maxCoeff()) -
                    std::min(s.col(0).minCoeff(), t.col(0).minCoeff());
  const double wy = std::max(s.col(1).maxCoeff(), t.col(1).maxCoeff()) -
                    std::min(s.col(1).minCoeff(), t.col(1).minCoeff());
  const bool stack = wx >= wy;  // long axis horizontal: target below the source
  Eigen::RowVector2d shift = Eigen::RowVector2d::Zero();
  if (stack)
    shift(1) = s.col(1).minCoeff() - t.col(1).maxCoeff() - 0.45 * std::max(wy, 1e-9);
  else
    shift(0) = s.col(0).maxCoeff() - t.col(0).minCoeff() + 0.45 * std::max(wx, 1e-9);
  t.rowwise() += shift;
  if (with_landmarks) lt.rowwise() += shift;

  const Eigen::VectorXd u = registration.correspondence_at_samples();
  const int n = static_cast<int>(s.rows());
  const int lines = std::clamp(figures.correspondence_lines, 1, n);
  const viz::ColorScale param{sequential_map(figures), 0.0, 1.0};
  // The canvas follows the pair's extent (equal axes), plus room for titles, legend and bar.
  const double bw = std::max(s.col(0).maxCoeff(), t.col(0).maxCoeff()) -
                    std::min(s.col(0).minCoeff(), t.col(0).minCoeff());
  const double bh = std::max(s.col(1).maxCoeff(), t.col(1).maxCoeff()) -
                    std::min(s.col(1).minCoeff(), t.col(1).minCoeff());
  const double h0 = stack ? 760.0 : std::clamp(900.0 * bh / bw + 110.0, 380.0, 900.0);
  const double w0 = stack ? std::clamp(650.0 * bw / bh + 200.0, 560.0, 1400.0) : 1100.0;
  viz::Figure fig(figure_options(figures, {.width = w0, .height = h0, .title = title}));
  viz::Panel& p = fig.panel(0);
  // Which shape is which goes in the legend, not on the shapes (landmark numbers live there).
  p.outline(s, {.color = viz::colors::black, .width = 1.8}, "source");
  p.outline(t, {.color = viz::RGBA::hex(0x7A7A7A), .width = 1.8}, "target (registered)");
  // Every k-th sample, coloured by its source parameter i / n (t = 0 is the seed point).
  for (int k = 0; k < lines; ++k) {
    const int i = static_cast<int>(std::lround(static_cast<double>(k) * n / lines)) % n;
    Points2 from(1, 2), to(1, 2);
    from.row(0) = s.row(i);
    to.row(0) = at_parameter(t, u(i));
    const viz::RGBA c = param(static_cast<double>(i) / n);
    p.segments(from, to, {.color = c.with_alpha(0.7), .width = 0.9});
    p.points(from, {.size = 5, .fill = c, .edge = viz::colors::white, .edge_width = 0.6});
    p.points(to, {.size = 5, .fill = c, .edge = viz::colors::white, .edge_width = 0.6});
  }
  if (with_landmarks) {
    const viz::LineStyle pair{.color = viz::colors::red, .width = 2.2, .dash = {6, 3}};
    p.segments(ls, lt, pair);
    p.add_legend_entry(
        {.label = "landmark pair", .line = pair, .marker = std::nullopt, .header = false});
    p.landmarks(ls, {.size = 8, .fill = viz::colors::red});
    p.landmarks(lt, {.size = 8, .fill = viz::colors::red});
  }
  p.colorbar(param, "source arc-length parameter t");
  p.set_title("d_FDA = " + format_fixed(registration.distance, 4) + " rad, rotation " +
              format_fixed(registration.rotation * 180.0 / M_PI, 1) + "°, seed shift " +
              std::to_string(registration.shift_samples) +
              (std::abs(registration.shift_samples) == 1 ? " sample, " : " samples, ") +
              std::to_string(lines) + " of " + std::to_string(n) + " lines");
  p.set_legend(viz::LegendPosition::Best);
  save_figure(fig, stem, figures);
}

void write_map_figure(const TriMesh& source_mesh, const MapResult& map,
                      const ClosedCurve& target_outline, const Points2& source_landmarks,
                      const Points2& target_landmarks, const std::string& title,
                      const std::filesystem::path& stem, const FiguresConfig& figures) {
  // Height from the shapes' aspect ratio (three equal-aspect panels of ~450 px), so elongated
  // shapes such as wings do not leave the canvas half empty.
  double aspect = 1.0;
  {
    const Points2& v = map.mapped;
    const double w =
        std::max(source_mesh.vertices.col(0).maxCoeff() - source_mesh.vertices.col(0).minCoeff(),
                 v.col(0).maxCoeff() - v.col(0).minCoeff());
    const double h =
        std::max(source_mesh.vertices.col(1).maxCoeff() - source_mesh.vertices.col(1).minCoeff(),
                 v.col(1).maxCoeff() - v.col(1).minCoeff());
    if (w > 0 && h > 0) aspect = h / w;
  }
  const double height = std::clamp(450.0 * aspect + 120.0, 320.0, 700.0);
  viz::Figure fig(
      figure_options(figures, {.width = 1500, .height = height, .cols = 3, .title = title}));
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
  c.set_title("|μ|: mean " + format_fixed(map.mean_abs_mu, 3) + ", max " +
              format_fixed(map.max_abs_mu, 3) + ", " + std::to_string(map.flipped_faces) +
              " flipped");
  const double vmax = std::max(1e-6, std::min(1.0, abs_mu.maxCoeff()));
  const viz::ColorScale scale{sequential_map(figures), 0.0, vmax};
  c.mesh(image, abs_mu, scale, {.color = viz::RGBA::hex(0x222222, 0.15), .width = 0.2});
  c.colorbar(scale, "|μ|", viz::extend_for(abs_mu, 0.0, vmax));
  save_figure(fig, stem, figures);
}

}  // namespace fdaqc
