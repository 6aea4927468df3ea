#pragma once
// A profile turned into a DEM scene: simplified ground, the soil body, walls, a disk
// packing of the body with per-disk tags, and a settling run under gravity.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/material.hpp"
#include "core/particles.hpp"
#include "core/simulation.hpp"
#include "core/walls.hpp"
#include "profiles/geometry.hpp"
#include "profiles/packing.hpp"
#include "profiles/profile_csv.hpp"

namespace runout::profiles {

struct SlopeOptions {
  double x_begin_m = 0.0;  ///< soil body start station [m]
  double x_end_m = 0.0;    ///< soil body end station [m]
  /// Base of the body, first that applies: slip_surface; the profile's bedrock (if
  /// use_profile_bedrock); else ground minus soil_thickness_m (vertical).
  std::optional<Polyline> slip_surface;
  bool use_profile_bedrock = true;
  double soil_thickness_m = 1.6;       ///< vertical [m]; GSI: 1.5-1.6 m failed at Malin
  /// Perpendicular simplification tolerance for ground and base [m]; <= 0: a tenth of the
  /// smallest particle radius (terrain detail below that cannot be resolved by the disks).
  double simplify_tolerance_m = 0.0;
  double end_wall_height_m = 5.0;      ///< domain-end walls above the terrain ends [m]
  /// No wall at the downstream end (the last station): material that gets there falls off
  /// the end of the terrain and leaves the domain, as where a section ends in a stream that
  /// carries the debris away, instead of piling up against a wall that is not there.
  bool open_end = false;
  std::vector<double> zone_breaks_deg{15.0, 25.0, 35.0};  ///< see zones_by_inclination()
  double grid_column_m = 10.0;  ///< tag grid: column width along x from x_begin [m]
  double grid_row_m = 0.5;      ///< tag grid: row height by depth below the ground [m]
  PackingOptions packing;
  /// A rough base: a row of fixed disks of radius r_min just under the base line, over the
  /// soil body, so that the soil can interlock and bond with its base instead of sliding on
  /// a smooth frictional wall (bonds form only between disks). Tagged zone 0.
  bool rough_base = false;
  /// An erodible bed: from x_end_m on to erodible_to_m, a layer of erodible_bed_m (vertical)
  /// below the ground, packed and tagged layer 1 (the paper: the flow scours zone 2). Needs
  /// the uniform-thickness base (no slip surface, no profile bedrock). 0 = none.
  double erodible_bed_m = 0.0;
  double erodible_to_m = 0.0;   ///< [m]
  double density = 1570.0;  ///< particle density [kg/m^3] (paper Table 3)
  std::uint16_t particle_material = 0;
  std::uint16_t wall_material = 0;
};

struct PackedSlope {
  Polyline ground;             ///< simplified ground over the whole profile
  Deviation ground_deviation;  ///< of the original ground from `ground`
  Deviation base_deviation;    ///< of the original base from the simplified base
  SoilBody body;
  WallLines wall_lines;
  WallIds wall_ids;
  std::vector<int> segment_zones;  ///< zone of each `ground` segment
  std::vector<GroundMarker> markers;
  Packing packing;            ///< report (and the disks, also in `particles`)
  core::Particles particles;  ///< disks in id order (id k at index k)
  core::Walls walls;
  // Tags, parallel to the particles by id.
  std::vector<int> zone;         ///< inclination zone of the ground above the disk; 0 = fixed base disk
  std::vector<int> grid_column;  ///< floor((x - x_begin) / grid_column_m)
  std::vector<int> grid_row;     ///< floor(depth below ground / grid_row_m)
  std::vector<int> layer;        ///< 0 = source body, 1 = erodible bed, 2 = fixed rough base
};

/// Simplifies, builds the body and walls, packs the body and tags the disks.
/// Throws ProfileError.
PackedSlope build_slope(const Profile& profile, const SlopeOptions& opt);

struct SettleOptions {
  double local_damping = 0.7;  ///< PFC local damping alpha while settling (PFC's default 0.7)
  /// The holding material the packing settles as: each material's friction and rolling
  /// friction raised to at least these, so that the disks take up their weight in place, as
  /// the soil of a slope that has stood for years carries its weight, instead of rolling
  /// down a 40 degree slope before any bond exists (PFC practice: bring the packing to
  /// equilibrium, then install the bonds). 0 = settle as the true material.
  /// Rolling friction mu_r holds a disk up to a slope of about atan(mu_r): 1.0 holds 45
  /// degrees, above Malin's steepest 40; 0.5 (27 degrees, the first default) let the disks
  /// of a one-disk layer roll 60 m off the 40 degree stretch while settling.
  double holding_fric = 1.0;
  double holding_rr_fric = 1.0;
  /// Settled when kinetic energy < kinetic_fraction * M g h, with M the total mass, g the
  /// gravity magnitude and h the body's mean vertical thickness (area / length): the
  /// potential-energy scale of the layer collapsing onto its base. 1e-9, not 1e-6: for
  /// 270 disks of 0.6-1.0 m in 1.6 m of soil, 1e-6 M g h is 3 J, which lets one 450 kg
  /// disk still move at 0.1 m/s; 1e-9 bounds it to 4 mm/s.
  double kinetic_fraction = 1e-9;
  std::uint64_t max_steps = 200000;
  std::uint64_t check_every = 100;  ///< steps between energy checks
  /// Consecutive checks below the threshold needed (local damping makes the kinetic
  /// energy of a rearranging packing dip close to zero at turning points).
  int quiet_checks = 10;
  /// > 0: parallel bonds (between materials with pb_emod > 0) are installed on the settled
  /// packing between disks closer than this gap [m] (paper Table 3: gap 0.1 m), stress-free,
  /// before the hold. The Verlet skin is raised to the gap if it is smaller.
  double bond_gap_m = 0.0;
  /// After settling and bonding, the true material is held for hold_time_s with local
  /// damping hold_local_damping; the slope stands when no disk moves farther than
  /// hold_displacement_m in that time (<= 0: 1 % of the smallest radius). Quasi-static by
  /// default: in nature strength and load change slowly, and the switch from the holding to
  /// the true material is not a shock the slope ever felt. A slope that fails still
  /// accelerates: a block on a plane inclined at theta with friction mu moves
  /// (1 - alpha) 0.5 g (sin theta - mu cos theta) t^2 in t under local damping alpha, 9 cm in
  /// 1 s at 20 deg with mu = 0.3 and alpha = 0.7, 30 times the default limit for 0.3 m disks.
  double hold_time_s = 1.0;
  double hold_displacement_m = 0.0;
  double hold_local_damping = 0.7;
  /// Before the hold, the packing settles again as the true material (same damping and
  /// criterion), since a packing held by rolling resistance and high friction rearranges a
  /// little without them. Largest displacement allowed in that stage, and in the held one,
  /// for the slope to count as standing [m]; <= 0: twice the body's mean vertical thickness. A loose layer compacts
  /// by about its thickness (disks drop into gaps, the layer shortens against its toe:
  /// 2.1 m on the 1.6 m Malin bench, tests/profiles/test_slope.cpp); a slope that fails
  /// slides tens of metres or never comes to rest. The stage stops as soon as a disk has
  /// moved farther (the slope fails; converged stays false).
  double true_displacement_m = 0.0;
  core::Settings settings;  ///< law, time step, gravity; its local damping applies after the hold
};

struct SettleReport {
  bool converged = false;  ///< kinetic energy fell below the threshold, held and then true
  bool held_converged = false;  ///< ... as the holding material (the first stage)
  bool stands = false;     ///< converged, and still during the hold with the true material
  std::uint64_t steps = 0;          ///< settling steps as the holding material
  std::uint64_t true_steps = 0;     ///< settling steps as the true material
  double true_displacement_m = 0.0; ///< largest displacement while settling as the true material [m]
  double true_limit_m = 0.0;        ///< the limit it was compared with [m]
  double time_s = 0.0;              ///< simulated settling time, both stages [s]
  double kinetic_J = 0.0;           ///< at the end of settling [J per m of width]
  double threshold_J = 0.0;         ///< kinetic_fraction * M g h [J per m]
  /// Largest displacement while settling as the holding material [m]; compared with
  /// true_limit_m too: a packing that loses disks while held has not stood.
  double max_displacement_m = 0.0;
  std::uint32_t max_displacement_id = 0;
  double hold_displacement_m = -1.0;  ///< largest displacement during the hold [m]; -1: not held
  double hold_limit_m = 0.0;          ///< the limit it was compared with [m]
  double hold_kinetic_J = 0.0;        ///< at the end of the hold [J per m]
  std::size_t bonds_installed = 0;
  std::size_t bonds_intact = 0;       ///< at the end of the hold
  /// Bonds broken in tension after they were installed (settling as the true material and
  /// the hold).
  std::size_t breaks_tension = 0;
  std::size_t breaks_shear = 0;       ///< ... and in shear
};

/// The kernel settings of the standing slope: opt.settings with a skin that covers the bond
/// gap. r_max: the largest particle radius [m]. Use them to rebuild the simulation that
/// settle() returns (e.g. before restoring a checkpoint into it).
core::Settings settle_settings(const SettleOptions& opt, double r_max);

/// A slope brought to rest: the simulation of the true materials (bonds installed, after the
/// hold) and the report.
struct SettledSlope {
  core::Simulation sim;
  SettleReport report;
};

/// Settles the packed slope under gravity as the holding material, writes the settled
/// positions back to slope.particles (id order, at rest), installs the bonds on the settled
/// packing, and holds it as the true materials. Throws core::InputError if the kernel
/// refuses the scene.
SettledSlope settle(PackedSlope& slope, const core::MaterialTable& materials,
                    const SettleOptions& opt);

}  // namespace runout::profiles
