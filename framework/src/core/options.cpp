#include "fdaqc/core/options.h"

#include <algorithm>
#include <charconv>

namespace fdaqc::config {

bool Range::contains(double x) const {
  if (min_open ? !(x > min) : !(x >= min)) return false;
  if (max_open ? !(x < max) : !(x <= max)) return false;
  return true;
}

std::string shortest_double(double value) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

std::string Range::describe() const {
  return std::string(min_open ? "(" : "[") + shortest_double(min) + ", " + shortest_double(max) +
         (max_open ? ")" : "]");
}

std::string join_key(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

std::string join_choices(const std::vector<std::string>& choices) {
  std::string out;
  for (size_t i = 0; i < choices.size(); ++i) out += (i ? ", " : "") + choices[i];
  return out.empty() ? "(none)" : out;
}

void RangeChecker::choice(const char* name, std::string& value, const char*,
                          const std::vector<std::string>& choices) {
  if (std::find(choices.begin(), choices.end(), value) == choices.end())
    throw ConfigError(join_key(prefix_, name) + ": '" + value +
                      "' is not allowed; valid choices: " + join_choices(choices));
}

}  // namespace fdaqc::config
