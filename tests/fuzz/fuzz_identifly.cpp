// libFuzzer target: the IdentiFly chunk text (io/identifly.h) and the PNG text reader.
#include "fdaqc/io/identifly.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fdaqc::fuzz::run([&] {
    (void)fdaqc::io::parse_identifly(std::string(reinterpret_cast<const char*>(data), size),
                                     "fuzz");
  });
  const auto path = fdaqc::fuzz::input_file(data, size, ".png");
  return fdaqc::fuzz::run([&] { (void)fdaqc::io::read_png_text(path); });
}
