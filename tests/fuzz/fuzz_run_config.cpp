// libFuzzer target: run configs (config/run_config.h) parsed and their plugin slots resolved
// against the built-in plugins (longer runs by hand; needs the whole framework).
#include "fdaqc/config/run_config.h"
#include "fdaqc/pipeline/resolve.h"
#include "fuzz_support.h"
#include "plugins/register_builtin.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return fdaqc::fuzz::run([&] {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const auto loaded = fdaqc::parse_run_config(text, "fuzz.yaml", "/nonexistent", {});
    (void)fdaqc::resolve_pipeline(loaded, fdaqc::builtin_registries());
  });
}
