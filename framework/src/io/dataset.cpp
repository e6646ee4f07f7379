#include "fdaqc/io/dataset.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string_view>

#include "fdaqc/core/errors.h"
#include "fdaqc/core/options.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/io/efd.h"
#include "fdaqc/io/identifly.h"
#include "fdaqc/io/image.h"
#include "io_util.h"

namespace fdaqc::io {

namespace fs = std::filesystem;

namespace {

Eigen::Index max_landmarks();  // below

/// `path#selector` resolved against `base`. A '#' that is part of an existing file name is not
/// a selector.
struct Source {
  fs::path path;
  std::string selector;
  std::string text;  ///< as written, for messages
};

Source split_source(const std::string& text, const fs::path& base) {
  Source s;
  s.text = text;
  auto resolve = [&](const std::string& p) {
    fs::path path(p);
    return path.is_absolute() || base.empty() ? path : base / path;
  };
  std::error_code ec;
  const size_t hash = text.rfind('#');
  if (hash == std::string::npos || fs::is_regular_file(resolve(text), ec)) {
    s.path = resolve(text);
    return s;
  }
  s.path = resolve(text.substr(0, hash));
  s.selector = text.substr(hash + 1);
  return s;
}

enum class Kind { kImage, kTps, kCsv };

Kind kind_of(const fs::path& path, const char* column) {
  const std::string e = detail::extension_of(path);
  if (is_image_path(path)) return Kind::kImage;
  if (e == "tps") return Kind::kTps;
  if (e == "csv" || e == "tsv" || e == "txt") return Kind::kCsv;
  throw InputError(std::string(column) + " " + detail::quoted(path.string()) +
                   ": unknown file type (expected an image, .csv/.tsv/.txt or .tps)");
}

/// Files read once per dataset.
struct Cache {
  const DatasetOptions& options;
  std::map<std::string, std::vector<TpsRecord>> tps;
  std::map<std::string, std::vector<NamedOutline>> outlines;
  std::map<std::string, std::vector<NamedLandmarks>> landmarks;
  std::map<std::string, std::map<std::string, std::vector<int>>> indices;
  std::map<std::string, std::optional<IdentiFlyData>> identifly;
  std::map<std::string, std::vector<EfdRecord>> efd;  ///< EFD tables (empty: an outline CSV)

