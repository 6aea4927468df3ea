#pragma once
// PNG files of Cairo image surfaces (the run figures, slope.png, map.png, the validation
// plots), written with libpng at zlib level 1 without row filters. Cairo's own writer
// (cairo_surface_write_to_png) uses zlib's default level and tries every filter on every
// row: on a run's four 1600 x 900 figures that took ~9 % of a Malin demo transect's
// instructions; this one wrote them 3.8-4.3x as fast, files 14-25 % larger (bench/RESULTS.md,
// 2026-12-25 session 30).
#include <cairo.h>

#include <filesystem>
#include <string>

namespace runout::io {

/// Writes `surface` (CAIRO_FORMAT_ARGB32 or CAIRO_FORMAT_RGB24) to `path` as an 8-bit PNG:
/// RGB when every pixel is opaque, else RGBA with the alpha divided out (as Cairo's writer
/// does). Writes `path` itself: call it inside write_via_temporary(). Returns an empty
/// string, or what went wrong (the surface's format, the file's opening, libpng's error,
/// a short write).
std::string write_png(const std::string& path, cairo_surface_t* surface);

/// write_via_temporary() of write_png(): `path` appears complete or not at all. Throws
/// IoError naming `path` and what went wrong.
void write_png_file(const std::filesystem::path& path, cairo_surface_t* surface);

}  // namespace runout::io
