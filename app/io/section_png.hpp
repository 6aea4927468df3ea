#pragma once
// A PNG figure of a packed cross-section (Cairo): the whole section with the disks
// coloured by zone and the wall polylines, and true-scale details of the soil layer, one
// per zone, because a layer 1-2 m thick on a slope hundreds of metres long is a hairline
// at the scale of the whole section. Axes give station and elevation in metres; the
// vertical exaggeration of the overview (1 when it fits at true scale) is in its title.
#include <filesystem>
#include <string>

#include "app/io/slope_data.hpp"

namespace runout::io {

struct FigureOptions {
  int width_px = 1600;  ///< figure width [px]; the height follows from the layout
  /// Overview panel height limits [px]: at true scale the height is width x (elevation
  /// range / station range); outside these limits the overview is exaggerated (or
  /// compressed) vertically, and its title says by how much.
  int min_overview_px = 260, max_overview_px = 760;
  /// Side of the square true-scale detail windows [m]; <= 0: 24 largest radii, at least 6 m.
  double detail_side_m = 0.0;
  /// At most this many details: one per zone, then the toe step and the head scarp of the
  /// soil body while there is room; shown in station order.
  int max_details = 4;
  std::string title;    ///< first title line; empty: "Packed slope: <profile>"
};

/// Writes (replaces) the figure at `path`. Throws IoError.
void write_section_png(const std::filesystem::path& path, const SlopeData& slope,
                       const FigureOptions& opt = {});

}  // namespace runout::io
