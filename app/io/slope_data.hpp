#pragma once
// A packed (and possibly settled) slope as the output writers see it: the disks with their
// tags, the wall polylines and where they came from. It is in the cross-section's own
// engineering coordinates: x = horizontal station along the profile [m], y = elevation
// [m]; not map coordinates. The HDF5 file (hdf5_slope.hpp) holds exactly this.
#include <cstdint>
#include <string>
#include <vector>

#include "profiles/slope.hpp"

namespace runout::io {

/// Where a slope came from and how it was made (HDF5 root attributes, figure titles).
struct SlopeProvenance {
  std::string profile;                     ///< profile file the slope was built from
  std::vector<std::string> profile_notes;  ///< the profile's '#' comment lines
  std::string created_by = "runout 0.1.0";
  double x_begin_m = 0.0, x_end_m = 0.0;   ///< soil body range [m]
  double soil_thickness_m = 0.0;           ///< vertical soil thickness asked for [m]
  double r_min_m = 0.0, r_max_m = 0.0;     ///< radius range asked for [m]
  double target_porosity = 0.0;            ///< PFC 2D porosity asked for [-]
  double porosity = 0.0;                   ///< reached by the packing (before settling) [-]
  std::uint64_t seed = 0;                  ///< packing seed
  double density_kg_m3 = 0.0;              ///< particle density [kg/m^3]
  bool settled = false;                    ///< positions are after settling under gravity
  std::vector<double> zone_breaks_deg;     ///< inclination breaks that define the zones [deg]
  double grid_column_m = 0.0, grid_row_m = 0.0;  ///< tag grid cell sizes [m]
};

struct SlopeData {
  // Disks, one entry per disk, in id order.
  std::vector<std::uint32_t> id;     ///< stable particle id
  std::vector<double> x, y;          ///< centre: station, elevation [m]
  std::vector<double> radius;        ///< [m]
  std::vector<std::int32_t> zone;    ///< inclination zone of the ground above the disk
  std::vector<std::int32_t> grid_column, grid_row;  ///< tag grid cell (see SlopeOptions)
  // Walls as in core::Walls: polyline k has vertices [first_vertex[k], first_vertex[k+1]).
  std::vector<double> wall_x, wall_y;       ///< vertices: station, elevation [m]
  std::vector<std::int32_t> first_vertex;   ///< polyline_count + 1 entries, first is 0
  std::vector<std::string> wall_kind;       ///< per polyline: terrain, left_end, right_end
  // The simplified ground surface over the whole profile (not a wall: over the soil body
  // the terrain wall is the body's base).
  std::vector<double> ground_x, ground_y;   ///< station, elevation [m]
  SlopeProvenance provenance;

  [[nodiscard]] std::size_t particle_count() const { return id.size(); }
  [[nodiscard]] int polyline_count() const { return static_cast<int>(wall_kind.size()); }
};

/// The packed slope's disks, tags and walls (index k of slope.walls is wall id k). Fills
/// provenance.x_begin_m, x_end_m, porosity and target_porosity from the slope itself.
SlopeData slope_data(const profiles::PackedSlope& slope, SlopeProvenance provenance);

/// Kind of wall polyline k: "terrain", "left_end", "right_end" or "wall".
std::string wall_kind(const profiles::WallIds& ids, int k);

/// Checks that the arrays are consistent (equal lengths, first_vertex increasing from 0 to
/// the vertex count, one kind per polyline, ground x and y of equal length); throws IoError
/// naming `what` and the array.
void check_consistent(const SlopeData& s, const std::string& what);

}  // namespace runout::io