  const std::vector<TpsRecord>& tps_records(const fs::path& p) {
    auto it = tps.find(p.string());
    if (it == tps.end()) it = tps.emplace(p.string(), read_tps(p, options.tps)).first;
    return it->second;
  }
  /// The records of an EFD table, or an empty list if `p` is an ordinary outline CSV.
  const std::vector<EfdRecord>& efd_records(const fs::path& p) {
    auto it = efd.find(p.string());
    if (it == efd.end())
      it = efd.emplace(p.string(), is_efd_table(p) ? read_efd_table(p) : std::vector<EfdRecord>{})
               .first;
    return it->second;
  }
  const std::vector<NamedOutline>& outline_shapes(const fs::path& p) {
    auto it = outlines.find(p.string());
    if (it == outlines.end())
      it = outlines.emplace(p.string(), read_outlines_csv(p, options.outline_csv)).first;
    return it->second;
  }
  const std::vector<NamedLandmarks>& landmark_sets(const fs::path& p) {
    auto it = landmarks.find(p.string());
    if (it == landmarks.end())
      it = landmarks.emplace(p.string(), read_landmarks_csv(p, options.landmark_csv)).first;
    return it->second;
  }
  const std::map<std::string, std::vector<int>>& index_sets(const fs::path& p) {
    auto it = indices.find(p.string());
    if (it == indices.end())
      it = indices.emplace(p.string(), read_outline_landmark_indices_csv(p, options.landmark_csv))
               .first;
    return it->second;
  }
  /// The IdentiFly chunk of a PNG, or nullopt if it has none (a malformed chunk throws).
  const std::optional<IdentiFlyData>& identifly_of(const fs::path& p) {
    auto it = identifly.find(p.string());
    if (it != identifly.end()) return it->second;
    std::optional<IdentiFlyData> data;
    if (detail::extension_of(p) == "png") {
      const PngText png = read_png_text(p);
      for (const auto& [key, text] : png.entries)
        if (key == "IdentiFly") {
          data = parse_identifly(text, p.string());
          data->width = png.width;
          data->height = png.height;
          break;
        }
    }
    return identifly.emplace(p.string(), std::move(data)).first->second;
  }
};

struct Entry {
  std::string id, outline, landmarks, label, scale, outline_landmarks, preset;
  fs::path base;
  std::vector<std::pair<std::string, std::string>> covariates;
};

bool landmark_missing(const Landmarks& lm, Eigen::Index k) {
  return k < static_cast<Eigen::Index>(lm.missing.size()) && lm.missing[static_cast<size_t>(k)];
}

/// The outline made of landmarks `idx` of `lm` (dataset.outline.from_landmarks), and the
/// landmarks that remain.
ClosedCurve outline_of_landmarks(const Landmarks& lm, const std::vector<int>& idx,
                                 const std::string& where, Landmarks& remaining) {
  ClosedCurve curve;
  curve.points.resize(static_cast<Eigen::Index>(idx.size()), 2);
  std::vector<bool> used(static_cast<size_t>(lm.size()), false);
  for (size_t k = 0; k < idx.size(); ++k) {
    const int i = idx[k];
    if (i >= lm.size())
      throw InputError(where + ": dataset.outline.from_landmarks lists landmark index " +
                       std::to_string(i) + " but the record has " + std::to_string(lm.size()) +
                       " landmarks (indices are 0-based)");
    if (landmark_missing(lm, i))
      throw InputError(where + ": outline landmark index " + std::to_string(i) + " is missing");
    curve.points.row(static_cast<Eigen::Index>(k)) = lm.points.row(i);
    used[static_cast<size_t>(i)] = true;
  }
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < lm.size(); ++i)
    if (!used[static_cast<size_t>(i)]) keep.push_back(i);
  remaining.points.resize(static_cast<Eigen::Index>(keep.size()), 2);
  remaining.missing.clear();
  remaining.names.clear();
  for (size_t k = 0; k < keep.size(); ++k) {
    remaining.points.row(static_cast<Eigen::Index>(k)) = lm.points.row(keep[k]);
    remaining.missing.push_back(landmark_missing(lm, keep[k]));
    if (!lm.names.empty()) remaining.names.push_back(lm.names[static_cast<size_t>(keep[k])]);
  }
  return curve;
}

template <class T, class Id>
const T* find_by_id(const std::vector<T>& list, const std::string& id, Id get) {
  for (const auto& x : list)
    if (get(x) == id) return &x;
  return nullptr;
}

Specimen load_entry(const Entry& e, Cache& cache, SpecimenLoadNote& note) {
  const DatasetOptions& o = cache.options;
  Specimen sp;
  sp.id = e.id;
  sp.label = e.label;
  sp.covariates = e.covariates;
  note.id = e.id;
  if (e.outline.empty()) throw InputError("empty outline column");
  const std::vector<int> from_landmarks =
      expand_index_list(o.outline.from_landmarks, "dataset.outline.from_landmarks");
  // Landmarks of the outline's own record left over when the outline is made of landmarks.
  std::optional<Landmarks> remaining;

  // Outline.
  const Source os = split_source(e.outline, e.base);
  const Kind ok = kind_of(os.path, "outline");
  sp.source = os.path.string() + (os.selector.empty() ? "" : "#" + os.selector);
  note.source = sp.source;
  ClosedCurve curve;
  std::optional<ImageFrame> frame;
  const TpsRecord* outline_record = nullptr;
  double scale = 1.0;
  std::string scale_source = "none";
  if (!from_landmarks.empty() && ok == Kind::kImage)
    throw InputError("outline " + detail::quoted(os.text) +
                     ": dataset.outline.from_landmarks needs a TPS or landmark CSV outline, not "
                     "an image");
  if (ok == Kind::kImage) {
    if (!os.selector.empty())
      throw InputError("outline " + detail::quoted(os.text) + ": an image takes no #selector");
    ImageOutlineOptions image_options = o.image;
    // The manifest's preset column: the data says how its images are traced.
    if (!e.preset.empty() && image_options.preset == "none") image_options.preset = e.preset;
    ImageOutline io = outline_from_image(os.path, image_options);
    curve = std::move(io.outline);
    frame = io.frame;
    note.image = io.report;
    if (o.image_resolution == "apply") {
      const auto& idf = cache.identifly_of(os.path);
      if (idf && idf->resolution_px_per_m) {
        scale = 1000.0 / *idf->resolution_px_per_m;  // millimetres per pixel
        scale_source = "identifly";
      }
    }
  } else if (ok == Kind::kTps) {
    const auto& records = cache.tps_records(os.path);
    if (records.empty()) throw InputError(os.path.string() + ": no TPS records");
    const std::string& sel = os.selector.empty() ? e.id : os.selector;
    outline_record = os.selector.empty() && records.size() == 1
                         ? &records.front()
                         : &find_tps_record(records, sel, os.path.string());
    if (outline_record->dimension != 2)
      throw InputError(os.path.string() + ": record index " +
                       std::to_string(outline_record->index) +
                       " has 3-D landmarks (LM3=); planar morphometry needs LM=");
    if (!from_landmarks.empty()) {
      remaining.emplace();
      curve = outline_of_landmarks(
          outline_record->landmarks, from_landmarks,
          os.path.string() + ": record index " + std::to_string(outline_record->index), *remaining);
    } else if (!outline_record->outlines.empty())
      curve.points = outline_record->outlines.front();
    else if (!outline_record->curves.empty())
      curve.points = outline_record->curves.front();
    else
      throw InputError(os.path.string() + ": record index " +
                       std::to_string(outline_record->index) +
                       " has no OUTLINES= or CURVES= block to use as the outline (if its LM= "
                       "block holds the outline as semilandmarks, list their indices in "
                       "dataset.outline.from_landmarks, e.g. [0, 19-35, 11])");
    if (outline_record->scale_applied) {
      scale = *outline_record->scale;
      scale_source = "tps";
    }
  } else if (!from_landmarks.empty()) {
    // A landmark CSV whose landmarks include the outline points.
    const auto& sets = cache.landmark_sets(os.path);
    const std::string& sel = os.selector.empty() ? e.id : os.selector;
    const NamedLandmarks* set = find_by_id(sets, sel, [](auto& x) { return x.id; });
    if (!set && os.selector.empty() && sets.size() == 1) set = &sets.front();
    if (!set)
      throw InputError(os.path.string() + ": no landmarks for specimen " + detail::quoted(sel));
    remaining.emplace();
    curve = outline_of_landmarks(set->landmarks, from_landmarks, os.path.string(), *remaining);
  } else if (const auto& efd = cache.efd_records(os.path); !efd.empty()) {
    // An EFD table (io/efd.h): rebuild the outline from the row's descriptors.
    const std::string& sel = os.selector.empty() ? e.id : os.selector;
    const EfdRecord* rec = efd.size() == 1 && os.selector.empty()
                               ? &efd.front()
                               : find_by_id(efd, sel, [](auto& r) { return r.id; });
    if (!rec) throw InputError(os.path.string() + ": no EFD record with id " + detail::quoted(sel));
    curve = efd_outline(*rec);
  } else {
    const auto& shapes = cache.outline_shapes(os.path);
    const NamedOutline* shape = nullptr;
    if (!os.selector.empty())
      shape = find_by_id(shapes, os.selector, [](auto& s) { return s.id; });
    else if (shapes.size() == 1)
      shape = &shapes.front();
    else
      shape = find_by_id(shapes, e.id, [](auto& s) { return s.id; });
    if (!shape) {
      std::string known;
      for (size_t k = 0; k < shapes.size() && k < 3; ++k)
        known += (k ? ", " : "") + detail::quoted(shapes[k].id);
      throw InputError(os.path.string() + ": no shape with id " +
                       detail::quoted(os.selector.empty() ? e.id : os.selector) +
                       " (the file has " + std::to_string(shapes.size()) + " shapes: " + known +
                       (shapes.size() > 3 ? ", ..." : "") +
                       "; name one with file.csv#id, or check the id column)");
    }
    curve = shape->curve;
  }

  // Landmarks.
  Landmarks lm;
  const std::string lm_where = e.landmarks.empty() ? "landmarks" : "landmarks " + e.landmarks;
  const ImageFrame pixel_frame = frame ? *frame : ImageFrame{};
  if (!o.use_landmarks) {
    // dataset.use_landmarks: false: the landmarks are not part of the run, so they are neither
    // read nor checked.
  } else if (remaining &&
             (e.landmarks.empty() || split_source(e.landmarks, e.base).path == os.path)) {
    // The outline's own record: its landmarks that are not outline points.
    lm = *remaining;
  } else if (detail::iequals(e.landmarks, "identifly")) {
    if (ok != Kind::kImage)
      throw InputError("landmarks 'identifly' needs an image outline (the outline is " +
                       detail::quoted(os.text) + ")");
    const auto& idf = cache.identifly_of(os.path);
    if (!idf) throw InputError(os.path.string() + ": PNG has no 'IdentiFly' text chunk");
    lm.points = pixels_to_specimen(pixel_frame, idf->landmarks);
    lm.missing.assign(static_cast<size_t>(lm.points.rows()), false);
  } else if (!e.landmarks.empty()) {
    const Source ls = split_source(e.landmarks, e.base);
    const Kind lk = kind_of(ls.path, "landmarks");
    if (lk == Kind::kImage) {
      const auto& idf = cache.identifly_of(ls.path);
      if (!idf) throw InputError(ls.path.string() + ": has no 'IdentiFly' text chunk");
      if (frame && (idf->width != frame->width || idf->height != frame->height))
        throw InputError("landmark image " + ls.path.string() + " is " +
                         std::to_string(idf->width) + "x" + std::to_string(idf->height) +
                         " but the outline image is " + std::to_string(frame->width) + "x" +
                         std::to_string(frame->height));
      ImageFrame f;
      f.width = idf->width;
      f.height = idf->height;
      lm.points = pixels_to_specimen(f, idf->landmarks);
      lm.missing.assign(static_cast<size_t>(lm.points.rows()), false);
    } else if (lk == Kind::kTps) {
      const auto& records = cache.tps_records(ls.path);
      const TpsRecord* rec = nullptr;
      if (!ls.selector.empty()) {
        rec = &find_tps_record(records, ls.selector, ls.path.string());
      } else if (outline_record && ls.path == os.path) {
        rec = outline_record;
      } else {
        rec = find_by_id(records, e.id, [](auto& r) { return r.id; });
        if (!rec && ok == Kind::kImage)
          rec = find_by_id(records, os.path.filename().string(), [](auto& r) { return r.image; });
        if (!rec && records.size() == 1) rec = &records.front();
        if (!rec)
          throw InputError(ls.path.string() + ": no record with ID=" + e.id +
                           (ok == Kind::kImage ? " or IMAGE=" + os.path.filename().string() : "") +
                           " (name one: file.tps#ID)");
      }
      if (rec->dimension != 2)
        throw InputError(ls.path.string() + ": record index " + std::to_string(rec->index) +
                         " has 3-D landmarks (LM3=)");
      if (rec->scale_applied && scale_source != "tps")
        throw InputError(ls.path.string() + ": record index " + std::to_string(rec->index) +
                         " has SCALE= but the outline is not scaled by it (set "
                         "dataset.loading.tps.apply_scale: false, or give the outline in the same "
                         "TPS file)");
      lm = rec->landmarks;
    } else {
      const auto& sets = cache.landmark_sets(ls.path);
      const NamedLandmarks* set = nullptr;
      if (!ls.selector.empty())
        set = find_by_id(sets, ls.selector, [](auto& s) { return s.id; });
      else
        set = find_by_id(sets, e.id, [](auto& s) { return s.id; });
      if (!set && ls.selector.empty() && sets.size() == 1) set = &sets.front();
      if (!set)
        throw InputError(ls.path.string() + ": no landmarks for specimen " +
                         detail::quoted(ls.selector.empty() ? e.id : ls.selector));
      lm = set->landmarks;
      if (ok == Kind::kImage) lm.points = pixels_to_specimen(pixel_frame, lm.points);
    }
  }

  // Scale (units per pixel).
  if (!e.scale.empty()) {
    double f = 0.0;
    if (!detail::parse_double(e.scale, f) || !std::isfinite(f) || !(f > 0.0))
      throw InputError("scale " + detail::quoted(e.scale) + " is not a positive number");
    if (scale_source == "tps") {
      if (std::abs(f - scale) > 1e-12 * scale)
        throw InputError("scale " + e.scale +
                         " conflicts with the TPS record's SCALE=" + std::to_string(scale));
    } else {
      scale = f;
      scale_source = "manifest";
    }
  }
  if (scale_source != "tps" && scale != 1.0) {
    curve.points *= scale;
    lm.points *= scale;
  }
  if (frame) frame->scale = scale;
  sp.scale = scale;
  note.scale = scale;
  note.scale_source = scale_source;

  // Landmarks given as outline indices.
  std::vector<int> outline_idx;
  if (!e.outline_landmarks.empty() && o.use_landmarks) {
    const Source is = split_source(e.outline_landmarks, e.base);
    const auto& sets = cache.index_sets(is.path);
    const std::string key = is.selector.empty() ? e.id : is.selector;
    auto it = sets.find(key);
    if (it == sets.end())
      throw InputError(is.path.string() + ": no outline landmarks for " + detail::quoted(key));
    outline_idx = it->second;
    for (size_t k = 0; k < outline_idx.size(); ++k)
      if (outline_idx[k] >= curve.size())
        throw InputError(is.path.string() + ": outline landmark " + std::to_string(k) +
                         " has point index " + std::to_string(outline_idx[k]) +
                         " but the outline has " + std::to_string(curve.size()) + " points");
  }

  // Clean, validate, orient.
  const Eigen::Index before = curve.size();
  const std::vector<int> map = normalize_outline(curve);
  note.removed_duplicate_points = static_cast<int>(before - curve.size());
  for (int& i : outline_idx) i = map[static_cast<size_t>(i)];
  validate_outline(curve, os.text, o.min_outline_points);
  if (orient_counter_clockwise(curve)) {
    sp.outline_reversed = true;
    note.reversed = true;
    for (int& i : outline_idx) i = reversed_index(i, static_cast<int>(curve.size()));
  }
  // Landmarks on the outline (dataset.boundary_landmarks): registration constraints, taken out
  // of the interior landmarks before these are checked (they would lie on the boundary).
  Points2 boundary(0, 2);
  if (!o.boundary_landmarks.empty() && o.use_landmarks) {
    const BoundaryLandmarkOptions& bo = o.boundary_landmarks;
    if (bo.outline_landmarks) {
      if (outline_idx.empty())
        throw InputError(
            "dataset.boundary_landmarks.outline_landmarks is set but the specimen has no "
            "outline_landmarks (manifest column)");
      boundary.resize(static_cast<Eigen::Index>(outline_idx.size()), 2);
      for (size_t k = 0; k < outline_idx.size(); ++k)
        boundary.row(static_cast<Eigen::Index>(k)) = curve.points.row(outline_idx[k]);
    }
    const std::vector<int> idx =
        expand_index_list(bo.landmarks, "dataset.boundary_landmarks.landmarks");
    const double len = perimeter(curve);
    std::vector<bool> on_outline(static_cast<size_t>(lm.size()), false);
    for (const int i : idx) {
      if (i >= lm.size())
        throw InputError(lm_where + ": dataset.boundary_landmarks.landmarks lists landmark index " +
                         std::to_string(i) + " but the specimen has " + std::to_string(lm.size()) +
                         " landmarks (indices are 0-based)");
      if (landmark_missing(lm, i) || !lm.points.row(i).allFinite())
        throw InputError(lm_where + ": boundary landmark index " + std::to_string(i) +
                         " is missing; registration needs every boundary landmark");
      const Vec2 p = lm.points.row(i).transpose();
      const double d = std::abs(signed_distance_to_outline(curve, p));
      if (d > bo.tolerance * len) {
        std::ostringstream msg;
        msg.precision(4);
        msg << lm_where << ": boundary landmark index " << i << " (" << p.x() << ", " << p.y()
            << ") is " << d << " from the outline (" << d / len
            << " of the perimeter), more than dataset.boundary_landmarks.tolerance = "
            << bo.tolerance;
        throw InputError(msg.str());
      }
      boundary.conservativeResize(boundary.rows() + 1, 2);
      boundary.row(boundary.rows() - 1) = p.transpose();
      on_outline[static_cast<size_t>(i)] = true;
    }
    if (!idx.empty()) {
      Landmarks interior;
      std::vector<Eigen::Index> keep;
      for (Eigen::Index i = 0; i < lm.size(); ++i)
        if (!on_outline[static_cast<size_t>(i)]) keep.push_back(i);
      interior.points.resize(static_cast<Eigen::Index>(keep.size()), 2);
      for (size_t k = 0; k < keep.size(); ++k) {
        interior.points.row(static_cast<Eigen::Index>(k)) = lm.points.row(keep[k]);
        interior.missing.push_back(landmark_missing(lm, keep[k]));
        if (!lm.names.empty()) interior.names.push_back(lm.names[static_cast<size_t>(keep[k])]);
      }
      lm = std::move(interior);
    }
  }
  // Every landmark is a fixed vertex of the mesh and a constraint of each map: a limit keeps
  // a mistaken file (a whole outline given as landmarks) from hours of meshing.
  if (const Eigen::Index limit = max_landmarks(); lm.size() > limit)
    throw InputError(lm_where + ": " + std::to_string(lm.size()) +
                     " landmarks, more than the limit of " + std::to_string(limit) +
                     " (set FDAQC_MAX_LANDMARKS to raise it)");
  try {
    note.adjustments = check_landmarks(curve, lm, lm_where, o.landmarks);
  } catch (const InputError& error) {
    // Far outside a traced outline, the tracing is the likelier culprit than the landmarks.
    const std::string what = error.what();
    if (ok == Kind::kImage && what.find("lies outside the outline") != std::string::npos)
      throw InputError(
          what + "; the outline traced from " + os.path.filename().string() +
          " may be wrong: draw it with fdaqc inspect, and try an image preset (a `preset` "
          "manifest column or dataset.loading.image.preset: " +
          std::string(o.image.preset == "none" && e.preset.empty() ? "bee_wing for wing images"
                                                                   : "another one") +
          ") or dataset.loading.image.threshold / polarity");
    throw;
  }

  sp.outline = std::move(curve);
  sp.landmarks = std::move(lm);
  sp.outline_landmark_indices = std::move(outline_idx);
  sp.boundary_landmarks = std::move(boundary);
  sp.frame = frame;
  return sp;
}

/// Largest number of landmarks per specimen (docs/reliability.md): 10,000 by default, the
/// environment variable FDAQC_MAX_LANDMARKS overrides it.
Eigen::Index max_landmarks() {
  if (const char* v = std::getenv("FDAQC_MAX_LANDMARKS")) {
    char* end = nullptr;
    const long long n = std::strtoll(v, &end, 10);
    if (end != v && *end == '\0' && n > 0) return static_cast<Eigen::Index>(n);
  }
  return 10000;
}

/// Re-throws an fdaqc error with a prefix, keeping its type.
[[noreturn]] void rethrow_with(const std::string& prefix) {
  try {
    throw;
  } catch (const InputError& e) {
    throw InputError(prefix + e.what());
  } catch (const IOError& e) {
    throw IOError(prefix + e.what());
  } catch (const ConfigError& e) {
    throw ConfigError(prefix + e.what());
  } catch (const Error& e) {
    throw InputError(prefix + e.what());
  }
}

const std::vector<std::string>& manifest_columns() {
  static const std::vector<std::string> c = {"id",    "outline", "landmarks",        "label",
                                             "scale", "preset",  "outline_landmarks"};
  return c;
}

struct Manifest {
  CsvTable table;
  std::map<std::string, int> column;  ///< manifest column name -> index
  std::vector<int> covariates;        ///< indices of the other columns
  int label = -1;                     ///< column of the group label (label_column), -1 = none
};

Manifest read_manifest(const fs::path& path, const std::string& label_column) {
  Manifest m{read_csv(path, CsvHeader::kYes), {}, {}, -1};
  const CsvTable& t = m.table;
  if (!t.has_header()) throw InputError(path.string() + ": empty manifest");
  if (t.delimiter != ',' && t.delimiter != ';' && t.delimiter != '\t')
    throw InputError(detail::at_line(t.file, t.header_line) +
                     ": the header has no ',', ';' or tab between its columns (expected e.g. "
                     "id,outline,landmarks,label)");
  for (size_t c = 0; c < t.header.size(); ++c) {
    const std::string name = detail::lower(t.header[c]);
    if (name.empty())
      throw InputError(detail::at_line(t.file, t.header_line) + ": column " +
                       std::to_string(c + 1) +
                       " has no name (R's write.csv row names? write the file with row.names = "
                       "FALSE, or name the column)");
    bool known = false;
    for (const auto& k : manifest_columns()) known |= k == name;
    if (!known) m.covariates.push_back(static_cast<int>(c));
    if (!m.column.emplace(name, static_cast<int>(c)).second)
      throw InputError(detail::at_line(t.file, t.header_line) + ": column " +
                       detail::quoted(t.header[c]) + " appears twice");
  }
  if (auto it = m.column.find(detail::lower(label_column)); it != m.column.end())
    m.label = it->second;
  else if (!detail::iequals(label_column, "label"))
    throw InputError(detail::at_line(t.file, t.header_line) + ": dataset.label_column " +
                     detail::quoted(label_column) + " is not a column of the manifest (columns: " +
                     config::join_choices(t.header) + ")");
  for (const char* required : {"id", "outline"})
    if (!m.column.count(required))
      throw InputError(detail::at_line(t.file, t.header_line) + ": manifest has no '" + required +
                       "' column (columns: id,outline[,landmarks,label,scale,"
                       "outline_landmarks])");
  return m;
}

Entry entry_of(const Manifest& m, const CsvRow& row, const fs::path& base) {
  if (row.fields.size() != m.table.header.size())
    throw InputError(m.table.where(row) + ": expected " + std::to_string(m.table.header.size()) +
                     " columns, got " + std::to_string(row.fields.size()));
  auto get = [&](const char* name) {
    auto it = m.column.find(name);
    return it == m.column.end() ? std::string() : row.fields[static_cast<size_t>(it->second)];
  };
  Entry e{get("id"),     get("outline"), get("landmarks"),
          get("label"),  get("scale"),   get("outline_landmarks"),
          get("preset"), base,           {}};
  e.label = m.label >= 0 ? row.fields[static_cast<size_t>(m.label)] : std::string();
  for (int c : m.covariates)
    e.covariates.emplace_back(m.table.header[static_cast<size_t>(c)],
                              row.fields[static_cast<size_t>(c)]);
  if (e.id.empty()) throw InputError(m.table.where(row) + ": empty id");
  return e;
}

bool is_manifest(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  const CsvTable t = read_csv(path, CsvHeader::kYes);
  return t.column("id") >= 0 && t.column("outline") >= 0;
}

std::string prefix_of(const CsvTable& t, const CsvRow& row, const std::string& id) {
  return t.where(row) + ": specimen '" + id + "': ";
}

}  // namespace

