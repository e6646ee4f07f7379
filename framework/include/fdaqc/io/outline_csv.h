#pragma once
// Outline files in delimited text (docs/method.md §2): `x,y` per line for one shape, or the long
// format `id,x,y` for many shapes. An optional header names the columns; then the x and y columns
// are found by name and other columns (e.g. Momocs' `point_idx`) are ignored.
#include <filesystem>
#include <string>
#include <vector>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/options.h"

namespace fdaqc::io {

struct OutlineCsvOptions {
  // Header name of the id column of the long format; "" = the first of id_column_names()
  // present, else the first column when the file has three or more columns.
  std::string id_column = "";
  // Header names of the coordinate columns (case-insensitive); used only with a header.
  std::string x_column = "x";
  std::string y_column = "y";

  template <class V>
  void visit(V& v) {
    v.field("id_column", id_column, "id column of the long format (\"\" = auto)");
    v.field("x_column", x_column, "header name of the x column");
    v.field("y_column", y_column, "header name of the y column");
  }
};

/// One shape of an outline file. Points are exactly as in the file, in file order (a repeated
/// closing point or consecutive duplicates are kept; see normalize_outline() in
/// io/validation.h), in the file's own coordinates (no y flip, no scaling).
struct NamedOutline {
  std::string id;
  ClosedCurve curve;
  int first_line = 0;  ///< 1-based line of the shape's first point
};

/// Reads every shape of an outline file. Layout: without a header, 2 columns = `x,y` (one shape,
/// id = file stem), 3 columns = `id,x,y`; with a header, x/y columns by name and the id column
/// as in OutlineCsvOptions (none: one shape). A shape's rows must be contiguous.
/// Throws IOError if the file cannot be read; InputError naming file and line for a
/// non-numeric or non-finite coordinate, a wrong column count, a missing x/y column, an id whose
/// rows are split by another id, or a file without points.
std::vector<NamedOutline> read_outlines_csv(const std::filesystem::path& path,
                                            const OutlineCsvOptions& options = {});

/// Reads the one shape of a file (or the shape `id` of a long-format file when `id` is
/// non-empty). Throws as read_outlines_csv(), and InputError if the file holds several shapes
/// and no id is given, or if `id` is not in it (the message lists a few ids that are).
NamedOutline read_outline_csv(const std::filesystem::path& path, const std::string& id = "",
                              const OutlineCsvOptions& options = {});

/// Writes shapes in the long format `id,x,y` with a header (atomic: temporary file, then
/// rename). Throws IOError naming the file if it cannot be written.
void write_outlines_csv(const std::filesystem::path& path, const std::vector<NamedOutline>& shapes);

}  // namespace fdaqc::io
