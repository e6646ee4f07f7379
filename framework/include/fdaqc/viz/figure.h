#pragma once
// Figures (PNG, SVG and PDF from the same drawing code): a Figure is a grid of Panels; a panel
// records primitives in world coordinates (y up, docs/method.md §1) and is laid out and drawn only
// when the figure is saved, so its data bounds can follow its content and one figure can be saved
// to several formats. Shape panels keep a 1:1 aspect ratio; chart panels (set_axes(true)) get
// axes with nice ticks, labels, grid and legend. No Cairo type appears here: the renderer is
// private to src/viz (PIMPL), as CHOLMOD is to the solvers.
//
//   viz::Figure fig({.width = 900, .height = 420, .cols = 2, .title = "bee wing 3 → 7"});
//   fig.panel(0).outline(source.points, {.color = viz::colors::blue});
//   fig.panel(0).landmarks(landmarks);
//   fig.save("map.png");   // or "map.svg", "map.pdf"; fig.save_png_and_svg("out/map") writes two
//
// Units of sizes (page, line widths, marker sizes, fonts) are figure pixels, CSS px of 1/96 inch:
// the SVG uses them as they are, the PDF page is the same physical size (1 px = 0.75 pt) and the
// PNG has png_scale pixels per figure px (PageSetup turns mm/inches and a DPI into these).
// Text stays text: real <text> elements in SVG and real (selectable) text in PDF.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/core/types.h"
#include "fdaqc/viz/color.h"

namespace fdaqc::viz {

/// Marker shapes. Filled shapes carry both fill and edge colour; Cross/Plus use the fill colour
/// as the stroke colour.
enum class Marker { Circle, Square, Diamond, TriangleUp, TriangleDown, Cross, Plus };

/// The i-th marker shape (cycles over the filled shapes first), to code a category by shape.
Marker category_marker(int i);
/// Number of distinct shapes category_marker cycles through.
inline constexpr int kCategoryMarkers = 7;

/// How lines are stroked.
struct LineStyle {
  RGBA color = colors::dark_grey;
  double width = 1.5;             ///< px
  std::vector<double> dash = {};  ///< on/off lengths in px; empty = solid
};

/// How points are drawn.
struct MarkerStyle {
  Marker shape = Marker::Circle;
  double size = 7.0;  ///< px, diameter of the circle the marker fits in
  RGBA fill = colors::blue;
  RGBA edge = colors::white;  ///< a white rim keeps overlapping markers and dark images apart
  double edge_width = 1.0;    ///< px; 0 = no rim
};

/// The style of category i drawn in `color`: category_marker(i) filled with a white rim for
/// i mod 14 < 7, hollow (a ring in `color`) for the next 7, so that up to 14 categories differ.
MarkerStyle category_marker_style(int i, const RGBA& color, double size);

/// How text labels are drawn.
struct LabelStyle {
  double font_size = 0.0;  ///< px; 0 = the figure's tick font size
  RGBA color = colors::black;
  RGBA halo = colors::white;  ///< outline around the glyphs so labels read on any background;
                              ///< alpha 0 = no halo
  double halo_width = 3.0;    ///< px, full width of the halo stroke
  bool bold = false;
};

/// Affine map from image pixel coordinates (column x, row y counted downwards, pixel centres at
/// integers) to world coordinates, so an image can be drawn under outlines extracted from it:
/// world = [xx xy; yx yy]·(x, y) + (x0, y0).
struct PixelToWorld {
  double xx = 1.0, xy = 0.0, x0 = 0.0;
  double yx = 0.0, yy = -1.0, y0 = 0.0;

