// libFuzzer target: elliptic Fourier descriptor tables (io/efd.h), then their outlines.
#include "fdaqc/io/efd.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fdaqc::fuzz::input_file(data, size, ".csv");
  return fdaqc::fuzz::run([&] {
    for (const auto& record : fdaqc::io::read_efd_table(path))
      (void)fdaqc::io::efd_outline(record, 64);
  });
}
