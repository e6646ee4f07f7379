#pragma once
// Landmarks stored inside IdentiFly/DrawWing wing images (`*.dw.png`): a PNG text chunk with
// the key `IdentiFly` and a value such as
//   landmarks:218 144 236 146 ... 89 73;resolution:94488.000000;
// (pixel coordinates, origin top-left, y down; resolution in pixels per metre, optional).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fdaqc/core/types.h"

namespace fdaqc::io {

/// The text chunks (tEXt, zTXt, iTXt) of a PNG file, in file order, as (key, text) pairs,
/// together with the image size.
struct PngText {
  int width = 0;
  int height = 0;
  std::vector<std::pair<std::string, std::string>> entries;
};

/// Reads every text chunk of a PNG (also those after the image data) with libpng.
/// Throws IOError naming the file if it cannot be opened, is not a PNG or is corrupt.
PngText read_png_text(const std::filesystem::path& path);

/// The parsed IdentiFly chunk.
struct IdentiFlyData {
  Points2 landmarks;                          ///< #L by 2, pixel coordinates, y down
  std::optional<double> resolution_px_per_m;  ///< `resolution:` if present and > 0
  std::map<std::string, std::string> fields;  ///< every key:value of the chunk, raw
  int width = 0;                              ///< image size (0 when parsed from text only)
  int height = 0;
};

/// Parses the chunk text `landmarks:x1 y1 x2 y2 ...;resolution:r;` (fields separated by ';',
/// key and value by ':', order free). `what` names the source in messages.
/// Throws InputError "<what>: ..." if there is no landmarks field, a value is not a finite
/// number, the count of values is odd, or the resolution is not a positive number.
IdentiFlyData parse_identifly(const std::string& text, const std::string& what);

/// Reads the `IdentiFly` chunk of a PNG. Throws IOError as read_png_text(); InputError naming
/// the file if it has no such chunk or the chunk is malformed.
IdentiFlyData read_identifly(const std::filesystem::path& path);

/// True if the file is a PNG with an `IdentiFly` text chunk (never throws for a missing or
/// unreadable file: returns false).
bool has_identifly(const std::filesystem::path& path);

}  // namespace fdaqc::io
