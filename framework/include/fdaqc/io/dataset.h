#pragma once
// Dataset manifests (docs/method.md §2, §7): a CSV with a header naming the columns
//
//   id,outline,landmarks,label,scale,outline_landmarks,preset
//
// `id` and `outline` are required, the others optional (the column order is free). Any other
// column (sex, side, site, ...) is a covariate: kept with the specimen by name, written to the
// inspect table, and usable as the group label (DatasetOptions::label_column). Paths are
// relative to the manifest's folder.
// - outline: an image (png, jpg, tif, ...), an outline CSV (`file.csv` or `file.csv#shape_id`),
//   or a TPS record (`file.tps#ID` or `file.tps#index`, using its first OUTLINES= block, else
//   its first CURVES= block), or one row of an elliptic Fourier descriptor table
//   (`efd.csv#id`, recognised by its a1,b1,c1,d1 header columns; io/efd.h).
// - landmarks: empty; `identifly` (the IdentiFly chunk of the outline image); an image path
//   (its IdentiFly chunk); a landmark CSV (`file.csv[#id]`, default id = the specimen id); or a
//   TPS (`file.tps[#ID|#index]`, default: the outline's own record if the outline comes from
//   the same file, else the record whose ID= is the specimen id, else the one whose IMAGE= is
//   the outline image's file name). Landmarks from images and from CSV files next to an image
//   outline are pixel coordinates (y down) and are converted like the outline; landmarks next to
//   CSV/TPS outlines are taken in the outline's coordinates.
// - label: group label (used only for scoring).
// - scale: units per pixel, multiplies the coordinates; overrides an IdentiFly resolution; an
//   error together with a TPS record that has its own SCALE=.
// - outline_landmarks: landmarks given as outline point indices (`file.csv[#id]`, see
//   read_outline_landmark_indices_csv()), 0-based indices into the outline as read.
// - preset: the image preset of the row's image outline (e.g. `bee_wing`, `leaf_scan`), so the
//   data names how it is traced and no command needs to know; a preset set in the config wins.
//
// With OutlineFromLandmarks (dataset.outline.from_landmarks), the outline is made of listed
// landmarks of the outline source (a TPS record's LM= block, or a landmark CSV), in the listed
// order: tpsDig files that digitise the outline as semilandmarks. The other landmarks of that
// record stay the specimen's landmarks.
//
// Every specimen comes back with a counter-clockwise outline (reversed by signed area when
// needed, outline landmark indices re-mapped, outline_reversed set), y-up coordinates, the
// validation of docs/method.md §2 passed, and, for images, an ImageFrame to draw results back.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fdaqc/core/options.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/io/image_outline.h"
#include "fdaqc/io/landmark_csv.h"
#include "fdaqc/io/outline_csv.h"
#include "fdaqc/io/tps.h"
#include "fdaqc/io/validation.h"

