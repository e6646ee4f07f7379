// libFuzzer target: outline CSV files (io/outline_csv.h), then the outline rules.
#include "fdaqc/core/closed_curve.h"
#include "fdaqc/io/outline_csv.h"
#include "fdaqc/io/validation.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fdaqc::fuzz::input_file(data, size, ".csv");
  return fdaqc::fuzz::run([&] {
    for (auto& shape : fdaqc::io::read_outlines_csv(path)) {
      fdaqc::io::normalize_outline(shape.curve);
      fdaqc::validate_outline(shape.curve, shape.id);
    }
  });
}
