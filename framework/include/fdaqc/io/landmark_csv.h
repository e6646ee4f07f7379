#pragma once
// Landmark files in delimited text (docs/method.md §2): the wide format `id,x1,y1,x2,y2,...` (one
// specimen per row) and the long format `id,k,x,y` (one landmark per row), plus landmarks given
// as indices into an outline (`id,landmark_idx,point_idx`, as Momocs stores them).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "fdaqc/core/landmarks.h"
#include "fdaqc/core/options.h"

namespace fdaqc::io {

struct LandmarkCsvOptions {
  // Header name of the specimen id column; "" = the first of id_column_names() present, else
  // the first column.
  std::string id_column = "";
  // Numbering of landmark indices in the file (long format k, wide x<k>/y<k> headers):
  // "auto" = 0-based if the smallest index is 0, 1-based if it is 1; or "0" / "1".
  std::string index_base = "auto";

  template <class V>
  void visit(V& v) {
    v.field("id_column", id_column, "specimen id column (\"\" = auto)");
    v.choice("index_base", index_base, "numbering of landmark indices in the file",
             {"auto", "0", "1"});
  }
};

/// The landmarks of one specimen as read from a file, in the file's own coordinates.
struct NamedLandmarks {
  std::string id;
  Landmarks landmarks;  ///< missing values ("", NA, NaN, ?) give NaN rows flagged missing
  int line = 0;         ///< 1-based line where the specimen first appears
};

/// Reads every specimen of a landmark file. Layout:
/// - with a header: long if it has columns `x` and `y` (plus an optional index column k /
///   landmark / landmark_idx / lm / index; without one, landmarks are in row order); wide if
///   it has columns x<k>, y<k> (any other columns, e.g. country, are ignored);
/// - without a header: 4 columns = long `id,k,x,y`; an odd count >= 3 = wide `id,x1,y1,...`.
/// Throws IOError if unreadable; InputError naming file and line for a non-numeric or
/// non-finite value, a wrong column count, a duplicate specimen (wide) or landmark (long), a
/// gap in the landmark indices, or x<k> without y<k>.
std::vector<NamedLandmarks> read_landmarks_csv(const std::filesystem::path& path,
                                               const LandmarkCsvOptions& options = {});

/// The landmarks of specimen `id` (or of the only specimen when `id` is empty). Throws as
/// read_landmarks_csv() and InputError if the id is absent (or several specimens and no id).
NamedLandmarks read_landmark_csv(const std::filesystem::path& path, const std::string& id = "",
                                 const LandmarkCsvOptions& options = {});

/// Writes landmarks in the long format `id,k,x,y` with 0-based k and a header; missing
/// landmarks are written as NA. Atomic. Throws IOError naming the file.
void write_landmarks_csv(const std::filesystem::path& path,
                         const std::vector<NamedLandmarks>& specimens);

/// Reads landmarks given as outline point indices: a header with an id column (as
/// LandmarkCsvOptions), a point index column (point_idx / point / vertex / index) and an
/// optional order column (landmark_idx / landmark / k; default row order). Point indices are
/// 0-based (options.index_base "1" makes them 1-based). Returns id -> indices in landmark
/// order. Throws IOError if unreadable; InputError naming file and line for a missing column,
/// a non-integer or negative index, or a duplicate landmark.
std::map<std::string, std::vector<int>> read_outline_landmark_indices_csv(
    const std::filesystem::path& path, const LandmarkCsvOptions& options = {});

}  // namespace fdaqc::io