std::vector<int> expand_index_list(const std::vector<std::string>& entries,
                                   const std::string& key) {
  std::vector<int> out;
  auto index = [&](const std::string& text, const std::string& entry) {
    double v = 0.0;
    if (!detail::parse_double(text, v) || v < 0 || v != std::floor(v) || v > 1e7)
      throw ConfigError(key + ": " + detail::quoted(entry) +
                        " is not a 0-based index or a range a-b (e.g. [0, 19-35, 11])");
    return static_cast<int>(v);
  };
  for (const std::string& raw : entries) {
    const std::string entry(detail::trim(raw));
    const size_t dash = entry.find('-', 1);
    if (dash == std::string::npos) {
      out.push_back(index(entry, entry));
      continue;
    }
    const int a = index(std::string(detail::trim(entry.substr(0, dash))), entry);
    const int b = index(std::string(detail::trim(entry.substr(dash + 1))), entry);
    if (b < a)
      throw ConfigError(key + ": range " + detail::quoted(entry) + " runs backwards (write " +
                        std::to_string(b) + "-" + std::to_string(a) + " and reverse the order)");
    for (int i = a; i <= b; ++i) out.push_back(i);
  }
  std::vector<int> sorted = out;
  std::sort(sorted.begin(), sorted.end());
  for (size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k] == sorted[k - 1])
      throw ConfigError(key + ": landmark index " + std::to_string(sorted[k]) + " is listed twice");
  return out;
}

