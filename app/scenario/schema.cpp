// The one place where scenario options are declared. Parsing, checking, error messages,
// defaults, the resolved JSON and `runout help scenario` are all generated from this table;
// scenario.cpp only copies the checked values into plain structs (and a test checks that it
// reads every key declared here).
//
// Kernel defaults are taken from core::Material{} and core::Settings{} so that they are not
// written twice. Slope defaults are those of profiles::SlopeOptions / SettleOptions.
#include "app/scenario/options.hpp"

#include "core/material.hpp"
#include "core/simulation.hpp"

// The table uses designated initializers and leaves unnamed fields at their declared defaults
// on purpose; GCC 12 warns about that (GCC 13 no longer does for designated initializers).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif

namespace runout::scenario {
namespace {

using K = OptionSpec;
using Texts = std::vector<std::string>;
using Numbers = std::vector<double>;

constexpr Bound ge(double v) { return {v, true}; }
constexpr Bound gt(double v) { return {v, false}; }
constexpr Bound le(double v) { return {v, true}; }
constexpr Bound lt(double v) { return {v, false}; }

std::vector<SectionSpec> build() {
  const core::Material km{};
  const core::Settings ks{};
  std::vector<SectionSpec> s;

  s.push_back({"site", SectionSpec::Table, true, "the place the scenario describes", {
    {.key = "site.name", .kind = K::String, .required = true,
     .description = "site name, used in outputs"},
    {.key = "site.crs", .kind = K::String, .default_value = std::string{},
     .description = "coordinate reference system of DEMs, line layers and map outputs, as "
                    "'EPSG:<code>' (e.g. EPSG:32643 = UTM 43N); '' = none (local section only)"},
    {.key = "site.description", .kind = K::String, .default_value = std::string{},
     .description = "free text: what the scenario is and where its numbers come from"},
  }});

  s.push_back({"transects", SectionSpec::ArrayOfTables, false,
               "slope cross-sections: a CSV profile, or a DEM sampled along lines", {
    {.key = "transects[].id", .kind = K::String, .required = true,
     .description = "unique name of the cross-section; it names the result folder DIR/<id>: letters, digits, '-', '_' and '.', not first"},
    {.key = "transects[].csv", .kind = K::String, .default_value = std::monostate{},
     .path = true,
     .description = "profile CSV (docs/profiles.md); give this, or dem + lines"},
    {.key = "transects[].dem", .kind = K::String, .default_value = std::monostate{},
     .path = true, .description = "DEM raster (any GDAL format), with 'lines'"},
    {.key = "transects[].lines", .kind = K::String, .default_value = std::monostate{},
     .path = true, .description = "line layer (any OGR format) of transect lines, with 'dem'"},
    {.key = "transects[].line_name", .kind = K::String, .default_value = std::string{},
     .description = "feature of 'lines' to use (its 'name' attribute); '' = every line"},
    {.key = "transects[].spacing_m", .unit = "m", .kind = K::Number, .default_value = 1.0,
     .min = gt(0), .description = "DEM sampling spacing along the line"},
  }});

  s.push_back({"materials", SectionSpec::NamedTables, false,
               "particle materials by name: PFC-style parameters; stiffnesses, damping "
               "constants and the time step are derived from them", {
    {.key = "materials.*.density_kg_m3", .unit = "kg/m^3", .kind = K::Number,
     .default_value = km.density, .min = gt(0), .description = "particle (solid) density"},
    {.key = "materials.*.law", .kind = K::Enum, .default_value = std::string{"linear"},
     .allowed = {"linear", "hooke"},
     .description = "contact law: 'linear' = PFC linear (emod, kratio, dp_*), 'hooke' = LAMMPS "
                    "gran/hooke/history (kn, kt, gamma_*)"},
    {.key = "materials.*.emod_pa", .unit = "Pa", .kind = K::Number, .default_value = km.emod,
     .min = gt(0), .description = "linear: effective modulus E* of the contact"},
    {.key = "materials.*.kratio", .kind = K::Number, .default_value = km.kratio, .min = gt(0),
     .description = "linear: normal-to-shear stiffness ratio kn/ks"},
    {.key = "materials.*.fric", .kind = K::Number, .default_value = km.fric, .min = ge(0),
     .description = "Coulomb friction coefficient of particle contacts"},
    {.key = "materials.*.dp_nratio", .kind = K::Number, .default_value = km.dp_nratio,
     .min = ge(0), .max = lt(1), .description = "linear: normal critical damping ratio"},
    {.key = "materials.*.dp_sratio", .kind = K::Number, .default_value = km.dp_sratio,
     .min = ge(0), .max = lt(1), .description = "linear: shear critical damping ratio"},
    {.key = "materials.*.rr_fric", .kind = K::Number, .default_value = km.rr_fric,
     .min = ge(0), .description = "rolling friction coefficient; 0 = no rolling resistance"},
    {.key = "materials.*.kn_n_m", .unit = "N/m", .kind = K::Number, .default_value = km.kn,
     .min = ge(0), .description = "hooke: normal stiffness (> 0 needed for hooke)"},
    {.key = "materials.*.kt_n_m", .unit = "N/m", .kind = K::Number, .default_value = km.kt,
     .min = ge(0), .description = "hooke: tangential stiffness (> 0 needed for hooke)"},
    {.key = "materials.*.gamma_n_per_s", .unit = "1/s", .kind = K::Number,
     .default_value = km.gamma_n, .min = ge(0), .description = "hooke: normal damping rate"},
    {.key = "materials.*.gamma_t_per_s", .unit = "1/s", .kind = K::Number,
     .default_value = km.gamma_t, .min = ge(0), .description = "hooke: tangential damping rate"},
    {.key = "materials.*.kroll_n_m", .unit = "N/m", .kind = K::Number,
     .default_value = km.kroll, .min = ge(0),
     .description = "hooke: rolling stiffness (> 0 needed when rr_fric > 0)"},
    {.key = "materials.*.pb_emod_pa", .unit = "Pa", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "parallel bond: effective modulus; 0 = no bonds"},
    {.key = "materials.*.pb_kratio", .kind = K::Number, .default_value = 2.0, .min = gt(0),
     .description = "parallel bond: normal-to-shear stiffness ratio"},
    {.key = "materials.*.pb_coh_pa", .unit = "Pa", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "parallel bond: cohesion (shear strength)"},
    {.key = "materials.*.pb_ten_pa", .unit = "Pa", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "parallel bond: tensile strength"},
    {.key = "materials.*.pb_fa_deg", .unit = "deg", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .max = lt(90), .description = "parallel bond: friction angle"},
    {.key = "materials.*.gap_m", .unit = "m", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "parallel bond: activity distance (bond forms below this gap)"},
    {.key = "materials.*.arr_f0_n", .unit = "N", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "attraction ('arrlinear'): attractive force; 0 = none"},
    {.key = "materials.*.arr_d0_m", .unit = "m", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "attraction ('arrlinear'): distance the force acts over"},
    {.key = "materials.*.dmin_m", .unit = "m", .kind = K::Number, .min = gt(0),
     .required = true, .description = "smallest particle diameter (uniform in [dmin, dmax))"},
    {.key = "materials.*.dmax_m", .unit = "m", .kind = K::Number, .min = gt(0),
     .required = true, .description = "largest particle diameter (> dmin_m)"},
    {.key = "materials.*.porosity", .kind = K::Number, .default_value = 0.15, .min = gt(0),
     .max = lt(1), .description = "2D packing porosity 1 - (disk area)/(body area)"},
  }});

  s.push_back({"slope", SectionSpec::Table, false,
               "the soil body on each transect: what can fail and what the flow can scour", {
    {.key = "slope.material", .kind = K::String, .required = true,
     .description = "name of the [materials.NAME] the soil body is made of"},
    {.key = "slope.source_from_m", .unit = "m", .kind = K::Number, .required = true,
     .description = "station where the source (failing) body starts (the head scarp)"},
    {.key = "slope.source_to_m", .unit = "m", .kind = K::Number, .required = true,
     .description = "station where the source body ends (> source_from_m)"},
    {.key = "slope.soil_thickness_m", .unit = "m", .kind = K::Number, .min = gt(0),
     .required = true,
     .description = "source depth, vertical; a profile bedrock column overrides it. Required: "
                    "deposit depths scale with it"},
    {.key = "slope.erodible_bed_m", .unit = "m", .kind = K::Number, .min = ge(0),
     .required = true,
     .description = "thickness of loose bed the flow can scour below the source; 0 = rigid bed. "
                    "Required: deposit depths depend on it"},
    {.key = "slope.erodible_from_m", .unit = "m", .kind = K::Number,
     .default_value = std::monostate{},
     .description = "erodible bed start station; default: source_to_m"},
    {.key = "slope.erodible_to_m", .unit = "m", .kind = K::Number,
     .default_value = std::monostate{},
     .description = "erodible bed end station; default: the end of the transect"},
    {.key = "slope.lateral_convergence", .kind = K::Number, .min = ge(1), .required = true,
     .description = "ratio of source width to deposit width (3D funnelling a 2D section cannot "
                    "show); depths are multiplied by it; 1 = none. Required: see docs"},
    {.key = "slope.zone_breaks_deg", .unit = "deg", .kind = K::NumberArray,
     .default_value = Numbers{15.0, 25.0, 35.0}, .min = gt(0), .max = lt(90),
     .description = "inclination zone breaks, increasing: zone = 1 + number of breaks <= angle"},
    {.key = "slope.grid_column_m", .unit = "m", .kind = K::Number, .default_value = 10.0,
     .min = gt(0), .description = "tag grid column width along x (deformation markers)"},
    {.key = "slope.grid_row_m", .unit = "m", .kind = K::Number, .default_value = 0.5,
     .min = gt(0), .description = "tag grid row height by depth below the ground"},
    {.key = "slope.simplify_tolerance_m", .unit = "m", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "profile simplification tolerance (perpendicular); 0 = a "
                                   "tenth of the smallest particle radius"},
    {.key = "slope.end_wall_height_m", .unit = "m", .kind = K::Number, .default_value = 5.0,
     .min = gt(0), .description = "height of the domain-end walls above the terrain ends"},
    {.key = "slope.open_end", .kind = K::Bool, .default_value = false,
     .description = "no wall at the downstream end of the section: debris that reaches the last "
                    "station falls off and leaves the domain (counted in left_domain), as where "
                    "a stream carries it away, instead of piling against an end wall"},
    {.key = "slope.rough_base", .kind = K::Bool, .default_value = false,
     .description = "a row of fixed disks under the soil body's base, so that the soil can "
                    "interlock and bond with it instead of sliding on a smooth wall"},
  }});

  s.push_back({"trigger", SectionSpec::Table, false, "what starts the failure after settling", {
    {.key = "trigger.kind", .kind = K::Enum, .default_value = std::string{"saturation"},
     .allowed = {"saturation", "phreatic_rise", "bond_degradation"},
     .description = "saturation: the source body becomes saturated (weight and seepage forces); "
                    "phreatic_rise: the water table rises to phreatic_depth_m; "
                    "bond_degradation: bond strengths drop to bond_strength_factor only"},
    {.key = "trigger.phreatic_depth_m", .unit = "m", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "phreatic_rise: water table depth below the ground at the end"},
    {.key = "trigger.bond_strength_factor", .kind = K::Number, .default_value = 1.0,
     .min = ge(0), .max = le(1),
     .description = "fraction of pb_coh and pb_ten left at the end of the trigger, for every "
                    "kind: with saturation or phreatic_rise, the strength that wetting takes "
                    "(loss of suction and cementation); 1 = none"},
    {.key = "trigger.seepage_in_debris", .kind = K::Bool, .default_value = false,
     .description = "saturation: slope-parallel seepage also on debris that has run out above the "
                    "pre-failure ground (false: buoyancy only there, the water moving with the "
                    "debris; below the ground, seepage as in the slope)"},
    {.key = "trigger.ramp_s", .unit = "s", .kind = K::Number, .default_value = 0.0, .min = ge(0),
     .description = "time over which the trigger is applied; 0 = at once"},
  }});

  s.push_back({"run", SectionSpec::Table, false, "time stepping and when to stop", {
    {.key = "run.duration_s", .unit = "s", .kind = K::Number, .default_value = 100.0,
     .min = gt(0), .description = "simulated time after the trigger"},
    {.key = "run.stop_ke_fraction", .kind = K::Number, .default_value = 0.0, .min = ge(0),
     .max = lt(1),
     .description = "stop early once kinetic energy falls below this fraction of its peak; "
                    "0 = run the full duration"},
    {.key = "run.stop_static_s", .unit = "s", .kind = K::Number, .default_value = 0.0,
     .min = ge(0),
     .description = "stop early once the packing has been static this long after the "
                    "trigger (a slope that stands, a deposit at rest): no bond broken, no disk "
                    "flowing, none moved its radius (app/run/static_watch.hpp); 0 = never"},
    {.key = "run.dt_s", .unit = "s", .kind = K::Number, .default_value = ks.dt, .min = ge(0),
     .description = "time step; 0 = dt_safety x the stable limit"},
    {.key = "run.dt_safety", .kind = K::Number, .default_value = ks.dt_safety, .min = gt(0),
     .max = le(1), .description = "fraction of the stable time step used when dt_s = 0"},
    {.key = "run.skin_m", .unit = "m", .kind = K::Number, .default_value = 0.0, .min = ge(0),
     .description = "Verlet skin of the neighbour lists, a speed option (the numbers change by "
                    "round-off only): a larger skin lists more pairs and rebuilds less often; "
                    "0 = 0.2 x the largest radius; never below the bond gap (docs/kernel.md)"},
    {.key = "run.threads", .kind = K::Integer, .default_value = std::int64_t{0}, .min = ge(0),
     .max = le(1024), .description = "OpenMP threads; 0 = all cores"},
    {.key = "run.seed", .kind = K::Integer, .default_value = std::int64_t{1}, .min = ge(0),
     .description = "random seed of the packing (same seed, same scene)"},
    {.key = "run.settle_local_damping", .kind = K::Number, .default_value = 0.7, .min = ge(0),
     .max = lt(1), .description = "PFC local damping while the packed slope settles"},
    {.key = "run.settle_fric", .kind = K::Number, .default_value = 1.0, .min = ge(0),
     .description = "friction coefficient of the settling material that holds the packed slope "
                    "while it takes up its weight (then the true material takes over)"},
    {.key = "run.settle_rr_fric", .kind = K::Number, .default_value = 1.0, .min = ge(0),
     .description = "rolling friction of the settling material (disks on a slope roll without it; "
                    "mu_r holds a disk up to about atan(mu_r), 45 degrees for 1)"},
    {.key = "run.dry_hold_s", .unit = "s", .kind = K::Number, .default_value = 1.0, .min = ge(0),
     .description = "after bonding, the dry slope is held this long before the trigger to "
                    "check that it stands"},
    {.key = "run.local_damping", .kind = K::Number, .default_value = ks.local_damping,
     .min = ge(0), .max = lt(1), .description = "PFC local damping during the runout"},
    {.key = "run.sleep", .kind = K::Bool, .default_value = ks.sleep.enabled,
     .description = "during the runout, freeze disks that are at rest with all their contacts "
                    "and skip their contact forces; they wake when pushed, approached by a moving "
                    "disk, or when a bond of theirs breaks (docs/kernel.md, Sleeping)"},
    {.key = "run.sleep_speed_m_s", .unit = "m/s", .kind = K::Number,
     .default_value = ks.sleep.speed_m_s, .min = ge(0),
     .description = "a disk counts as at rest below this speed (and spin x radius); "
                    "0 = 0.01 x gravity x time step"},
    {.key = "run.sleep_steps", .kind = K::Integer,
     .default_value = std::int64_t{ks.sleep.steps}, .min = ge(1), .max = le(4'000'000'000.0),
     .description = "steps a disk and every disk it touches must stay at rest before it sleeps"},
    {.key = "run.sleep_force_ratio", .kind = K::Number, .default_value = ks.sleep.force_ratio,
     .min = gt(0), .max = le(1),
     .description = "a sleeping disk wakes when its unbalanced force (or moment / radius) "
                    "exceeds this fraction of its weight; it sleeps only below half of it"},
    {.key = "run.gravity_m_s2", .unit = "m/s^2", .kind = K::Number,
     .default_value = -ks.gravity_y, .min = gt(0), .description = "gravitational acceleration"},
    {.key = "run.checkpoint_every_s", .unit = "s", .kind = K::Number, .default_value = 120.0,
     .min = ge(0), .description = "wall-clock time between checkpoints (`runout run --resume` "
                                  "continues from the last); 0 = none"},
    // Limits (docs/reliability.md): sized for a 24 GiB machine, checked before any work.
    {.key = "run.max_particles", .kind = K::Integer, .default_value = std::int64_t{4'000'000},
     .min = ge(1), .max = le(4'000'000'000.0),
     .description = "largest particle count of one transect (or calibration sample), estimated "
                    "from the soil body's area before packing; a larger one is refused. About "
                    "2.7 kB of memory per particle were measured in `runout run`, so the default "
                    "needs about 10 GiB"},
  }});

  s.push_back({"output", SectionSpec::Table, false, "what is written, and where", {
    {.key = "output.directory", .kind = K::String, .default_value = std::string{"runout-out"},
     .description = "output folder, relative to the scenario file's folder"},
    {.key = "output.snapshot_times_s", .unit = "s", .kind = K::NumberArray,
     .default_value = Numbers{10.0, 25.0, 50.0, 100.0}, .min = ge(0),
     .description = "times after the trigger to write snapshots at, increasing, <= duration_s"},
    {.key = "output.fields", .kind = K::StringArray,
     .default_value = Texts{"velocity", "displacement", "depth"},
     .allowed = {"velocity", "displacement", "depth", "zone", "grid", "material",
                 "kinetic_energy"},
     .min_items = 1, .description = "fields of each run.h5 snapshot besides position, radius and "
                                    "id: velocity (with speed and spin), displacement, depth (per "
                                    "station: bulk thickness and its change), zone (with layer), "
                                    "grid (initial cell), material, kinetic_energy"},
    {.key = "output.record_every_s", .unit = "s", .kind = K::Number, .default_value = 0.1,
     .min = gt(0), .description = "simulated time between records of the time series and the "
                                  "along-station envelopes"},
    {.key = "output.station_spacing_m", .unit = "m", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "width of the along-station bins of the envelopes; 0 = the "
                                  "largest particle diameter"},
    {.key = "output.arrival_threshold_m", .unit = "m", .kind = K::Number, .default_value = 0.5,
     .min = gt(0), .description = "flow height that marks the arrival of the flow at a station; "
                                  "the maps record it (continuum tools use less: FLO-2D 0.3 m, "
                                  "r.avaflow 0.1 m; with 0.6-1.5 m disks a thinner 'flow' is "
                                  "a single grain)"},
    {.key = "output.max_snapshot_bytes", .unit = "bytes", .kind = K::Integer,
     .default_value = std::int64_t{4} << 30, .min = ge(1),
     .description = "largest size of one transect's snapshots in run.h5 (snapshots x particles "
                    "x 100 bytes), estimated before packing; a larger run is refused. They are "
                    "held in memory too until written (52 bytes per particle and snapshot: "
                    "2.2 GiB at the default)"},
    {.key = "output.moving_speed_m_s", .unit = "m/s", .kind = K::Number, .default_value = 0.1,
     .min = gt(0), .description = "a particle faster than this, and moved more than its "
                                  "diameter since the trigger, counts as flowing (flow height, "
                                  "arrival, velocity and pressure envelopes)"},
  }});

  s.push_back({"markers", SectionSpec::ArrayOfTables, false,
               "named places on the section, with field observations to compare with", {
    {.key = "markers[].name", .kind = K::String, .required = true,
     .description = "marker name (village, road ...)"},
    {.key = "markers[].station_m", .unit = "m", .kind = K::Number,
     .default_value = std::monostate{}, .description = "one station; or give from_m and to_m"},
    {.key = "markers[].from_m", .unit = "m", .kind = K::Number,
     .default_value = std::monostate{}, .description = "start of a stretch, with to_m"},
    {.key = "markers[].to_m", .unit = "m", .kind = K::Number, .default_value = std::monostate{},
     .description = "end of a stretch (>= from_m)"},
    {.key = "markers[].field_depth_m", .unit = "m", .kind = K::Number,
     .default_value = std::monostate{}, .min = ge(0),
     .description = "observed deposit depth, to compare with"},
    {.key = "markers[].field_depth_range_m", .unit = "m", .kind = K::NumberArray,
     .default_value = std::monostate{}, .min = ge(0), .min_items = 2, .max_items = 2,
     .description = "[lo, hi] band of acceptable deposit depth (lo <= hi)"},
    {.key = "markers[].source", .kind = K::String, .default_value = std::string{},
     .description = "where the field values come from"},
  }});

  s.push_back({"calibration", SectionSpec::Table, false,
               "a lab-test simulation to calibrate a material against (instead of a runout)", {
    {.key = "calibration.test", .kind = K::Enum, .default_value = std::string{"biaxial"},
     .allowed = {"biaxial"}, .description = "test: 2D biaxial (the 2D analogue of triaxial)"},
    {.key = "calibration.material", .kind = K::String, .required = true,
     .description = "name of the [materials.NAME] tested"},
    {.key = "calibration.confinements_pa", .unit = "Pa", .kind = K::NumberArray, .min = gt(0),
     .min_items = 1, .required = true, .description = "confining pressures, one test each"},
    {.key = "calibration.target_c_pa", .unit = "Pa", .kind = K::Number, .min = ge(0),
     .required = true, .description = "lab cohesion the Mohr-Coulomb fit should match"},
    {.key = "calibration.target_phi_deg", .unit = "deg", .kind = K::Number, .min = ge(0),
     .max = lt(90), .required = true, .description = "lab friction angle to match"},
    {.key = "calibration.sample_width_m", .unit = "m", .kind = K::Number, .min = gt(0),
     .required = true, .description = "sample width"},
    {.key = "calibration.sample_height_m", .unit = "m", .kind = K::Number, .min = gt(0),
     .required = true, .description = "sample height"},
    {.key = "calibration.strain_rate_per_s", .unit = "1/s", .kind = K::Number,
     .default_value = std::monostate{}, .min = gt(0),
     .description = "axial strain rate of the platens; default: the rate that gives an "
                    "inertial number I = rate d_mean sqrt(rho/sigma3) of 2.5e-4 at the lowest "
                    "confinement (quasi-static: I < 1e-3)"},
    {.key = "calibration.max_axial_strain", .kind = K::Number, .default_value = 0.1,
     .min = gt(0), .max = le(1), .description = "shearing stops at this axial strain"},
    {.key = "calibration.local_damping", .kind = K::Number, .default_value = 0.7, .min = ge(0),
     .max = lt(1), .description = "PFC local damping while consolidating and shearing (0.7: "
                                  "PFC's usual value for quasi-static tests)"},
  }});

  s.push_back({"map", SectionSpec::Table, false,
               "`runout map`: envelopes of the DEM transects to hazard rasters (docs/maps.md)", {
    {.key = "map.cell_size_m", .unit = "m", .kind = K::Number, .default_value = 0.0,
     .min = ge(0), .description = "raster cell size; 0 = the DEM's own grid (cells and origin)"},
    {.key = "map.support_distance_m", .unit = "m", .kind = K::Number, .default_value = 50.0,
     .min = gt(0),
     .description = "cells farther than this from every transect are not assessed (nodata); "
                    "at least half the spacing of neighbouring transects, or the cells between "
                    "them are left out"},
    {.key = "map.intensity_rules", .kind = K::String, .default_value = std::monostate{},
     .path = true,
     .description = "intensity class rule file (TOML, docs/maps.md); default: "
                    "data/intensity/swiss-debris-flow.toml (BUWAL 1997 / FOEN)"},
    {.key = "map.field_file", .kind = K::String, .default_value = std::monostate{},
     .path = true,
     .description = "observed extent and deposits (any OGR format) to validate the maps "
                    "against (`runout validate`)"},
    {.key = "map.max_raster_cells", .kind = K::Integer, .default_value = std::int64_t{100'000'000},
     .min = ge(1), .max = le(2'000'000'000.0),
     .description = "largest number of cells of the hazard rasters (columns x rows at "
                    "cell_size_m over the DEM), checked before any raster is made; a larger "
                    "grid is refused. About 60 bytes of memory per cell were measured in "
                    "`runout map`, so the default needs about 6 GB"},
    {.key = "map.impact_threshold_m", .unit = "m", .kind = K::Number, .default_value = 0.5,
     .min = gt(0),
     .description = "impact area (runout_extent.gpkg, runout length): max flow height >= this"},
    {.key = "map.deposit_threshold_m", .unit = "m", .kind = K::Number, .default_value = 0.5,
     .min = gt(0), .description = "deposit area (runout_extent.gpkg): deposit depth >= this"},
  }});

  s.push_back({"ensemble", SectionSpec::Table, false,
               "`runout map`: members that vary options, to per-cell probabilities of "
               "exceeding each intensity class (docs/maps.md)", {
    {.key = "ensemble.vary", .kind = K::StringArray, .min_items = 1, .required = true,
     .description = "options varied over the members, each 'KEY=V1,V2,...' or "
                    "'K1,K2=A1:A2,B1:B2' as `runout study --vary` takes them (e.g. "
                    "'trigger.bond_strength_factor=0.7,0.8,0.9'); several make every "
                    "combination; transects, [map] and [ensemble] cannot be varied"},
    {.key = "ensemble.zip", .kind = K::Bool, .default_value = false,
     .description = "pair the values of the vary entries in order (a sample given member by "
                    "member) instead of taking every combination (a grid)"},
    {.key = "ensemble.samples", .kind = K::Integer, .default_value = std::int64_t{0},
     .min = ge(0), .max = le(10000),
     .description = "0: the members are the given values; N > 0: a Latin hypercube sample of "
                    "N members, each vary entry then a range 'KEY=LO..HI' (uniform)"},
    {.key = "ensemble.seed", .kind = K::Integer, .default_value = std::int64_t{1}, .min = ge(0),
     .description = "seed of the Latin hypercube sample (samples > 0)"},
  }});
  return s;
}

}  // namespace

const std::vector<SectionSpec>& scenario_schema() {
  static const std::vector<SectionSpec> schema = build();
  return schema;
}

}  // namespace runout::scenario
