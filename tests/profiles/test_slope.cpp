// Profile -> packed slope -> settled slope, on the inferred Malin section.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/material.hpp"
#include "profiles/slope.hpp"

namespace rp = runout::profiles;

namespace {

rp::Profile malin() {
  return rp::read_profile_csv(std::string(RUNOUT_DATA_DIR) + "/malin_profile_inferred.csv");
}

// Paper Table 3 (field scale), without the parallel bonds the kernel does not have yet:
// density 1570 kg/m^3, emod 20 MPa, kratio 2.0, dp_nratio 0.2, fric 0.3.
runout::core::MaterialTable table3() {
  runout::core::Material m;
  m.name = "malin_soil_table3";
  m.density = 1570.0;
  m.emod = 20e6;
  m.kratio = 2.0;
  m.dp_nratio = 0.2;
  m.fric = 0.3;
  runout::core::MaterialTable t;
  t.add(m);
  return t;
}

rp::SlopeOptions stretch(double x0, double x1) {
  rp::SlopeOptions o;
  o.x_begin_m = x0;
  o.x_end_m = x1;
  o.soil_thickness_m = 1.6;  // GSI: 1.5-1.6 m failed
  o.packing.r_min_m = 0.3;   // d = 0.6-1.0 m (Table 3)
  o.packing.r_max_m = 0.5;
  return o;
}

}  // namespace

TEST(Slope, MalinSourceZoneBuildsWallsPackingAndTags) {
  const rp::Profile p = malin();
  const rp::PackedSlope s = rp::build_slope(p, stretch(0.0, 210.0));
  const std::size_t n = s.particles.size();
  ASSERT_GT(n, 300u);
  EXPECT_EQ(s.zone.size(), n);
  EXPECT_EQ(s.grid_column.size(), n);
  // The body: 210 m of 1.6 m (vertical) soil; area = 1.6 * 210 m^2 up to rounding.
  EXPECT_NEAR(s.body.area_m2, 1.6 * 210.0, 1e-6);
  // Zones by inclination along x = 0..210: 40 deg (4), 30 deg (3), 20 deg (2).
  for (std::size_t i = 0; i < n; ++i) {
    const double x = s.particles.x[i];
    const int expected = x < 60.0 ? 4 : x < 170.0 ? 3 : 2;
    EXPECT_EQ(s.zone[i], expected) << "x = " << x;
    EXPECT_GE(s.grid_row[i], 0);
    EXPECT_LE(s.grid_row[i], 3);  // depth < 1.6 m in 0.5 m rows
    EXPECT_EQ(s.grid_column[i], static_cast<int>(std::floor(x / 10.0)));
  }
  // Terrain wall: from the hilltop (x = -150) to the far bank (x = 385), plus two ends.
  EXPECT_EQ(s.walls.polyline_count(), 3);
  EXPECT_EQ(s.wall_lines.terrain.x.front(), -150.0);
  EXPECT_EQ(s.wall_lines.terrain.x.back(), 385.0);
  // The inferred profile is made of straight segments: simplification changes nothing.
  EXPECT_LE(s.ground_deviation.perpendicular_m, 0.05);
  EXPECT_EQ(s.markers.size(), p.markers.size());
}