  /// The convention of docs/method.md §1: x_world = scale·x, y_world = scale·((height - 1) - y).
  static PixelToWorld y_up(int height, double scale = 1.0) {
    return {scale, 0.0, 0.0, 0.0, -scale, scale * (height - 1)};
  }
  Vec2 operator()(double x, double y) const { return {xx * x + xy * y + x0, yx * x + yy * y + y0}; }
};

/// One row of a legend: a line swatch, a marker swatch, both, or a bold header (group title).
struct LegendEntry {
  std::string label;
  std::optional<LineStyle> line;
  std::optional<MarkerStyle> marker;
  bool header = false;
};

/// Where a panel's legend goes. Inside positions overlay the plot area on a translucent box;
/// Best (the default) picks the inside corner that hides the fewest data points.
enum class LegendPosition { Best, None, TopRight, TopLeft, BottomRight, BottomLeft, OutsideRight };

class Figure;
struct PanelData;

/// One sub-plot. Obtained from Figure::panel(); lives as long as its figure. All coordinates
/// are world coordinates (y up). Every function that takes point sets throws InputError (naming
/// the function) for mismatched sizes or non-finite shape coordinates. Primitives return *this
/// so calls chain.
class Panel {
 public:
  ~Panel();
  Panel(const Panel&) = delete;
  Panel& operator=(const Panel&) = delete;

  // ---- set-up (each returns *this for chaining) ----
  Panel& set_title(std::string title);
  /// Chart mode: axes with ticks, grid, free aspect ratio. Default off (a shape panel: no axes,
  /// 1:1 aspect).
  Panel& set_axes(bool show);
  /// Overrides the aspect rule (e.g. a shape panel with axes in mm: set_axes(true) then
  /// set_equal_aspect(true)).
  Panel& set_equal_aspect(bool equal);
  Panel& set_grid(bool show);
  Panel& set_x_label(std::string label);
  Panel& set_y_label(std::string label);
  /// Fixes the data range of an axis (otherwise it follows the content plus a small margin).
  /// Content outside a fixed range is clipped. Throws InputError unless lo < hi, both finite.
  Panel& set_x_range(double lo, double hi);
  Panel& set_y_range(double lo, double hi);
  /// Explicit ticks (and optional labels, same count) instead of nice ticks. Throws InputError
  /// for a label count that is neither 0 nor values.size().
  Panel& set_x_ticks(std::vector<double> values, std::vector<std::string> labels = {});
  Panel& set_y_ticks(std::vector<double> values, std::vector<std::string> labels = {});
  Panel& set_legend(LegendPosition position);
  /// Adds a row to the legend (rows from primitives with a legend text come first).
  Panel& add_legend_entry(LegendEntry entry);
  /// A colour bar at the right of the panel with nice ticks and a (rotated) label; `extend`
  /// adds a triangle at the end(s) whose values are beyond the scale (see extend_for).
  Panel& colorbar(const ColorScale& scale, std::string label = "", Extend extend = Extend::Neither);

