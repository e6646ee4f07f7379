#include "fdaqc/io/identifly.h"

#include <png.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "fdaqc/core/errors.h"
#include "io_util.h"

namespace fdaqc::io {

namespace {

// libpng reports errors by longjmp. The function that calls setjmp holds only trivially
// destructible locals, and the callbacks copy the message into caller-owned storage before
// jumping, so no C++ destructor is skipped.
struct PngErrorSink {
  char message[256] = {0};
};

void on_png_error(png_structp png, png_const_charp msg) {
  auto* sink = static_cast<PngErrorSink*>(png_get_error_ptr(png));
  if (sink) std::snprintf(sink->message, sizeof sink->message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// Largest ancillary chunk (text, ICC profile, ...) read; 16 MB.
constexpr png_alloc_size_t kMaxPngChunkBytes = 16u << 20;

/// Returns false on a libpng error (message in sink). Fills `out` on success. Throws
/// InputError (naming `path`) for an image larger than the decoded-pixel limit.
bool read_png_text_impl(std::FILE* fp, const std::filesystem::path& path, PngErrorSink* sink,
                        PngText* out) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, sink, on_png_error, on_png_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return false;
  }
  // The row buffer outlives the setjmp below, so libpng's longjmp cannot leak it.
  std::vector<png_byte> row;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, fp);
  png_set_chunk_malloc_max(png, kMaxPngChunkBytes);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  out->width = static_cast<int>(width);
  out->height = static_cast<int>(height);
  // Only the text chunks are wanted, but those after IDAT are reached only by reading the
  // image data through. It is read one row at a time into one buffer: a 4 KB file whose
  // header claims 16000 x 16000 pixels made png_read_png allocate 2 GB for the whole image.
  bool too_large = false;
  try {
    detail::check_pixel_count(path, width, height);
  } catch (const InputError&) {
    too_large = true;
  }
  if (too_large) {
    png_destroy_read_struct(&png, &info, nullptr);
    detail::check_pixel_count(path, width, height);  // throws, outside libpng's jump buffer
  }
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  row.resize(png_get_rowbytes(png, info));
  for (int pass = 0; pass < passes; ++pass)
    for (png_uint_32 y = 0; y < height; ++y) png_read_row(png, row.data(), nullptr);
  png_read_end(png, info);
  png_textp text = nullptr;
  int n = 0;
  png_get_text(png, info, &text, &n);
  for (int i = 0; i < n; ++i) {
    const char* key = text[i].key ? text[i].key : "";
    const char* value = text[i].text ? text[i].text : "";
    const size_t length = text[i].compression == PNG_ITXT_COMPRESSION_NONE ||
                                  text[i].compression == PNG_ITXT_COMPRESSION_zTXt
                              ? text[i].itxt_length
                              : text[i].text_length;
    out->entries.emplace_back(key, std::string(value, length ? length : std::strlen(value)));
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

/// Walks the chunk headers (PNG: 4-byte length, 4-byte type, data, 4-byte CRC) and throws
/// IOError if a chunk runs past the end of the file. A truncated 4 KB file announcing a
/// 1.6 GB zTXt chunk made libpng reserve 1.5 GB and read for seconds before failing (a fuzzer
/// finding); its own chunk-size limit only warns and reads on.
void check_png_chunks(std::FILE* fp, const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return;  // libpng reports what is wrong with the file
  std::uint64_t at = 8;
  while (at + 8 <= size) {
    unsigned char head[8] = {0};
    if (std::fseek(fp, static_cast<long>(at), SEEK_SET) != 0 || std::fread(head, 1, 8, fp) != 8)
      break;
    const std::uint64_t length = (std::uint64_t{head[0]} << 24) | (std::uint64_t{head[1]} << 16) |
                                 (std::uint64_t{head[2]} << 8) | std::uint64_t{head[3]};
    std::string type(reinterpret_cast<const char*>(head + 4), 4);
    for (char& c : type)
      if (!std::isalpha(static_cast<unsigned char>(c))) c = '?';
    if (at + 12 + length > size)
      throw IOError(path.string() + ": corrupt PNG (chunk '" + type + "' at byte " +
                    std::to_string(at) + " announces " + std::to_string(length) +
                    " bytes; the file ends after " + std::to_string(size - at - 8) + ")");
    if (type == "IEND") break;
    at += 12 + length;
  }
  std::rewind(fp);
}

}  // namespace

PngText read_png_text(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IOError(path.string() + ": file not found");
  std::FILE* fp = std::fopen(path.c_str(), "rb");
  if (!fp) throw IOError(path.string() + ": cannot open for reading");
  unsigned char signature[8] = {0};
  const size_t got = std::fread(signature, 1, 8, fp);
  if (got != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    std::fclose(fp);
    throw IOError(path.string() + ": not a PNG file");
  }
  try {
    check_png_chunks(fp, path);
  } catch (...) {
    std::fclose(fp);
    throw;
  }
  PngErrorSink sink;
  PngText out;
  bool ok = false;
  try {
    ok = read_png_text_impl(fp, path, &sink, &out);
  } catch (...) {
    std::fclose(fp);
    throw;
  }
  std::fclose(fp);
  if (!ok)
    throw IOError(path.string() + ": corrupt PNG (" +
                  (sink.message[0] ? std::string(sink.message) : std::string("libpng failed")) +
                  ")");
  return out;
}

IdentiFlyData parse_identifly(const std::string& text, const std::string& what) {
  IdentiFlyData data;
  std::string_view rest = text;
  while (!rest.empty()) {
    const size_t semi = rest.find(';');
    const std::string_view item = detail::trim(rest.substr(0, semi));
    rest = semi == std::string_view::npos ? std::string_view() : rest.substr(semi + 1);
    if (item.empty()) continue;
    const size_t colon = item.find(':');
    if (colon == std::string_view::npos)
      throw InputError(what + ": IdentiFly chunk field " + detail::quoted(item) +
                       " has no ':' (expected key:value)");
    data.fields[detail::lower(detail::trim(item.substr(0, colon)))] =
        std::string(detail::trim(item.substr(colon + 1)));
  }
  auto it = data.fields.find("landmarks");
  if (it == data.fields.end())
    throw InputError(what + ": IdentiFly chunk has no 'landmarks:' field");
  std::vector<double> values;
  for (auto piece : detail::split_whitespace(it->second)) {
    double v = 0.0;
    if (!detail::parse_double(piece, v) || !std::isfinite(v))
      throw InputError(what + ": IdentiFly landmark value " + detail::quoted(piece) +
                       " is not a finite number");
    values.push_back(v);
  }
  if (values.size() % 2 != 0)
    throw InputError(what + ": IdentiFly chunk has an odd number (" +
                     std::to_string(values.size()) + ") of landmark coordinates");
  data.landmarks.resize(static_cast<Eigen::Index>(values.size() / 2), 2);
  for (size_t k = 0; k < values.size() / 2; ++k) {
    data.landmarks(static_cast<Eigen::Index>(k), 0) = values[2 * k];
    data.landmarks(static_cast<Eigen::Index>(k), 1) = values[2 * k + 1];
  }
  auto res = data.fields.find("resolution");
  if (res != data.fields.end() && !res->second.empty()) {
    double r = 0.0;
    if (!detail::parse_double(res->second, r) || !std::isfinite(r) || r < 0.0)
      throw InputError(what + ": IdentiFly resolution " + detail::quoted(res->second) +
                       " is not a non-negative number (pixels per metre)");
    // 0 is what DrawWing writes when the resolution is unknown.
    if (r > 0.0) data.resolution_px_per_m = r;
  }
  return data;
}

IdentiFlyData read_identifly(const std::filesystem::path& path) {
  const PngText png = read_png_text(path);
  for (const auto& [key, text] : png.entries) {
    if (key == "IdentiFly") {
      IdentiFlyData data = parse_identifly(text, path.string());
      data.width = png.width;
      data.height = png.height;
      return data;
    }
  }
  throw InputError(path.string() + ": PNG has no 'IdentiFly' text chunk (no embedded landmarks)");
}

bool has_identifly(const std::filesystem::path& path) {
  try {
    for (const auto& [key, text] : read_png_text(path).entries)
      if (key == "IdentiFly") return true;
  } catch (const Error&) {
  }
  return false;
}

}  // namespace fdaqc::io