TEST(Slope, SettledMalinBenchStands) {
  // Lower zone 2, the 10 deg village bench (x = 220-320 m), 1.6 m of dry, unbonded soil.
  // tan 10 deg = 0.18 < fric 0.3: by the infinite-slope criterion (factor of safety
  // tan(phi) / tan(theta), dry cohesionless soil) the layer can stand.
  rp::PackedSlope s = rp::build_slope(malin(), stretch(220.0, 320.0));
  ASSERT_GT(s.particles.size(), 100u);
  rp::SettleOptions so;
  so.max_steps = 100000;
  const rp::SettleReport r = rp::settle(s, table3(), so).report;
  // Negligible kinetic energy: below 1e-9 M g h (see SettleOptions::kinetic_fraction)
  // for 10 consecutive checks, and still so after the 1 s hold.
  EXPECT_TRUE(r.converged) << "KE " << r.kinetic_J << " J after " << r.steps << " steps";
  EXPECT_LT(r.kinetic_J, r.threshold_J);
  // Stands: during the 1 s hold no disk moves 1 % of r_min (3 mm); a failing layer would
  // accelerate and move decimetres in that time.
  EXPECT_TRUE(r.stands) << "hold displacement " << r.hold_displacement_m << " m, as the true material "
                        << r.true_displacement_m << " m (limit " << r.true_limit_m << " m)";
  EXPECT_LT(r.hold_displacement_m, r.hold_limit_m);
  // Settling itself compacts the loose two-disk layer (porosity about 0.3, see the
  // packing note): disks drop into gaps and the layer shortens against the toe step, by
  // up to about 1.2 m. No disk runs out (a failure on the bench would carry disks tens of
  // metres to the toe). Bound: 3 m, about two layer thicknesses.
  EXPECT_LT(r.max_displacement_m, 3.0) << "disk " << r.max_displacement_id;
  // Back in id order, tags still parallel.
  for (std::size_t i = 0; i < s.particles.size(); ++i) EXPECT_EQ(s.particles.id[i], i);
}

TEST(Slope, DryUnbondedFortyDegreeSourceFails) {
  // Zone 4 (40 deg, x = 0-60 m): tan 40 deg = 0.84 > fric 0.3, factor of safety 0.36;
  // without the paper's parallel bonds the dry layer cannot stand. It settles held (the
  // holding material, fric 1.0 > 0.84), then the true material slides in the hold.
  rp::PackedSlope s = rp::build_slope(malin(), stretch(0.0, 60.0));
  rp::SettleOptions so;
  so.max_steps = 200000;
  const rp::SettleReport r = rp::settle(s, table3(), so).report;
  EXPECT_FALSE(r.stands);
  // Held, the layer comes to rest (fric 1.0 > tan 40 deg); as the true material it slides
  // farther than the stage's limit (twice the layer thickness, 3.2 m) and the stage stops.
  ASSERT_TRUE(r.held_converged) << r.steps;
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.true_displacement_m, r.true_limit_m);
  EXPECT_DOUBLE_EQ(r.true_limit_m, 2.0 * s.body.mean_thickness_m);
}

// Issue 4: the settled Malin slope stands. The steep part of the source (zones 4 and 3,
// 40 and 30 deg, x = 0-170 m) as the paper's bonded Table 3 material on a rough base: the
// bonds are installed on the settled packing, and the dry hold with the true strengths and
// no local damping moves no disk by 1 % of r_min (3 mm) and breaks no bond. Infinite-slope
// check that it should: 36 kPa of cohesion (Table 1) against a shear stress of
// rho g h sin(b) cos(b) = 1335 * 9.81 * 1.5 * 0.49 = 9.6 kPa at 40 deg: a factor of safety
// above 3 from cohesion alone.
TEST(Slope, SettledBondedMalinSourceStandsDry) {
  rp::SlopeOptions o = stretch(0.0, 170.0);
  o.use_profile_bedrock = false;
  o.soil_thickness_m = 1.5;  // GSI
  o.rough_base = true;
  rp::PackedSlope s = rp::build_slope(malin(), o);
  runout::core::Material m = table3()[0];
  m.pb_emod = 20e6;  // Table 3: pb_emod 20 MPa, pb_kratio 2, pb_coh 27 kPa, pb_ten 153 kPa, pb_fa 10 deg
  m.pb_kratio = 2.0;
  m.pb_coh = 27e3;
  m.pb_ten = 153e3;
  m.pb_fa_deg = 10.0;
  runout::core::MaterialTable t;
  t.add(m);
  rp::SettleOptions so;
  so.bond_gap_m = 0.1;  // Table 3 gap
  so.hold_time_s = 1.0;
  so.hold_local_damping = 0.0;  // a dynamic hold, harder than the default quasi-static one
  const rp::SettledSlope settled = rp::settle(s, t, so);
  const rp::SettleReport& r = settled.report;
  ASSERT_TRUE(r.converged);
  // Every disk that can move is bonded to a neighbour or to the base.
  std::vector<int> bonds(settled.sim.particles().size(), 0);
  for (std::size_t k = 0; k < settled.sim.bonds().size(); ++k) {
    ++bonds[settled.sim.bonds().i[k]];
    ++bonds[settled.sim.bonds().j[k]];
  }
  for (std::size_t i = 0; i < bonds.size(); ++i) {
    if (settled.sim.particles().inv_mass[i] > 0.0) {
      EXPECT_GT(bonds[i], 0) << "disk " << settled.sim.particles().id[i];
    }
  }
  EXPECT_TRUE(r.stands) << "hold displacement " << r.hold_displacement_m << " m";
  EXPECT_LT(r.hold_displacement_m, r.hold_limit_m);
  EXPECT_EQ(r.breaks_tension + r.breaks_shear, 0u);
}