  // ---- shape primitives ----
  /// A closed polyline (an outline: last point joins the first). Needs ≥ 2 rows.
  Panel& outline(const Points2& points, const LineStyle& style = {}, std::string legend = "");
  /// An open polyline. Needs ≥ 2 rows.
  Panel& polyline(const Points2& points, const LineStyle& style = {}, std::string legend = "");
  /// A filled polygon with an optional edge (edge.width 0 = none). Needs ≥ 3 rows.
  Panel& polygon(const Points2& points, const RGBA& fill, const LineStyle& edge = {.width = 0.0});
  /// Dots (also the scatter primitive of charts).
  Panel& points(const Points2& points, const MarkerStyle& style = {}, std::string legend = "");
  /// Text next to each anchor, pushed away from the anchors' centroid (labels then point
  /// outwards and rarely cover the shape), `clearance` px from the anchor.
  Panel& labels(const Points2& anchors, const std::vector<std::string>& texts,
                const LabelStyle& style = {}, double clearance = 5.0);
  /// Numbered landmarks: markers plus the numbers first_number, first_number+1, ... with a halo.
  /// (Landmarks are 0-based in files; figures for biologists number them from 1 by default.)
  Panel& landmarks(const Points2& points, const MarkerStyle& style = {.fill = colors::red},
                   int first_number = 1, const LabelStyle& label_style = {});
  /// Segments from.row(i) → to.row(i) for i = 0, stride, 2·stride, ... (correspondence lines).
  /// Throws InputError for different row counts or stride < 1.
  Panel& segments(const Points2& from, const Points2& to, const LineStyle& style = {},
                  int stride = 1);
  /// A triangle mesh filled per face with scale(face_values(f)) and a wireframe on top
  /// (wire.width 0 = none). Needs face_values.size() == mesh.n_faces() and valid face indices.
  Panel& mesh(const TriMesh& mesh, const Eigen::VectorXd& face_values, const ColorScale& scale,
              const LineStyle& wire = {.color = RGBA::hex(0x222222, 0.35), .width = 0.4});
  /// A mesh as wireframe only, optionally filled with one colour.
  Panel& mesh_wireframe(const TriMesh& mesh, const LineStyle& wire = {.width = 0.5},
                        const RGBA& fill = colors::transparent);
  /// A grey-scale image underlay; grey(y, x) is row y (downwards), column x; values are mapped
  /// linearly from [vmin, vmax] to black..white. Throws InputError for an empty image or
  /// vmin >= vmax.
  Panel& image(const Eigen::MatrixXd& grey, const PixelToWorld& to_world, double vmin = 0.0,
               double vmax = 1.0, double alpha = 1.0);
  /// The same from an 8-bit buffer: `height` rows of `stride` bytes, first `width` used.
  Panel& image(const std::uint8_t* grey, int width, int height, int stride,
               const PixelToWorld& to_world, double alpha = 1.0);
  /// Text anchored (centred) at a world point.
  Panel& text(const Vec2& at, std::string text, const LabelStyle& style = {});
  /// Names of groups, each centred just above its anchor and moved (up or down, then sideways)
  /// where it would overlap a name placed before it or leave the plot area, so that neighbouring
  /// groups keep readable names. Throws InputError for different counts or a non-finite anchor.
  Panel& name_labels(const Points2& anchors, const std::vector<std::string>& texts,
                     const LabelStyle& style = {});

  // ---- chart primitives ----
  /// A line through (x(i), y(i)), optionally with markers; NaN entries break the line.
  /// Throws InputError for different lengths.
  Panel& line(const Eigen::VectorXd& x, const Eigen::VectorXd& y, const LineStyle& style = {},
              std::string legend = "", std::optional<MarkerStyle> markers = std::nullopt);
  /// A vertical (or horizontal) reference line across the plot with an optional label at its top
  /// (right end), e.g. the chosen β*.
  Panel& vline(double x, const LineStyle& style = {.dash = {5, 3}}, std::string label = "");
  Panel& hline(double y, const LineStyle& style = {.dash = {5, 3}}, std::string label = "");
  /// A matrix as coloured cells (row 0 at the top), with row/column labels as ticks when given
  /// (each list empty or of matching size, else InputError). Turns on axes, equal aspect and
  /// hides the grid. Add colorbar(scale, ...) for a key.
  Panel& heatmap(const Eigen::MatrixXd& values, const ColorScale& scale,
                 std::vector<std::string> row_labels = {},
                 std::vector<std::string> col_labels = {});

 private:
  friend class Figure;
  Panel();
  std::unique_ptr<PanelData> d_;
};

/// Page set-up of a figure.
struct FigureOptions {
  double width = 800;   ///< px of 1/96 inch (PNG pixels at png_scale 1; CSS px in SVG)
  double height = 600;  ///< px
  int rows = 1;         ///< grid of panels
  int cols = 1;
  std::string title = "";           ///< figure title, bold, above the grid
  double font_size = 13.0;          ///< px, axis labels and panel titles; ticks use 0.85×
  double margin = 14.0;             ///< px around the grid
  double spacing = 14.0;            ///< px between panels
  RGBA background = colors::white;  ///< colors::transparent for a transparent PNG
  double png_scale = 1.0;           ///< PNG pixels per figure px (2 for print; SVG unaffected)
  std::string font_family = "DejaVu Sans";
};

/// A physical page: size in mm, inches or px, PNG resolution and font size, e.g. from a run's
/// `figures:` config. apply() turns a figure's default options into options of this size.
struct PageSetup {
  double width = 0;         ///< in `unit`; 0 = the figure's own default width
  double height = 0;        ///< in `unit`; 0 = the default height scaled like the width
  std::string unit = "mm";  ///< "mm", "in" or "px" (1/96 inch)
  double dpi = 96;          ///< PNG pixels per inch (96 = one PNG pixel per figure px)
  double font_size = 0;     ///< pt (1/72 inch); 0 = the figure's default font size

