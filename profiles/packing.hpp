#pragma once
// Dense polydisperse disk packing of a simple polygon, built geometrically (no gravity, no
// dynamics): centres seeded on a jittered triangular lattice at reduced radii, radius
// expansion in steps with Gauss-Seidel sweeps that push overlapping disks apart and project
// them back inside the polygon (the radius-expansion idea of PFC's ball generation, done as a
// geometric relaxation), then relaxation at full size by gradient descent with momentum.
// The radii are drawn so that the disk area matches the target porosity. Where an overlap
// cannot be relaxed below the limit, the larger disk of the pair is made smaller (never below
// r_min, for at most max_shrunk_fraction of the disks: this skews the uniform distribution
// towards r_min) or else removed. The porosity reached is reported.
#include <cstdint>
#include <string>
#include <vector>

#include "profiles/error.hpp"

namespace runout::profiles {

struct PackingOptions {
  double r_min_m = 0.3;              ///< smallest radius [m]
  double r_max_m = 0.5;              ///< largest radius [m]; radii uniform in [r_min, r_max]
  double target_porosity = 0.15;     ///< PFC 2D porosity 1 - disk area / polygon area [-]
                                     ///< (0.15: Table 3 of the Malin paper)
  double porosity_tolerance = 0.02;  ///< |reached - target| allowed [-]
  std::uint64_t seed = 1;            ///< std::mt19937_64 seed; same seed, same packing
  double max_overlap_ratio = 0.05;   ///< final overlap / smaller radius allowed [-]
                                     ///< (the kernel refuses > 0.1, Settings::max_initial_overlap)
  double initial_solid_fraction = 0.35;  ///< disk area fraction at the first radius scale [-]
  int growth_steps = 40;                 ///< radius-expansion steps up to full size
  int sweeps_per_step = 6;               ///< relaxation sweeps after each expansion step
  int max_final_sweeps = 400;            ///< relaxation sweeps at full size before removing disks
  int max_removal_rounds = 30;           ///< rounds of shrinking or removing disks
  /// Largest fraction of the disks that may be made smaller (within [r_min, r_max]) to
  /// relieve overlaps; past it, disks are removed instead, keeping the radius distribution.
  double max_shrunk_fraction = 0.35;
  int sweeps_per_round = 15;  ///< relaxation sweeps after each such round
};

struct Packing {
  std::vector<double> x, y;  ///< centres [m]
  std::vector<double> r;     ///< radii [m]
  double polygon_area_m2 = 0.0;
  double porosity = 1.0;  ///< reached: 1 - sum(pi r^2) / area [-]
  double target_porosity = 0.0;
  bool within_tolerance = false;       ///< |porosity - target| <= tolerance
  double max_overlap_ratio = 0.0;      ///< largest disk-disk overlap / smaller radius [-]
  double max_boundary_excess_m = 0.0;  ///< largest r - distance to the boundary (<= 0) [m]
  std::size_t drawn = 0;               ///< disks drawn for the target
  std::size_t dropped = 0;             ///< drawn disks left out: no lattice site for them
  std::size_t removed = 0;             ///< disks removed to meet the overlap limit
  std::size_t shrunk = 0;              ///< disks made smaller (within [r_min, r_max]) for it
  double max_shrink_ratio = 0.0;       ///< largest 1 - r / r_drawn over the disks kept [-]
  int sweeps = 0;                      ///< relaxation sweeps done
  std::string note;                    ///< why the target was missed, if it was
  [[nodiscard]] std::size_t size() const { return x.size(); }
};

/// Packs the simple polygon (px, py) [m] (either orientation, no repeated closing vertex).
/// Throws ProfileError on invalid options or a degenerate polygon.
Packing pack_polygon(const std::vector<double>& px, const std::vector<double>& py,
                     const PackingOptions& opt);

/// Uniform double in [0, 1) from the top 53 bits of a 64-bit word (the same on every
/// standard library, unlike std::uniform_real_distribution).
inline double unit_interval(std::uint64_t w) { return static_cast<double>(w >> 11) * 0x1.0p-53; }

}  // namespace runout::profiles