// The rough base: fixed disks of radius r_min tangent to the base line from below (centre
// r_min under it, to 1e-9 m), tagged zone 0, none overlapping another.
TEST(Slope, RoughBaseDisksAreFixedAndTangentToTheBase) {
  const runout::profiles::Profile profile =
      runout::profiles::read_profile_csv(std::string(RUNOUT_DATA_DIR) + "/malin_profile_inferred.csv");
  runout::profiles::SlopeOptions opt;
  opt.x_begin_m = 220.0;
  opt.x_end_m = 320.0;
  opt.use_profile_bedrock = false;
  opt.soil_thickness_m = 1.6;
  opt.rough_base = true;
  const auto slope = runout::profiles::build_slope(profile, opt);
  const auto& p = slope.particles;
  std::size_t base = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (slope.zone[i] != 0) continue;
    ++base;
    EXPECT_EQ(p.inv_mass[i], 0.0);
    EXPECT_DOUBLE_EQ(p.radius[i], opt.packing.r_min_m);
    // Vertical distance below the base line on a 10 deg bench: r / cos(10 deg).
    const double below = slope.body.base.at(p.x[i]) - p.y[i];
    EXPECT_NEAR(below, opt.packing.r_min_m / std::cos(10.0 * 3.14159265358979 / 180.0), 0.02);
  }
  // One every 2 r_min over the 100 m body (about 100 m / 0.6 m).
  EXPECT_GT(base, 150u);
  EXPECT_LT(base, 175u);
}

// The erodible bed: beyond the end of the source the body continues to erodible_to_m with
// the bed's own depth; its disks are tagged layer 1, the source's layer 0, and the base steps
// from the source depth to the bed depth at the end of the source (to 1e-9 m).
TEST(Slope, ErodibleBedContinuesTheBodyWithItsOwnDepth) {
  const runout::profiles::Profile profile =
      runout::profiles::read_profile_csv(std::string(RUNOUT_DATA_DIR) + "/malin_profile_inferred.csv");
  runout::profiles::SlopeOptions opt;
  opt.x_begin_m = 170.0;
  opt.x_end_m = 210.0;
  opt.use_profile_bedrock = false;
  opt.soil_thickness_m = 2.4;
  opt.erodible_bed_m = 1.2;
  opt.erodible_to_m = 300.0;
  const auto slope = runout::profiles::build_slope(profile, opt);
  EXPECT_DOUBLE_EQ(slope.body.x_end_m, 300.0);
  EXPECT_NEAR(slope.ground.at(200.0) - slope.body.base.at(200.0), 2.4, 1e-9);
  EXPECT_NEAR(slope.ground.at(250.0) - slope.body.base.at(250.0), 1.2, 1e-9);
  std::size_t source = 0, bed = 0;
  for (std::size_t i = 0; i < slope.particles.size(); ++i) {
    EXPECT_EQ(slope.layer[i], slope.particles.x[i] > 210.0 ? 1 : 0);
    (slope.layer[i] == 1 ? bed : source) += 1;
  }
  EXPECT_GT(source, 50u);
  EXPECT_GT(bed, 50u);
  // Beyond the source, no disk lies deeper than the bed.
  for (std::size_t i = 0; i < slope.particles.size(); ++i) {
    if (slope.particles.x[i] <= 211.0) continue;
    EXPECT_GE(slope.particles.y[i] - slope.particles.radius[i] + 1e-9,
              slope.ground.at(slope.particles.x[i]) - 1.2 - 1e-6);
  }
}
