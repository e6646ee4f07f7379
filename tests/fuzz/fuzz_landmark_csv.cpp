// libFuzzer target: landmark CSV files and outline-landmark index files (io/landmark_csv.h).
#include "fdaqc/io/landmark_csv.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = fdaqc::fuzz::input_file(data, size, ".csv");
  fdaqc::fuzz::run([&] { (void)fdaqc::io::read_landmarks_csv(path); });
  return fdaqc::fuzz::run([&] { (void)fdaqc::io::read_outline_landmark_indices_csv(path); });
}
