#pragma once
// The packed slope as an HDF5 file (HDF5 C++ API): what `runout prepare` hands to
// `runout run`. Layout (docs/outputs.md):
//   /particles/{id, x, y, radius, zone, grid_column, grid_row}   one entry per disk
//   /walls/{x, y, first_vertex}                                  polylines as in core::Walls
//   /ground/{x, y}                                               simplified ground surface
// Every dataset has the attributes `unit` ("m", or "1" for counts and labels) and
// `description`; the root has the provenance (format, profile, porosity, seed, ...) and a
// units note; /walls has `kinds` (comma-separated kind of each polyline).
#include <filesystem>

#include "app/io/slope_data.hpp"

namespace runout::io {

inline constexpr const char* kSlopeFormat = "runout packed slope";
inline constexpr int kSlopeFormatVersion = 1;

/// Writes (replaces) `path`. Floating-point data are stored as IEEE 64-bit little endian,
/// ids as unsigned 32-bit, tags as signed 32-bit: a round trip is exact. Throws IoError.
void write_slope_h5(const std::filesystem::path& path, const SlopeData& slope);

/// Reads a file written by write_slope_h5. Throws IoError naming the file and the dataset
/// or attribute that is missing, of the wrong shape, or inconsistent with the others.
SlopeData read_slope_h5(const std::filesystem::path& path);

}  // namespace runout::io