std::string SpecimenLoadNote::summary() const {
  std::ostringstream s;
  s << id << ": " << source;
  if (image) s << " [" << image->summary() << "]";
  if (reversed) s << ", outline reversed to CCW";
  if (removed_duplicate_points)
    s << ", " << removed_duplicate_points << " duplicate points removed";
  if (scale_source != "none") s << ", scale " << scale << " per px (" << scale_source << ")";
  for (const auto& a : adjustments)
    s << ", landmark " << a.landmark << " "
      << (a.action == "boundary" ? "snapped to the outline" : "moved inside") << " (was "
      << a.distance << " from it)";
  return s.str();
}

std::vector<std::string> DatasetReport::lines() const {
  std::vector<std::string> out;
  for (const auto& n : specimens) out.push_back(n.summary());
  return out;
}

std::vector<Specimen> load_dataset(const fs::path& manifest, const DatasetOptions& options,
                                   DatasetReport* report) {
  config::validate_options(options);
  const Manifest m = read_manifest(manifest, options.label_column);
  if (m.table.rows.empty()) throw InputError(manifest.string() + ": manifest has no specimens");
  const fs::path base = manifest.parent_path();
  Cache cache{options, {}, {}, {}, {}, {}, {}};
  std::vector<Specimen> out;
  std::vector<int> lines;
  std::vector<SpecimenLoadNote> notes;
  std::map<std::string, int> seen;
  for (const CsvRow& row : m.table.rows) {
    const Entry e = entry_of(m, row, base);
    auto [it, fresh] = seen.emplace(e.id, row.line);
    if (!fresh)
      throw InputError(m.table.where(row) + ": duplicate id " + detail::quoted(e.id) +
                       " (first at line " + std::to_string(it->second) + ")");
    SpecimenLoadNote note;
    try {
      out.push_back(load_entry(e, cache, note));
    } catch (const Error&) {
      rethrow_with(prefix_of(m.table, row, e.id));
    }
    lines.push_back(row.line);
    notes.push_back(std::move(note));
    // Landmark counts must agree (the QC map pairs landmark k with landmark k).
    const Specimen& first = out.front();
    const Specimen& s = out.back();
    if (s.landmarks.size() != first.landmarks.size())
      throw InputError(prefix_of(m.table, row, e.id) + "has " + std::to_string(s.landmarks.size()) +
                       " landmarks but specimen '" + first.id + "' (line " +
                       std::to_string(lines.front()) + ") has " +
                       std::to_string(first.landmarks.size()));
    if (s.outline_landmark_indices.size() != first.outline_landmark_indices.size())
      throw InputError(prefix_of(m.table, row, e.id) + "has " +
                       std::to_string(s.outline_landmark_indices.size()) +
                       " outline landmarks but specimen '" + first.id + "' (line " +
                       std::to_string(lines.front()) + ") has " +
                       std::to_string(first.outline_landmark_indices.size()));
    if (s.boundary_landmarks.rows() != first.boundary_landmarks.rows())
      throw InputError(prefix_of(m.table, row, e.id) + "has " +
                       std::to_string(s.boundary_landmarks.rows()) +
                       " boundary landmarks but specimen '" + first.id + "' (line " +
                       std::to_string(lines.front()) + ") has " +
                       std::to_string(first.boundary_landmarks.rows()));
  }
  if (options.mixed_units == "error") {
    // All specimens scaled (by any source), or all in raw pixel/file units.
    std::optional<size_t> scaled, unscaled;
    for (size_t i = 0; i < out.size(); ++i) {
      const bool has_scale = notes[i].scale_source != "none";
      if (has_scale && !scaled) scaled = i;
      if (!has_scale && !unscaled) unscaled = i;
    }
    if (scaled && unscaled)
      throw InputError(manifest.string() + ": mixed units: specimen '" + out[*scaled].id +
                       "' (line " + std::to_string(lines[*scaled]) + ") has a scale of " +
                       std::to_string(out[*scaled].scale) + " per pixel (" +
                       notes[*scaled].scale_source + ") but specimen '" + out[*unscaled].id +
                       "' (line " + std::to_string(lines[*unscaled]) +
                       ") has none; give a scale for every row, or set "
                       "dataset.loading.image_resolution: ignore, or dataset.loading.mixed_units: "
                       "allow");
  }
  if (report) {
    report->manifest = manifest.string();
    report->specimens = std::move(notes);
  }
  return out;
}

