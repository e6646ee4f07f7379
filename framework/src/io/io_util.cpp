#include "io_util.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "fdaqc/core/errors.h"
#include "fdaqc/core/text.h"

namespace fdaqc::io::detail {

std::string_view trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

bool parse_double(std::string_view s, double& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  // from_chars is locale-independent (a decimal comma never parses), unlike strtod.
  const std::string l = lower(s);
  if (l == "nan" || l == "-nan") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (l == "inf" || l == "infinity") {
    out = std::numeric_limits<double>::infinity();
    return true;
  }
  if (l == "-inf" || l == "-infinity") {
    out = -std::numeric_limits<double>::infinity();
    return true;
  }
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return false;
  out = v;
  return true;
}

bool parse_int(std::string_view s, int& out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  int v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return false;
  out = v;
  return true;
}

std::vector<std::string_view> split_whitespace(std::string_view s, bool commas) {
  std::vector<std::string_view> out;
  size_t i = 0;
  auto is_sep = [&](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || (commas && c == ',');
  };
  while (i < s.size()) {
    while (i < s.size() && is_sep(s[i])) ++i;
    const size_t b = i;
    while (i < s.size() && !is_sep(s[i])) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

std::string at_line(const std::string& file, int line) { return file + ":" + std::to_string(line); }

std::string read_text_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IOError(path.string() + ": file not found");
  if (std::filesystem::is_directory(path, ec))
    throw IOError(path.string() + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IOError(path.string() + ": cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IOError(path.string() + ": read error");
  std::string text = s.str();
  require_utf8(text, path.string());
  return text;
}

std::string extension_of(const std::filesystem::path& path) {
  std::string e = path.extension().string();
  if (!e.empty() && e.front() == '.') e.erase(0, 1);
  return lower(e);
}

std::string quoted(std::string_view s) { return "'" + excerpt(s, 80) + "'"; }

}  // namespace fdaqc::io::detail
