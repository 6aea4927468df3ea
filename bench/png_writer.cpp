// The figures' PNG writer (app/io/png_file.hpp: libpng, zlib level 1, no row filters)
// against Cairo's own (cairo_surface_write_to_png: zlib's default level, every filter
// tried on every row), on PNG files given on the command line (e.g. a run's figures):
// each is read into an ARGB32 surface, as the figures are drawn, and written by both, in
// alternation, `reps` times. Prints, per file, the median milliseconds and the bytes of each.
// Usage: runout_png_writer [--reps N] FILE.png...
#include <cairo.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/io/png_file.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

template <class F>
double seconds_of(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 9;
  std::vector<std::string> files;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--reps" && k + 1 < argc) reps = std::max(1, std::atoi(argv[++k]));
    else files.push_back(a);
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: runout_png_writer [--reps N] FILE.png...\n");
    return 2;
  }
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "runout_png_writer.png";
  double sum_cairo = 0.0, sum_ours = 0.0;
  for (const std::string& f : files) {
    cairo_surface_t* in = cairo_image_surface_create_from_png(f.c_str());
    if (cairo_surface_status(in) != CAIRO_STATUS_SUCCESS) {
      std::fprintf(stderr, "%s: cannot read it as a PNG\n", f.c_str());
      return 1;
    }
    const int w = cairo_image_surface_get_width(in), h = cairo_image_surface_get_height(in);
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    cairo_t* cr = cairo_create(s);
    cairo_set_source_surface(cr, in, 0, 0);
    cairo_paint(cr);
    cairo_destroy(cr);
    cairo_surface_flush(s);
    std::vector<double> tc, to;
    std::uintmax_t bc = 0, bo = 0;
    for (int r = 0; r < reps; ++r) {
      tc.push_back(seconds_of([&] { cairo_surface_write_to_png(s, out.c_str()); }));
      bc = std::filesystem::file_size(out);
      to.push_back(seconds_of([&] {
        if (const std::string e = runout::io::write_png(out.string(), s); !e.empty()) std::fprintf(stderr, "%s\n", e.c_str());
      }));
      bo = std::filesystem::file_size(out);
    }
    std::printf("%s (%d x %d): cairo %.1f ms %ju B, runout %.1f ms %ju B, ratio %.2f\n", f.c_str(), w, h,
                1e3 * median(tc), bc, 1e3 * median(to), bo, median(tc) / median(to));
    sum_cairo += median(tc);
    sum_ours += median(to);
    cairo_surface_destroy(s);
    cairo_surface_destroy(in);
  }
  std::printf("all: cairo %.1f ms, runout %.1f ms (sums of medians), ratio %.2f\n", 1e3 * sum_cairo,
              1e3 * sum_ours, sum_cairo / sum_ours);
  std::filesystem::remove(out);
  return 0;
}