Specimen load_specimen(const std::string& spec, const DatasetOptions& options,
                       SpecimenLoadNote* note) {
  config::validate_options(options);
  Cache cache{options, {}, {}, {}, {}, {}, {}};
  SpecimenLoadNote local;
  SpecimenLoadNote& n = note ? *note : local;
  const Source s = split_source(spec, "");
  if (kind_of(s.path, "specimen") == Kind::kCsv && is_manifest(s.path)) {
    if (s.selector.empty())
      throw InputError(s.path.string() +
                       ": a manifest holds many specimens; name one "
                       "(manifest.csv#id)");
    const Manifest m = read_manifest(s.path, options.label_column);
    for (const CsvRow& row : m.table.rows) {
      const Entry e = entry_of(m, row, s.path.parent_path());
      if (e.id != s.selector) continue;
      try {
        return load_entry(e, cache, n);
      } catch (const Error&) {
        rethrow_with(prefix_of(m.table, row, e.id));
      }
    }
    throw InputError(s.path.string() + ": no specimen with id " + detail::quoted(s.selector));
  }
  Entry e;
  e.outline = spec;
  e.id = s.selector.empty() ? s.path.stem().string() : s.selector;
  // IdentiFly/DrawWing files are named <id>.dw.png.
  if (s.selector.empty() && e.id.size() > 3 && e.id.compare(e.id.size() - 3, 3, ".dw") == 0)
    e.id.resize(e.id.size() - 3);
  const Kind k = kind_of(s.path, "specimen");
  if (k == Kind::kImage && detail::extension_of(s.path) == "png" && cache.identifly_of(s.path))
    e.landmarks = "identifly";
  if (k == Kind::kTps) {
    e.landmarks = spec;  // the LM= block of the same record
    if (!s.selector.empty()) {
      // Prefer the record's own ID for the specimen id.
      const auto& rec = find_tps_record(cache.tps_records(s.path), s.selector, s.path.string());
      if (!rec.id.empty()) e.id = rec.id;
    }
  }
  try {
    return load_entry(e, cache, n);
  } catch (const Error& error) {
    // A message that already starts with the file is not prefixed twice ("a.csv: a.csv: ...").
    if (std::string_view(error.what()).rfind(spec, 0) == 0) throw;
    rethrow_with(spec + ": ");
  }
}

}  // namespace fdaqc::io
