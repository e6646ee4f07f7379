#include "fdaqc/io/image.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "io_util.h"

namespace fdaqc::io {

namespace {

// Largest image decoded (docs/reliability.md): 1e8 pixels (e.g. 12000 x 8000) by default, the
// environment variable FDAQC_MAX_IMAGE_PIXELS overrides it. A 300 KB PNG can claim
// 16000 x 16000 pixels and decode to 2.5 GB.
std::uint64_t max_image_pixels() {
  if (const char* v = std::getenv("FDAQC_MAX_IMAGE_PIXELS")) {
    char* end = nullptr;
    const unsigned long long n = std::strtoull(v, &end, 10);
    if (end != v && *end == '\0' && n > 0) return n;
  }
  return 100000000ULL;
}

// A PNG's size from its IHDR chunk, checked before anything is decoded.
void check_png_header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[24] = {};
  if (!in.read(reinterpret_cast<char*>(b), sizeof b)) return;
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (std::memcmp(b, sig, 8) != 0 || std::memcmp(b + 12, "IHDR", 4) != 0) return;
  auto be32 = [&](int o) {
    return (std::uint64_t(b[o]) << 24) | (std::uint64_t(b[o + 1]) << 16) |
           (std::uint64_t(b[o + 2]) << 8) | std::uint64_t(b[o + 3]);
  };
  detail::check_pixel_count(path, be32(16), be32(20));
}

}  // namespace

namespace detail {

void check_pixel_count(const std::filesystem::path& path, std::uint64_t w, std::uint64_t h) {
  const std::uint64_t limit = max_image_pixels();
  if (w * h > limit)
    throw InputError(path.string() + ": image is " + std::to_string(w) + " x " + std::to_string(h) +
                     " = " + std::to_string(w * h) + " pixels, more than the limit of " +
                     std::to_string(limit) + " (set FDAQC_MAX_IMAGE_PIXELS to raise it)");
}

}  // namespace detail

GreyImage read_grey_image(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IOError(path.string() + ": file not found");
  if (std::filesystem::is_directory(path, ec))
    throw IOError(path.string() + ": is a directory, expected an image file");
  check_png_header(path);
  cv::Mat grey;
  try {
    grey = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    throw IOError(path.string() + ": cannot decode image (" + e.what() + ")");
  }
  if (grey.empty())
    throw IOError(path.string() + ": not a readable image (unknown format or corrupt file)");
  detail::check_pixel_count(path, static_cast<std::uint64_t>(grey.cols),
                            static_cast<std::uint64_t>(grey.rows));
  GreyImage out(grey.cols, grey.rows);
  for (int y = 0; y < grey.rows; ++y)
    std::copy(grey.ptr<std::uint8_t>(y), grey.ptr<std::uint8_t>(y) + grey.cols,
              out.pixels.begin() + static_cast<std::ptrdiff_t>(y) * grey.cols);
  return out;
}

void write_grey_image(const std::filesystem::path& path, const GreyImage& image) {
  if (image.empty() ||
      image.pixels.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height))
    throw IOError(path.string() + ": cannot write an empty or inconsistent image");
  const cv::Mat m(image.height, image.width, CV_8UC1,
                  const_cast<std::uint8_t*>(image.pixels.data()));
  // Encode in memory, then write atomically (docs/method.md §8); the format follows the extension.
  std::vector<std::uint8_t> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(path.extension().string(), m, bytes);
  } catch (const cv::Exception& e) {
    throw IOError(path.string() + ": cannot encode image (" + e.what() + ")");
  }
  if (!ok) throw IOError(path.string() + ": cannot encode image (unknown extension?)");
  write_file_atomic(path, std::string(bytes.begin(), bytes.end()));
}

bool is_image_path(const std::filesystem::path& path) {
  const std::string e = detail::extension_of(path);
  for (const char* x :
       {"png", "jpg", "jpeg", "tif", "tiff", "bmp", "pgm", "pbm", "ppm", "pnm", "webp"})
    if (e == x) return true;
  return false;
}

Vec2 pixel_to_specimen(const ImageFrame& frame, double x_pixel, double y_pixel) {
  return Vec2(x_pixel * frame.scale, ((frame.height - 1) - y_pixel) * frame.scale);
}

Vec2 specimen_to_pixel(const ImageFrame& frame, const Vec2& p) {
  return Vec2(p.x() / frame.scale, (frame.height - 1) - p.y() / frame.scale);
}

Points2 pixels_to_specimen(const ImageFrame& frame, const Points2& pixels) {
  Points2 out(pixels.rows(), 2);
  for (Eigen::Index i = 0; i < pixels.rows(); ++i)
    out.row(i) = pixel_to_specimen(frame, pixels(i, 0), pixels(i, 1)).transpose();
  return out;
}

}  // namespace fdaqc::io
