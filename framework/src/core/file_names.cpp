// Safe file names from user text (core/file_names.h).
#include "fdaqc/core/file_names.h"

#include <cctype>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <map>
#include <vector>

#include "fdaqc/core/errors.h"

namespace fdaqc {

namespace {

constexpr size_t kMaxBytes = 150;

// Length of the valid UTF-8 sequence of a non-ASCII character at s[i] (2..4), or 0.
size_t utf8_sequence(const std::string& s, size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  size_t len = 0;
  std::uint32_t cp = 0;
  if (c >= 0xC2 && c <= 0xDF)
    len = 2, cp = c & 0x1F;
  else if (c >= 0xE0 && c <= 0xEF)
    len = 3, cp = c & 0x0F;
  else if (c >= 0xF0 && c <= 0xF4)
    len = 4, cp = c & 0x07;
  else
    return 0;
  if (i + len > s.size()) return 0;
  for (size_t k = 1; k < len; ++k) {
    const auto d = static_cast<unsigned char>(s[i + k]);
    if ((d & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (d & 0x3F);
  }
  if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
      (cp >= 0xD800 && cp <= 0xDFFF))
    return 0;
  // C1 controls and the bidirectional overrides would make names that display misleadingly.
  if (cp < 0xA0 || (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069)) return 0;
  return len;
}

bool plain(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
         c == '+';
}

void encode(std::string& out, unsigned char c) {
  char buf[4];
  std::snprintf(buf, sizeof buf, "%%%02X", c);
  out += buf;
}

bool reserved_device(const std::string& name) {
  std::string stem = name.substr(0, name.find('.'));
  for (char& c : stem) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (stem == "CON" || stem == "PRN" || stem == "AUX" || stem == "NUL") return true;
  return stem.size() == 4 && (stem.rfind("COM", 0) == 0 || stem.rfind("LPT", 0) == 0) &&
         stem[3] >= '0' && stem[3] <= '9';
}

std::string fnv_hex(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

std::string fold_case(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::string safe_file_name(const std::string& name) {
  if (name.empty()) return "%00";
  std::string out;
  std::vector<size_t> boundaries;  // character starts in `out`
  for (size_t i = 0; i < name.size();) {
    boundaries.push_back(out.size());
    const char c = name[i];
    if (plain(c) && !(i == 0 && c == '.')) {
      out += c;
      ++i;
    } else if (const size_t len =
                   static_cast<unsigned char>(c) >= 0x80 ? utf8_sequence(name, i) : 0) {
      out.append(name, i, len);
      i += len;
    } else {
      encode(out, static_cast<unsigned char>(c));
      ++i;
    }
  }
  if (reserved_device(out)) {
    const auto first = static_cast<unsigned char>(out[0]);
    out.erase(0, 1);
    std::string head;
    encode(head, first);
    out = head + out;
  }
  if (out.size() > kMaxBytes) {
    const std::string tail = "~" + fnv_hex(name);
    size_t cut = 0;
    for (size_t b : boundaries)
      if (b + tail.size() <= kMaxBytes) cut = b;
    out = out.substr(0, cut) + tail;
  }
  return out;
}

std::vector<std::string> safe_file_names(const std::vector<std::string>& names,
                                         const std::string& what) {
  std::vector<std::string> out;
  out.reserve(names.size());
  std::map<std::string, size_t> seen;
  for (size_t k = 0; k < names.size(); ++k) {
    out.push_back(safe_file_name(names[k]));
    const auto [it, inserted] = seen.emplace(fold_case(out.back()), k);
    if (!inserted)
      throw InputError(what + ": ids '" + names[it->second] + "' and '" + names[k] +
                       "' give the same file name '" + out.back() +
                       "' (file names ignore case on some systems); rename one of them");
  }
  return out;
}

}  // namespace fdaqc
