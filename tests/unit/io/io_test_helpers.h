#pragma once
// Helpers for the input-layer tests: write small files into a temporary folder and check that
// an exception's message names what it must.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace fdaqc::test {

inline std::filesystem::path write_text(const std::filesystem::path& dir, const std::string& name,
                                        const std::string& text) {
  const auto p = dir / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

/// Runs `f`, requires it to throw `E`, and returns the message.
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("threw the wrong exception type: " << e.what());
  }
  FAIL("did not throw");
  return {};
}

}  // namespace fdaqc::test
