// app/io/png_file.hpp: the PNG writer of every figure. What it writes must read back, with
// Cairo's reader, as the pixels drawn: exactly where the image is opaque (written as RGB),
// and where it is not (RGBA, the colour divided by alpha as Cairo's writer does) within one
// 8-bit level, the rounding of dividing by alpha and multiplying again. A file that cannot
// be written is an IoError naming it, with nothing left behind.
#include <gtest/gtest.h>

#include <cairo.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "app/io/error.hpp"
#include "app/io/png_file.hpp"

namespace runout::io {
namespace {

namespace fs = std::filesystem;
using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;

// A 300 x 200 picture: a white background (or none), a gradient, a disk, text, and a
// translucent band over it.
Surface picture(bool opaque_background) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 300, 200), &cairo_surface_destroy);
  cairo_t* cr = cairo_create(s.get());
  if (opaque_background) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
  }
  cairo_pattern_t* g = cairo_pattern_create_linear(0, 0, 300, 0);
  cairo_pattern_add_color_stop_rgb(g, 0, 0.0, 0.45, 0.7);
  cairo_pattern_add_color_stop_rgb(g, 1, 0.9, 0.6, 0.0);
  cairo_set_source(cr, g);
  cairo_rectangle(cr, 10, 10, 280, 60);
  cairo_fill(cr);
  cairo_pattern_destroy(g);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_arc(cr, 150, 130, 50, 0, 6.283185307179586);
  cairo_fill(cr);
  cairo_move_to(cr, 20, 190);
  cairo_set_font_size(cr, 14);
  cairo_show_text(cr, "runout 2 m/s");
  cairo_set_source_rgba(cr, 0.8, 0.1, 0.1, opaque_background ? 1.0 : 0.4);
  cairo_rectangle(cr, 0, 90, 300, 20);
  cairo_fill(cr);
  cairo_destroy(cr);
  cairo_surface_flush(s.get());
  return s;
}

std::uint32_t pixel(cairo_surface_t* s, int x, int y) {
  std::uint32_t p;
  std::memcpy(&p, cairo_image_surface_get_data(s) + static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(s) + 4 * x, 4);
  return p;
}

// The largest difference of any channel between the drawn and the read-back pixels
// (premultiplied, as Cairo holds them); alpha compared only when `with_alpha`.
int largest_difference(cairo_surface_t* drawn, cairo_surface_t* read, bool with_alpha) {
  int worst = 0;
  for (int y = 0; y < cairo_image_surface_get_height(drawn); ++y)
    for (int x = 0; x < cairo_image_surface_get_width(drawn); ++x) {
      const std::uint32_t a = pixel(drawn, x, y), b = pixel(read, x, y);
      for (int shift = 0; shift < (with_alpha ? 32 : 24); shift += 8)
        worst = std::max(worst, std::abs(static_cast<int>((a >> shift) & 0xffu) - static_cast<int>((b >> shift) & 0xffu)));
    }
  return worst;
}

int colour_type(const fs::path& p) {  // IHDR's colour type: 2 = RGB, 6 = RGBA
  std::ifstream in(p, std::ios::binary);
  std::vector<char> head(26);
  in.read(head.data(), 26);
  return static_cast<unsigned char>(head[25]);
}

fs::path temp(const std::string& name) { return fs::path(::testing::TempDir()) / name; }

TEST(PngFile, OpaqueImageReadsBackExactlyAsRgb) {
  const Surface s = picture(true);
  const fs::path p = temp("runout_png_opaque.png");
  write_png_file(p, s.get());
  ASSERT_TRUE(fs::exists(p));
  EXPECT_EQ(colour_type(p), 2);
  const Surface r(cairo_image_surface_create_from_png(p.c_str()), &cairo_surface_destroy);
  ASSERT_EQ(cairo_surface_status(r.get()), CAIRO_STATUS_SUCCESS);
  ASSERT_EQ(cairo_image_surface_get_width(r.get()), 300);
  ASSERT_EQ(cairo_image_surface_get_height(r.get()), 200);
  EXPECT_EQ(largest_difference(s.get(), r.get(), false), 0);
  fs::remove(p);
}

TEST(PngFile, TranslucentImageReadsBackWithinOneLevel) {
  const Surface s = picture(false);
  const fs::path p = temp("runout_png_translucent.png");
  write_png_file(p, s.get());
  EXPECT_EQ(colour_type(p), 6);
  const Surface r(cairo_image_surface_create_from_png(p.c_str()), &cairo_surface_destroy);
  ASSERT_EQ(cairo_surface_status(r.get()), CAIRO_STATUS_SUCCESS);
  EXPECT_LE(largest_difference(s.get(), r.get(), true), 1);
  EXPECT_EQ(pixel(r.get(), 5, 150), 0u) << "a transparent pixel stays transparent black";
  fs::remove(p);
}

TEST(PngFile, UnwritablePathIsAnIoErrorNamingIt) {
  const Surface s = picture(true);
  const fs::path p = temp("runout_png_no_such_folder") / "figure.png";
  try {
    write_png_file(p, s.get());
    FAIL() << "no error for " << p;
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(p.parent_path()));
  EXPECT_NE(write_png(p.string(), s.get()).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace runout::io
