// Text at the boundary (core/text.h).
#include "fdaqc/core/text.h"

#include <cstdint>
#include <cstdio>

#include "fdaqc/core/errors.h"

namespace fdaqc {

namespace {

// Length of the valid UTF-8 sequence at text[i] (1..4), or 0 if it is invalid.
size_t sequence_length(std::string_view text, size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  if (c < 0x80) return 1;
  size_t len = 0;
  std::uint32_t cp = 0;
  if (c >= 0xC2 && c <= 0xDF) {
    len = 2;
    cp = c & 0x1Fu;
  } else if (c >= 0xE0 && c <= 0xEF) {
    len = 3;
    cp = c & 0x0Fu;
  } else if (c >= 0xF0 && c <= 0xF4) {
    len = 4;
    cp = c & 0x07u;
  } else {
    return 0;
  }
  if (i + len > text.size()) return 0;
  for (size_t k = 1; k < len; ++k) {
    const auto d = static_cast<unsigned char>(text[i + k]);
    if ((d & 0xC0u) != 0x80u) return 0;
    cp = (cp << 6) | (d & 0x3Fu);
  }
  if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
      (cp >= 0xD800 && cp <= 0xDFFF))
    return 0;
  return len;
}

}  // namespace

std::optional<size_t> first_invalid_utf8(std::string_view text) {
  for (size_t i = 0; i < text.size();) {
    const size_t len = sequence_length(text, i);
    if (len == 0) return i;
    i += len;
  }
  return std::nullopt;
}

void require_utf8(std::string_view text, const std::string& what) {
  const auto bad = first_invalid_utf8(text);
  if (!bad) return;
  size_t line = 1, line_start = 0;
  for (size_t k = 0; k < *bad; ++k)
    if (text[k] == '\n') ++line, line_start = k + 1;
  char byte[8];
  std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[*bad]));
  throw InputError(what + ":" + std::to_string(line) + ": not valid UTF-8 (byte " + byte +
                   " at column " + std::to_string(*bad - line_start + 1) + ", offset " +
                   std::to_string(*bad) + "); save it as UTF-8");
}

std::string excerpt(std::string_view text, size_t max_bytes) {
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    size_t len = sequence_length(text, i);
    if (len == 0) len = 1;
    if (out.size() + len > max_bytes) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (len == 1 && (c < 0x20 || c == 0x7F || c >= 0x80))
      out += '?';
    else
      out.append(text.substr(i, len));
    i += len;
  }
  return out;
}

}  // namespace fdaqc
