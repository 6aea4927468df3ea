#include "app/io/png_file.hpp"

#include <png.h>
#include <zlib.h>

#include <cerrno>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "app/io/atomic_file.hpp"
#include "app/io/error.hpp"

namespace runout::io {

namespace {

struct Failure {
  char message[256];
};

void on_error(png_structp p, png_const_charp msg) {
  auto* f = static_cast<Failure*>(png_get_error_ptr(p));
  std::snprintf(f->message, sizeof f->message, "%s", msg);
  std::longjmp(png_jmpbuf(p), 1);
}

void on_warning(png_structp, png_const_charp) {}

// The encoding, in a frame of plain C objects only: libpng reports errors by longjmp, which
// must not skip a destructor. row has room for one row of output pixels.
bool encode(std::FILE* file, const unsigned char* data, int width, int height, int stride, bool opaque,
            unsigned char* row, Failure* failure) {
  png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, failure, on_error, on_warning);
  if (p == nullptr) {
    std::snprintf(failure->message, sizeof failure->message, "libpng could not start");
    return false;
  }
  png_infop info = png_create_info_struct(p);
  if (info == nullptr) {
    png_destroy_write_struct(&p, nullptr);
    std::snprintf(failure->message, sizeof failure->message, "libpng could not start");
    return false;
  }
  if (setjmp(png_jmpbuf(p)) != 0) {  // on_error(): p and info are not changed after this
    png_destroy_write_struct(&p, &info);
    return false;
  }
  png_init_io(p, file);
  png_set_IHDR(p, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(p, Z_BEST_SPEED);
  png_set_filter(p, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_write_info(p, info);
  for (int y = 0; y < height; ++y) {
    const unsigned char* src = data + static_cast<std::ptrdiff_t>(y) * stride;
    unsigned char* o = row;
    for (int x = 0; x < width; ++x) {
      std::uint32_t px;  // native-endian 0xAARRGGBB, the colour premultiplied by alpha
      std::memcpy(&px, src + 4 * x, 4);
      unsigned a = px >> 24, r = (px >> 16) & 0xffu, g = (px >> 8) & 0xffu, b = px & 0xffu;
      if (opaque) {
        *o++ = static_cast<unsigned char>(r);
        *o++ = static_cast<unsigned char>(g);
        *o++ = static_cast<unsigned char>(b);
        continue;
      }
      if (a == 0) {
        r = g = b = 0;
      } else if (a < 255) {  // as cairo's unpremultiply_data()
        r = (r * 255 + a / 2) / a;
        g = (g * 255 + a / 2) / a;
        b = (b * 255 + a / 2) / a;
      }
      *o++ = static_cast<unsigned char>(r);
      *o++ = static_cast<unsigned char>(g);
      *o++ = static_cast<unsigned char>(b);
      *o++ = static_cast<unsigned char>(a);
    }
    png_write_row(p, row);
  }
  png_write_end(p, info);
  png_destroy_write_struct(&p, &info);
  return true;
}

}  // namespace

std::string write_png(const std::string& path, cairo_surface_t* surface) {
  cairo_surface_flush(surface);
  const cairo_format_t format = cairo_image_surface_get_format(surface);
  if (format != CAIRO_FORMAT_ARGB32 && format != CAIRO_FORMAT_RGB24)
    return "the image is not 32-bit RGB (Cairo format " + std::to_string(static_cast<int>(format)) + ")";
  const int width = cairo_image_surface_get_width(surface), height = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  if (data == nullptr || width <= 0 || height <= 0) return "the image is empty";
  bool opaque = format == CAIRO_FORMAT_RGB24;
  if (!opaque) {
    opaque = true;
    for (int y = 0; y < height && opaque; ++y)
      for (int x = 0; x < width; ++x) {
        std::uint32_t px;
        std::memcpy(&px, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
        if ((px >> 24) != 0xffu) {
          opaque = false;
          break;
        }
      }
  }
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return std::string("cannot open it for writing: ") + std::strerror(errno);
  std::vector<unsigned char> row(4 * static_cast<std::size_t>(width));
  Failure failure{};
  const bool ok = encode(file, data, width, height, stride, opaque, row.data(), &failure);
  const bool flushed = std::fflush(file) == 0 && std::ferror(file) == 0;
  const int saved = errno;
  const bool closed = std::fclose(file) == 0;
  if (!ok) return failure.message;
  if (!flushed || !closed) return std::string("write error: ") + std::strerror(saved);
  return {};
}

void write_png_file(const std::filesystem::path& path, cairo_surface_t* surface) {
  write_via_temporary(path, [&](const std::string& tmp) {
    const std::string err = write_png(tmp, surface);
    if (!err.empty()) throw IoError(path.string() + ": cannot write the PNG: " + err);
  });
}

}  // namespace runout::io
