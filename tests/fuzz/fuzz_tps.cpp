// libFuzzer target: TPS files (io/tps.h).
#include <sstream>

#include "fdaqc/io/tps.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fdaqc::fuzz::run([&] {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    const auto records = fdaqc::io::parse_tps(in, "fuzz.tps");
    (void)fdaqc::io::format_tps(records);
  });
}
