#pragma once
// Text at the boundary (docs/reliability.md): every file fdaqc reads as text, every config and
// every command-line argument must be valid UTF-8, and what an error message quotes of a
// user's line is cut to a readable length.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace fdaqc {

/// Byte offset of the first byte of `text` that does not start or continue a valid UTF-8
/// sequence (overlong forms, surrogates and code points above U+10FFFF are invalid); nullopt if
/// the whole text is valid.
std::optional<size_t> first_invalid_utf8(std::string_view text);

/// Throws InputError "<what>:<line>: not valid UTF-8 (byte 0xXX at column C); ..." if `text` is
/// not valid UTF-8 (line and column 1-based, column counted in bytes).
void require_utf8(std::string_view text, const std::string& what);

/// `text` for an error message: at most `max_bytes` bytes (cut at a character boundary, "..."
/// appended), control characters shown as '?'.
std::string excerpt(std::string_view text, size_t max_bytes = 60);

}  // namespace fdaqc
