#include "fdaqc/io/image.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "io_util.h"

namespace fdaqc::io {

GreyImage read_grey_image(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IOError(path.string() + ": file not found");
  if (std::filesystem::is_directory(path, ec))
    throw IOError(path.string() + ": is a directory, expected an image file");
  cv::Mat grey;
  try {
    grey = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    throw IOError(path.string() + ": cannot decode image (" + e.what() + ")");
  }
  if (grey.empty())
    throw IOError(path.string() + ": not a readable image (unknown format or corrupt file)");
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
  // Encode in memory, then write atomically (SPEC §8); the format follows the extension.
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