  /// `defaults` with this page's size, PNG scale (dpi / 96) and font size. Throws InputError for
  /// an unknown unit or a negative or non-finite value.
  FigureOptions apply(FigureOptions defaults) const;
  /// Figure px per `unit` (96 per inch); throws InputError for an unknown unit.
  static double px_per_unit(const std::string& unit);
};

/// A figure: a rows × cols grid of panels, saved as PNG or SVG.
class Figure {
 public:
  /// Throws InputError for non-positive sizes, rows, cols or png_scale.
  explicit Figure(FigureOptions options = {});
  ~Figure();
  Figure(Figure&&) noexcept;
  Figure& operator=(Figure&&) noexcept;

  const FigureOptions& options() const;
  /// Panel at (row, col), row 0 at the top. Throws InputError when out of the grid.
  Panel& panel(int row, int col);
  /// Panel number `index` in row-major order. Throws InputError when out of the grid.
  Panel& panel(int index = 0);
  /// Gives every panel the union of all panels' data bounds (before margins), so a morph
  /// sequence or a before/after pair is drawn at one scale. Fixed ranges are overwritten.
  void share_bounds();
  /// A colour bar for the whole figure, right of the grid (e.g. one key for a morph sequence).
  void colorbar(const ColorScale& scale, std::string label = "", Extend extend = Extend::Neither);
  /// A colour bar for grid row `row`, in a column of its own right of the grid, so every panel
  /// keeps the same size (e.g. one scale per row of growth maps). Throws InputError for a row
  /// outside the grid.
  void row_colorbar(int row, const ColorScale& scale, std::string label = "",
                    Extend extend = Extend::Neither);

  /// Writes the figure; the format follows the extension (.png, .svg or .pdf, any case). Writes
  /// to `path` + ".tmp" and renames, so a killed run never leaves a truncated figure. Throws
  /// IOError naming the file if the extension is unknown, the folder does not exist or the
  /// file cannot be written; no .tmp file is left behind.
  void save(const std::filesystem::path& path) const;
  /// save(stem + ".png") and save(stem + ".svg").
  void save_png_and_svg(const std::filesystem::path& stem) const;
  /// save(stem + "." + f) for each f of `formats` ("png", "svg", "pdf"). Throws IOError for an
  /// unknown format (before writing anything).
  void save_formats(const std::filesystem::path& stem,
                    const std::vector<std::string>& formats) const;

  /// Where a world point of panel `index` lands on the page (figure px, y down), with the
  /// layout save() would use. For tests and for callers aligning annotations.
  Vec2 world_to_page(int index, const Vec2& world) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// MDS-style scatter: marker shape codes `shape_category[i]`, colour codes `color_category[i]`
/// (e.g. shape = true label, colour = found cluster). Adds a two-group legend (headers
/// `shape_title` and `color_title`) whose names come from the name lists, or "0", "1", ... when a
/// list is empty. Colour category c is drawn in palette[c] when given, else category_color(c)
/// (e.g. one grey for all singleton clusters). Throws InputError for size mismatches or negative
/// categories.
void scatter_by_category(Panel& panel, const Points2& xy, const std::vector<int>& shape_category,
                         const std::vector<int>& color_category,
                         const std::vector<std::string>& shape_names = {},
                         const std::vector<std::string>& color_names = {},
                         const std::string& shape_title = "label",
                         const std::string& color_title = "cluster", double marker_size = 9.0,
                         const std::vector<RGBA>& palette = {});

}  // namespace fdaqc::viz
