#pragma once
// Grey images as plain buffers (no OpenCV type in public headers) and the pixel <-> specimen
// coordinate transform of docs/method.md §1: x = x_pixel · scale, y = ((height - 1) - y_pixel) ·
// scale.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "fdaqc/core/specimen.h"
#include "fdaqc/core/types.h"

namespace fdaqc::io {

/// An 8-bit single-channel image, row-major, origin top-left.
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width·height values, row y at [y·width, (y+1)·width)

  GreyImage() = default;
  GreyImage(int w, int h, std::uint8_t fill = 0)
      : width(w), height(h), pixels(static_cast<size_t>(w) * static_cast<size_t>(h), fill) {}
  std::uint8_t& at(int x, int y) { return pixels[static_cast<size_t>(y) * width + x]; }
  std::uint8_t at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
  bool empty() const { return width <= 0 || height <= 0; }
};

/// Reads any image OpenCV's imgcodecs can decode (PNG incl. palette, JPEG, TIFF, BMP, PGM, ...)
/// and converts it to 8-bit grey (colour by the usual luma weights; alpha ignored).
/// Throws IOError naming the file if it does not exist or cannot be decoded as an image.
GreyImage read_grey_image(const std::filesystem::path& path);

/// Writes an 8-bit grey image; the format follows the extension (.png, .jpg, .pgm, ...).
/// Throws IOError naming the file if it cannot be written.
void write_grey_image(const std::filesystem::path& path, const GreyImage& image);

/// True for extensions read as images by the loaders: png, jpg, jpeg, tif, tiff, bmp, pgm, pbm,
/// ppm, pnm, webp.
bool is_image_path(const std::filesystem::path& path);

/// Pixel (x right, y down) to specimen coordinates (y up, times frame.scale).
Vec2 pixel_to_specimen(const ImageFrame& frame, double x_pixel, double y_pixel);
/// Specimen coordinates back to pixels (the inverse of pixel_to_specimen()).
Vec2 specimen_to_pixel(const ImageFrame& frame, const Vec2& p);
/// Row-wise pixel_to_specimen() of #P by 2 pixel coordinates (NaN rows stay NaN).
Points2 pixels_to_specimen(const ImageFrame& frame, const Points2& pixels);

}  // namespace fdaqc::io
