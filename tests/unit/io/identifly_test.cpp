// IdentiFly landmarks in *.dw.png text chunks (docs/method.md §2), checked against the
// landmarks.csv that was copied out of the same chunks.
#include <catch2/catch.hpp>

#include "../../test_support.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/identifly.h"
#include "fdaqc/io/landmark_csv.h"
#include "io_test_helpers.h"

using namespace fdaqc;
using namespace fdaqc::io;
using Catch::Matchers::Contains;
using fdaqc::test::message_of;

TEST_CASE("IdentiFly chunk equals landmarks.csv", "[io]") {
  const auto table = read_landmarks_csv(test::source_path("data/bee_wings/landmarks.csv"));
  int checked = 0;
  for (const char* file :
       {"AT-0001-031-003682-L.dw.png", "AT-0005-093-003727-R.dw.png", "AT-0010-158-003730-R.dw.png",
        "ES-0006-2095-3-f.dw.png", "ES-0017-2106-0.dw.png"}) {
    const auto data =
        read_identifly(test::source_path(std::string("data/bee_wings/images/") + file));
    const NamedLandmarks* row = nullptr;
    for (const auto& r : table)
      if (r.id == file) row = &r;
    REQUIRE(row);
    REQUIRE(data.landmarks.rows() == 19);
    CHECK(data.landmarks == row->landmarks.points);
    CHECK(data.width > 0);
    if (std::string(file).rfind("AT", 0) == 0) {
      REQUIRE(data.resolution_px_per_m);
      CHECK(*data.resolution_px_per_m == 94488.0);
    } else {
      CHECK_FALSE(data.resolution_px_per_m);  // the ES files give none
    }
    ++checked;
  }
  CHECK(checked == 5);
  const auto first =
      read_identifly(test::source_path("data/bee_wings/images/AT-0001-031-003682-L.dw.png"));
  CHECK(first.width == 906);
  CHECK(first.height == 320);
  CHECK(first.landmarks(2, 0) == 285);
  CHECK(first.landmarks(2, 1) == 63);
}

TEST_CASE("IdentiFly chunk text parsing", "[io]") {
  const auto d = parse_identifly("landmarks:1 2  3 4;resolution:0;other:x;", "w.png");
  CHECK(d.landmarks.rows() == 2);
  CHECK(d.landmarks(1, 1) == 4);
  CHECK_FALSE(d.resolution_px_per_m);  // 0 = unknown
  CHECK(d.fields.at("other") == "x");
  CHECK_THAT(message_of<InputError>([] { parse_identifly("resolution:5;", "w.png"); }),
             Contains("w.png") && Contains("no 'landmarks:'"));
  CHECK_THAT(message_of<InputError>([] { parse_identifly("landmarks:1 2 3;", "w.png"); }),
             Contains("w.png") && Contains("odd number (3)"));
  CHECK_THAT(message_of<InputError>([] { parse_identifly("landmarks:1 b;", "w.png"); }),
             Contains("w.png") && Contains("'b' is not a finite number"));
  CHECK_THAT(
      message_of<InputError>([] { parse_identifly("landmarks:1 2;resolution:-3", "w.png"); }),
      Contains("w.png") && Contains("resolution '-3'"));
  CHECK_THAT(message_of<InputError>([] { parse_identifly("landmarks 1 2", "w.png"); }),
             Contains("has no ':'"));
}

TEST_CASE("IdentiFly: files without the chunk, non-PNG and missing files", "[io]") {
  const auto plain = test::source_path("data/mpeg7/images/Bone-1.png");
  CHECK_FALSE(has_identifly(plain));
  CHECK_THAT(message_of<InputError>([&] { read_identifly(plain); }),
             Contains("Bone-1.png") && Contains("no 'IdentiFly' text chunk"));
  const auto jpeg = test::source_path("data/kew_leaves/images/27.jpg");
  CHECK_THAT(message_of<IOError>([&] { read_identifly(jpeg); }),
             Contains("27.jpg") && Contains("not a PNG"));
  CHECK_THAT(message_of<IOError>([] { read_png_text("/nonexistent/w.dw.png"); }),
             Contains("w.dw.png") && Contains("not found"));
  test::TempDir dir("io-png");
  // A PNG signature followed by garbage: libpng fails, the error is an IOError naming the file.
  const auto broken =
      test::write_text(dir.path(), "broken.png", std::string("\x89PNG\r\n\x1a\n", 8) + "garbage");
  CHECK_THAT(message_of<IOError>([&] { read_png_text(broken); }),
             Contains("broken.png") && Contains("corrupt PNG"));
  CHECK(has_identifly(test::source_path("data/bee_wings/images/ES-0017-2106-0.dw.png")));
}

TEST_CASE("IdentiFly: the text reader refuses huge claims before allocating for them", "[io]") {
  test::TempDir dir("io-png-big");
  // Signature and an IHDR (with its CRC-32) claiming 16000 x 16000 8-bit grey pixels.
  std::string png("\x89PNG\r\n\x1a\n", 8);
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\0\0\x3e\x80\0\0\x3e\x80\x08\0\0\0\0", 13);
  png += std::string("\x64\x15\x80\x02", 4);
  SECTION("a size over the pixel limit") {
    // An empty IDAT and IEND: the chunks are whole, the size alone is refused (the reader used
    // to decode the whole image to reach the text chunks after it).
    const auto big = test::write_text(dir.path(), "big.dw.png",
                                      png + std::string("\0\0\0\0IDAT\0\0\0\0", 12) +
                                          std::string("\0\0\0\0IEND\xae\x42\x60\x82", 12));
    CHECK_THAT(
        message_of<InputError>([&] { read_png_text(big); }),
        Contains("big.dw.png") && Contains("16000 x 16000") && Contains("more than the limit"));
  }
  SECTION("a chunk longer than the file") {
    // The fuzzer's finding: a truncated file announcing a 1.6 GB zTXt chunk made libpng reserve
    // 1.5 GB and read for seconds.
    const auto cut =
        test::write_text(dir.path(), "cut.dw.png", png + std::string("\x60\0\0\x8bzTXtabc", 11));
    CHECK_THAT(message_of<IOError>([&] { read_png_text(cut); }),
               Contains("cut.dw.png") && Contains("corrupt PNG (chunk 'zTXt' at byte 33") &&
                   Contains("announces 1610612875 bytes"));
  }
}