namespace fdaqc::io {

/// dataset.outline: where the outline comes from when it is not a block or file of its own.
struct OutlineFromLandmarks {
  // 0-based landmark indices (or inclusive ranges "a-b") of the outline, in order around it,
  // e.g. [0, 19-35, 11]. Empty: the outline is read as usual.
  std::vector<std::string> from_landmarks;
  template <class V>
  void visit(V& v) {
    v.field("from_landmarks", from_landmarks,
            "outline = these 0-based landmark indices or ranges a-b, in order (TPS LM= / "
            "landmark CSV)");
  }
};

/// dataset.boundary_landmarks: which landmarks lie ON the outline. They become constraints of
/// the boundary registration (the correspondence passes through each pair, docs/registration.md)
/// and stop being interior landmarks of the QC map.
struct BoundaryLandmarkOptions {
  // 0-based indices (or ranges "a-b") into the specimen's landmarks as read (after
  // dataset.outline.from_landmarks took the outline points out) that lie on the outline.
  std::vector<std::string> landmarks;
  // true: the manifest's outline_landmarks (outline point indices, Momocs' $ldk) are boundary
  // landmarks too, before those of `landmarks`.
  bool outline_landmarks = false;
  // Largest distance of a listed landmark from the outline, as a fraction of the perimeter.
  double tolerance = 0.01;
  bool empty() const { return landmarks.empty() && !outline_landmarks; }
  template <class V>
  void visit(V& v) {
    v.field("landmarks", landmarks,
            "0-based indices (or ranges a-b) of the landmarks that lie on the outline: "
            "registration constraints instead of interior landmarks");
    v.field("outline_landmarks", outline_landmarks,
            "use the manifest's outline_landmarks (outline point indices) as boundary landmarks");
    v.field("tolerance", tolerance,
            "largest distance of a boundary landmark from the outline (fraction of the perimeter)",
            config::Range{0, 1});
  }
};

/// The indices of OutlineFromLandmarks::from_landmarks with the ranges expanded. Throws
/// ConfigError naming `key` for an entry that is not an index or a range a-b (a <= b), and for
/// an index listed twice.
std::vector<int> expand_index_list(const std::vector<std::string>& entries, const std::string& key);

struct DatasetOptions {
  // Image -> outline extraction (threshold, morphology, smoothing, preset).
  ImageOutlineOptions image;
  // TPS reading (SCALE=, missing-landmark convention).
  TpsReadOptions tps;
  // Column names of outline CSV files.
  OutlineCsvOptions outline_csv;
  // Column names and index base of landmark CSV files.
  LandmarkCsvOptions landmark_csv;
  // Landmark validation (inside, near boundary, duplicates, missing).
  LandmarkCheckOptions landmarks;
  // Minimum number of distinct outline points (docs/method.md §2: 16).
  int min_outline_points = 16;
  // "apply": the resolution stored in an IdentiFly chunk (pixels per metre) sets the scale, so
  // coordinates are in millimetres; "ignore": stay in pixels. A manifest `scale` wins.
  std::string image_resolution = "apply";
  // "error": refuse a dataset in which some specimens carry a scale (manifest, TPS SCALE=,
  // image resolution) and others do not, since their units would differ; "allow".
  std::string mixed_units = "error";
  // Set by the run config (dataset.outline, dataset.label_column, dataset.use_landmarks), not
  // under dataset.loading:
  OutlineFromLandmarks outline;                ///< outline from landmark indices
  BoundaryLandmarkOptions boundary_landmarks;  ///< landmarks on the outline
  std::string label_column = "label";          ///< the manifest column that is the group label
  bool use_landmarks = true;                   ///< false: landmarks are neither read nor checked

  template <class V>
  void visit(V& v) {
    v.field("image", image, "image to outline extraction");
    v.field("tps", tps, "TPS reading");
    v.field("outline_csv", outline_csv, "outline CSV columns");
    v.field("landmark_csv", landmark_csv, "landmark CSV columns");
    v.field("landmarks", landmarks, "landmark validation");
    v.field("min_outline_points", min_outline_points, "minimum distinct outline points",
            config::Range{3, 1000000});
    v.choice("image_resolution", image_resolution, "use the IdentiFly resolution as scale",
             {"apply", "ignore"});
    v.choice("mixed_units", mixed_units, "specimens with and without a scale", {"error", "allow"});
  }
};

/// How one specimen was loaded, for the run log.
struct SpecimenLoadNote {
  std::string id;
  std::string source;                       ///< outline source as resolved
  std::optional<ImageOutlineReport> image;  ///< for image outlines
  bool reversed = false;                    ///< outline reversed to make it CCW
  int removed_duplicate_points = 0;
  double scale = 1.0;
  std::string scale_source = "none";  ///< "manifest", "tps", "identifly" or "none"
  std::vector<LandmarkAdjustment> adjustments;

  /// One line for the log.
  std::string summary() const;
};

struct DatasetReport {
  std::string manifest;
  std::vector<SpecimenLoadNote> specimens;
  /// One line per specimen.
  std::vector<std::string> lines() const;
};

/// Loads every specimen of a manifest, in manifest order. `report` (optional) receives one note
/// per specimen. Throws IOError for unreadable files and InputError for any violated rule,
/// each prefixed "<manifest>:<line>: specimen '<id>': " (the line of the specimen's row); also
/// InputError for a missing/unknown column, an empty or duplicate id, an empty manifest,
/// landmark counts that differ between specimens, and mixed units (see mixed_units).
std::vector<Specimen> load_dataset(const std::filesystem::path& manifest,
                                   const DatasetOptions& options = {},
                                   DatasetReport* report = nullptr);

/// Loads one specimen from `spec`: `manifest.csv#id` (one row of a manifest, recognised by its
/// `id` and `outline` header columns), or an outline source as in the manifest's outline
/// column (`wing.dw.png`, `shapes.csv#id`, `wings.tps#3`), with landmarks taken from the same
/// source when it has them (IdentiFly chunk, TPS LM= block). Relative paths are relative to the
/// current folder. Throws as load_dataset().
Specimen load_specimen(const std::string& spec, const DatasetOptions& options = {},
                       SpecimenLoadNote* note = nullptr);

}  // namespace fdaqc::io
