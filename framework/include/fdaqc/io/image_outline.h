#pragma once
// Binary or grey image -> outline (docs/method.md §2): threshold, close small gaps, fill holes,
// keep the largest connected component, trace its outer boundary (OpenCV findContours), smooth it
// lightly for sub-pixel coordinates, convert to y-up specimen coordinates. Every step is
// translation-equivariant (the mask is padded before morphology, the component is chosen by
// area), so the outline does not depend on where the object sits in the image.
#include <filesystem>
#include <string>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/options.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/io/image.h"

namespace fdaqc::io {

struct ImageOutlineOptions {
  // Named set of tuned values applied by resolved(): "none", or "bee_wing" for transmitted-light
  // honey bee forewing images (IdentiFly/DrawWing `.dw.png`: a light-grey wing on a lighter,
  // sometimes saturated background, with debris and body parts nearby), or "leaf_scan" for
  // scanned leaves with thin petioles (the Kew leaves: an opening of 3 px). Fields set to a
  // value other than their default keep that value. A manifest's `preset` column names the
  // preset of its images (io/dataset.h).
  std::string preset = "none";
  // "otsu" (default; right for binary and two-level images), "triangle" (Zack's method; right
  // when a large background peak dominates, e.g. a faint membrane on a bright background), or
  // "fixed" (threshold_value).
  std::string threshold = "otsu";
  // Grey level for threshold = "fixed": pixels > value are "light", the others "dark".
  double threshold_value = 128.0;
  // Which side of the threshold is the object: "auto" = the side that touches the image border
  // less (ties: the smaller side), "dark", or "light".
  std::string polarity = "auto";
  // Gaussian blur (sigma in pixels) before thresholding; 0 = none. Suppresses texture and JPEG
  // noise so that the threshold does not fray the boundary.
  double blur_sigma = 0.0;
  // The threshold is kept at least this many grey levels away from the background level (the
  // most frequent grey value of the background side); 0 = off. Stops triangle/Otsu from
  // hugging a saturated background.
  double min_contrast = 0.0;
  // Radius (pixels) of the disk used to close small gaps in the mask before hole filling.
  int close_radius = 2;
  // Fill holes of the mask (interior background regions) before choosing the component.
  bool fill_holes = true;
  // Radius of a disk opening applied only to choose the component, so that objects joined by
  // thin bridges (debris, a leg) are separated; the chosen component is then restored to full
  // detail within open_radius + 1 pixels. 0 = off.
  int open_radius = 0;
  // With open_radius > 0: give the chosen component back the detail the opening removed
  // (pixels of the mask within open_radius + 1 of it). Off keeps the opened shape, which also
  // drops dust and hair fringes stuck to the boundary.
  bool open_restore = true;
  // Radius of a disk closing applied to the kept component only (it cannot merge other
  // objects): bridges notches narrower than about twice the radius where the boundary is
  // washed out. 0 = off.
  int smooth_radius = 0;
  // Gaussian smoothing of the traced pixel chain (sigma in samples along the boundary); turns
  // the staircase into sub-pixel coordinates. 0 = raw pixel chain.
  double contour_sigma = 1.0;
  // Move the traced boundary (pixel centres) outward by half a pixel so the outline lies on the
  // pixel edges and encloses the kept pixel area.
  bool pixel_edge = true;

  template <class V>
  void visit(V& v) {
    v.choice("preset", preset, "tuned value set applied first", {"none", "bee_wing", "leaf_scan"});
    v.choice("threshold", threshold, "threshold method", {"otsu", "triangle", "fixed"});
    v.field("threshold_value", threshold_value, "grey level for threshold=fixed",
            config::Range{0.0, 255.0});
    v.choice("polarity", polarity, "object side of the threshold", {"auto", "dark", "light"});
    v.field("blur_sigma", blur_sigma, "Gaussian blur sigma before thresholding (px)",
            config::Range{0.0, 50.0});
    v.field("min_contrast", min_contrast, "minimum distance of threshold from background level",
            config::Range{0.0, 255.0});
    v.field("close_radius", close_radius, "closing radius for small gaps (px)",
            config::Range{0, 200});
    v.field("fill_holes", fill_holes, "fill interior holes");
    v.field("open_radius", open_radius, "opening radius used to pick the component (px)",
            config::Range{0, 200});
    v.field("open_restore", open_restore, "restore the detail removed by the opening");
    v.field("smooth_radius", smooth_radius, "closing radius of the kept component (px)",
            config::Range{0, 200});
    v.field("contour_sigma", contour_sigma, "boundary smoothing sigma (samples)",
            config::Range{0.0, 50.0});
    v.field("pixel_edge", pixel_edge, "put the outline on pixel edges (+0.5 px outward)");
  }

  /// These options with the preset's values filled in (fields left at their default take the
  /// preset value). preset "none" returns a copy.
  ImageOutlineOptions resolved() const;
};

/// The values of preset "bee_wing" (triangle threshold, dark object, blur 1, min contrast 4,
/// close 2, open 5 without restore, smooth 40,
/// contour sigma 2), as documented in docs/data.md.
ImageOutlineOptions bee_wing_outline_options();
/// The leaf_scan preset's values (an opening of 3 px against thin petioles).
ImageOutlineOptions leaf_scan_outline_options();

/// What the extraction did, for the run log (docs/method.md §2).
struct ImageOutlineReport {
  int width = 0, height = 0;
  double threshold = 0.0;         ///< grey level used (after any min_contrast cap)
  bool threshold_capped = false;  ///< min_contrast moved the threshold
  std::string polarity;           ///< "dark" or "light" (what auto decided)
  double background_level = 0.0;  ///< most frequent grey level of the background side
  int components = 0;             ///< connected components of the closed mask (8-connected)
  long filled_hole_area = 0;      ///< pixels added by hole filling
  long kept_area = 0;             ///< pixels of the kept component (after smoothing)
  bool touches_border = false;    ///< the kept component reaches the image border
  int boundary_points = 0;        ///< points of the traced outline

  /// One line: "threshold 231 (triangle, dark), 3 components, holes 120 px, kept 162507 px".
  std::string summary() const;
};

/// The outline of an image's object.
struct ImageOutline {
  ClosedCurve outline;  ///< counter-clockwise, y-up, pixel units (frame.scale = 1)
  ImageFrame frame;     ///< width, height, scale 1, image path
  ImageOutlineReport report;
};

/// Extracts the object outline from an image file. `options` is resolved() first.
/// Throws IOError naming the file if it is missing or not an image; InputError naming it if the
/// mask is empty or covers the whole image; ConfigError for options out of range.
ImageOutline outline_from_image(const std::filesystem::path& path,
                                const ImageOutlineOptions& options = {});

/// The same on an image in memory; `what` names it in messages and becomes frame.image_path.
ImageOutline outline_from_image(const GreyImage& image, const ImageOutlineOptions& options,
                                const std::string& what);

}  // namespace fdaqc::io
