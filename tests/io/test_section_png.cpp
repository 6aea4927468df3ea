// slope.png: a PNG of the requested width, with disks in the zone colours and dark walls
// on a white background.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "app/io/error.hpp"
#include "app/io/section_png.hpp"
#include "io_fixture.hpp"

namespace io = runout::io;
using runout_io_test::IoTest;

namespace {

struct PixelCounts {
  int width = 0, height = 0;
  long non_white = 0, dark = 0, blue = 0, orange = 0;
};

PixelCounts count(const std::filesystem::path& p) {
  PixelCounts c;
  cairo_surface_t* s = cairo_image_surface_create_from_png(p.string().c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << p;
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return c;
  }
  c.width = cairo_image_surface_get_width(s);
  c.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  for (int j = 0; j < c.height; ++j)
    for (int i = 0; i < c.width; ++i) {
      std::uint32_t px;
      std::memcpy(&px, data + static_cast<std::size_t>(j) * stride + 4 * i, 4);
      const int r = (px >> 16) & 0xff, g = (px >> 8) & 0xff, b = px & 0xff;
      if (r < 250 || g < 250 || b < 250) ++c.non_white;
      if (r < 60 && g < 60 && b < 60) ++c.dark;
      if (r < 20 && g > 100 && g < 130 && b > 160) ++c.blue;     // zone 1 (0, 114, 178)
      if (r > 220 && g > 145 && g < 175 && b < 20) ++c.orange;   // zone 3 (230, 159, 0)
    }
  cairo_surface_destroy(s);
  return c;
}

}  // namespace

using SectionPng = IoTest;

TEST_F(SectionPng, HasTheRequestedWidthAndShowsDisksAndWalls) {
  const io::SlopeData s = runout_io_test::small_slope();
  io::FigureOptions opt;
  opt.width_px = 1200;
  io::write_section_png(path("slope.png"), s, opt);
  EXPECT_EQ(files(), std::vector<std::string>{"slope.png"}) << "a temporary was left behind";
  const PixelCounts c = count(path("slope.png"));
  EXPECT_EQ(c.width, 1200);
  // Title, overview (at least min_overview_px), a row of square details, footer.
  EXPECT_GT(c.height, opt.min_overview_px + 300);
  EXPECT_LT(c.height, 2000);
  const long total = static_cast<long>(c.width) * c.height;
  EXPECT_GT(c.non_white, total / 50) << "almost blank";
  EXPECT_LT(c.non_white, total / 2) << "almost filled";
  EXPECT_GT(c.dark, 2000) << "walls, axes and text";
  // Both zones of the small slope (1: 10 deg, 3: 30 deg) appear in their colours.
  EXPECT_GT(c.blue, 500);
  EXPECT_GT(c.orange, 500);
}

TEST_F(SectionPng, TooNarrowIsRefused) {
  io::FigureOptions opt;
  opt.width_px = 100;
  EXPECT_THROW(io::write_section_png(path("slope.png"), runout_io_test::small_slope(), opt),
               io::IoError);
  EXPECT_TRUE(files().empty());
}
