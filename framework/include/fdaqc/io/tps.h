#pragma once
// TPS files (tpsDig grammar; what geomorph, Morpho and IdentiFly read and write), docs/method.md
// §2.
//
// A record starts at `LM=n` (or `LM3=n`) and holds n coordinate lines, then optionally
// `CURVES=c` followed by c blocks `POINTS=m` + m lines, `OUTLINES=o` followed by o such blocks,
// `RADII=r` followed by r lines, and the one-line fields IMAGE=, ID=, SCALE=, COMMENT=,
// VARIABLES= in any order. Keywords are case-insensitive and only the text before the first
// '=' is the keyword, so `IMAGE=LM=3.jpg` is an image name. `LM=0` is legal (outline-only
// records). Coordinates are y-up already. Unknown KEY=value lines are kept, not rejected.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fdaqc/core/landmarks.h"
#include "fdaqc/core/options.h"

namespace fdaqc::io {

struct TpsReadOptions {
  // Multiply all coordinates (landmarks, curves, outlines) by the record's SCALE= (units per
  // pixel) when it has one. The record remembers it (scale_applied) and write_tps() undoes it.
  bool apply_scale = true;
  // Which landmark coordinates mean "missing" (tpsDig writes -1 -1):
  // "negative" = either coordinate < 0; "minus_one" = exactly (-1, -1); "none".
  std::string missing = "negative";

  template <class V>
  void visit(V& v) {
    v.field("apply_scale", apply_scale, "multiply coordinates by SCALE= when present");
    v.choice("missing", missing, "landmark coordinates that mean missing",
             {"negative", "minus_one", "none"});
  }
};

/// One TPS record (one specimen).
struct TpsRecord {
  int index = 0;                           ///< 0-based position in the file
  int line = 0;                            ///< 1-based line of its LM= keyword
  int dimension = 2;                       ///< 2 for LM=, 3 for LM3=
  Landmarks landmarks;                     ///< #L x,y; missing ones are NaN and flagged
  Eigen::VectorXd z;                       ///< #L z coordinates of LM3= records, else empty
  std::vector<Points2> curves;             ///< CURVES= blocks, each #m by 2
  std::vector<Points2> outlines;           ///< OUTLINES= blocks, each #m by 2
  std::vector<std::vector<double>> radii;  ///< RADII= lines as read
  std::string image, id, comment, variables;
  std::optional<double> scale;  ///< SCALE= (units per pixel); empty for `SCALE=` or none
  bool scale_applied = false;   ///< coordinates were multiplied by *scale
  std::vector<std::pair<std::string, std::string>> other_fields;  ///< unknown KEY=value lines
};

/// Parses TPS text. `name` is used in messages. Throws InputError
/// "<name>: record <i> (line <l>): ..." (i is the 0-based record index, l the 1-based line) for:
/// a bad count (LM=abc, negative), fewer or more coordinate lines than announced, a coordinate
/// line with the wrong number of values, a non-numeric or non-finite value, POINTS= outside a
/// CURVES=/OUTLINES= block, a field given twice in a record, a bad SCALE= (not a positive
/// number), and anything but blank lines before the first LM=.
std::vector<TpsRecord> parse_tps(std::istream& in, const std::string& name,
                                 const TpsReadOptions& options = {});

/// Reads a TPS file (see parse_tps). Throws IOError if it cannot be read.
std::vector<TpsRecord> read_tps(const std::filesystem::path& path,
                                const TpsReadOptions& options = {});

/// The record named by `selector`: the record whose ID= equals it, else (if it is an integer)
/// the record at that 0-based index. Throws InputError naming `file` if there is none.
const TpsRecord& find_tps_record(const std::vector<TpsRecord>& records, const std::string& selector,
                                 const std::string& file);

/// Writes records in the tpsDig layout (LM=, coordinates, CURVES=/OUTLINES= blocks, RADII=,
/// IMAGE=, ID=, SCALE=, COMMENT=, VARIABLES=, other fields). Coordinates of records with
/// scale_applied are divided by their scale again, missing landmarks are written as -1 -1,
/// numbers use the shortest text that reads back to the same double. Atomic. Throws IOError
/// naming the file; InputError for a record whose z does not match its landmarks.
void write_tps(const std::filesystem::path& path, const std::vector<TpsRecord>& records);

/// The text write_tps() would write.
std::string format_tps(const std::vector<TpsRecord>& records);

}  // namespace fdaqc::io
