// libFuzzer target: dataset manifests (io/dataset.h). Paths in the input are resolved next to
// the temporary file, so mostly the manifest's own rules are exercised.
#include "fdaqc/io/dataset.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fdaqc::fuzz::input_file(data, size, ".csv");
  return fdaqc::fuzz::run([&] { (void)fdaqc::io::load_dataset(path); });
}
