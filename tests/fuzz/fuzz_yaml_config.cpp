// libFuzzer target: the YAML run-config reader (config/run_config.h): parsing, strict keys,
// value conversion and error positions. Resolving the plugin slots is fuzz_run_config's job.
#include "fdaqc/config/run_config.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fdaqc::fuzz::run([&] {
    const std::string text(reinterpret_cast<const char*>(data), size);
    (void)fdaqc::parse_run_config(text, "fuzz.yaml", "/nonexistent", {});
  });
}
