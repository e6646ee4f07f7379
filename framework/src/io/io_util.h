#pragma once
// Private helpers of the input layer: strict number parsing, keyword handling, "where" strings.
// Not installed; included only by framework/src/io/*.cpp.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fdaqc::io::detail {

/// Trims ASCII whitespace (and a trailing '\r') from both ends.
std::string_view trim(std::string_view s);
/// ASCII lower-case copy.
std::string lower(std::string_view s);
/// Case-insensitive ASCII equality.
bool iequals(std::string_view a, std::string_view b);

/// Parses the whole of `s` (after trimming) as a double; accepts a leading '+', "nan", "inf".
/// Returns false on anything else (empty, trailing characters, out of range).
bool parse_double(std::string_view s, double& out);
/// Parses the whole of `s` as a base-10 int.
bool parse_int(std::string_view s, int& out);

/// Splits on runs of spaces/tabs (and commas if `commas`), dropping empty pieces.
std::vector<std::string_view> split_whitespace(std::string_view s, bool commas = false);

/// "file:line" as editors print it (line is 1-based).
std::string at_line(const std::string& file, int line);

/// Reads a whole file; throws IOError naming it if it cannot be opened or read, InputError
/// (file:line, byte) if it is not valid UTF-8.
std::string read_text_file(const std::filesystem::path& path);

/// Lower-case extension without the dot ("png", "tps"); "" if none.
std::string extension_of(const std::filesystem::path& path);

/// Quoted for messages: 'text', cut to 80 bytes, control characters shown as '?'.
std::string quoted(std::string_view s);

/// Throws InputError naming `path` if a w x h image exceeds the decoded-pixel limit (1e8 by
/// default, FDAQC_MAX_IMAGE_PIXELS overrides it; docs/reliability.md). Defined in image.cpp.
void check_pixel_count(const std::filesystem::path& path, std::uint64_t w, std::uint64_t h);

}  // namespace fdaqc::io::detail
