#include "fdaqc/core/record_io.h"

#include <charconv>
#include <cmath>

namespace fdaqc {

std::string record_number(double value) {
  if (!std::isfinite(value)) return {};
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);  // shortest round trip
  return std::string(buf, res.ptr);
}

}  // namespace fdaqc
