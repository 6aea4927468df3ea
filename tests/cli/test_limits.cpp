// The particle estimate behind run.max_particles (app/limits.hpp) against the packing it
// stands for: profiles::build_slope on the same profile and options.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "app/limits.hpp"
#include "profiles/slope.hpp"

namespace {

namespace ra = runout::app;
namespace rp = runout::profiles;

rp::Profile incline() {  // 20 deg over 60 m, then flat: a body 4 diameters thick fits
  rp::Profile p;
  p.source = "test incline";
  const double t = std::tan(20.0 * M_PI / 180.0);
  p.x = {0.0, 60.0, 100.0};
  p.z = {60.0 * t, 0.0, 0.0};
  return p;
}

rp::SlopeOptions options() {
  rp::SlopeOptions so;
  so.x_begin_m = 5.0;
  so.x_end_m = 45.0;
  so.use_profile_bedrock = false;
  so.soil_thickness_m = 2.0;
  so.packing.r_min_m = 0.1;
  so.packing.r_max_m = 0.15;
  so.packing.target_porosity = 0.15;
  return so;
}

}  // namespace

TEST(Limits, DiskCountIsAreaTimesSolidFractionOverMeanDiskArea) {
  // Radii uniform in [0.1, 0.3]: E[r^2] = (0.01 + 0.03 + 0.09) / 3 = 0.04333 m^2, so 10 m^2
  // at porosity 0.2 holds 8 / (pi 0.04333) = 58.77 disks (exact arithmetic, 1e-9 relative).
  EXPECT_NEAR(ra::estimated_disks(10.0, 0.1, 0.3, 0.2), 8.0 / (M_PI * 0.13 / 3.0), 1e-9);
}

TEST(Limits, EstimateBoundsTheParticlesThePackingMakes) {
  const rp::Profile p = incline();
  for (bool rough : {false, true}) {
    rp::SlopeOptions so = options();
    so.rough_base = rough;
    const ra::ParticleEstimate e = ra::estimate_particles(p, so);
    EXPECT_NEAR(e.source_area_m2, 2.0 * 40.0, 1e-9);  // vertical thickness x length
    const rp::PackedSlope s = rp::build_slope(p, so);
    const double n = static_cast<double>(s.particles.size());
    const double drawn = static_cast<double>(s.packing.drawn) + e.base_disks;
    // The packing draws radii until their disk area reaches (1 - porosity) of the body, so
    // `drawn` differs from the estimate only by the last disk and the spread of r^2 over
    // ~1 400 draws (sd(r^2) / mean(r^2) / sqrt(N) = 0.2 / 37 = 0.5 %): 2 % allowed. Disks
    // are then only left out or removed, never added, so the estimate bounds the count from
    // above (2 % slack, as before); in a body 8 mean diameters thick the losses at its
    // boundary stay under 10 % (here the porosity reached is about 0.18, not 0.15).
    EXPECT_NEAR(e.particles, drawn, 0.02 * drawn) << "rough base " << rough;
    EXPECT_GE(e.particles, n * 0.98) << "rough base " << rough;
    EXPECT_LE(e.particles, n * 1.10) << "rough base " << rough << ": " << s.packing.note;
    if (rough) {
      // The base row: one disk per smallest diameter along the 40 m / cos 20 deg of base.
      const auto base = std::count(s.layer.begin(), s.layer.end(), 2);
      EXPECT_NEAR(e.base_disks, static_cast<double>(base), 2.0);
    }
  }
}

TEST(Limits, ParticleLimitNamesTheFileTheValueAndTheOption) {
  try {
    ra::check_particle_limit("/x/s.toml", "transect 't'", 5.0e6, 4'000'000, "detail");
    FAIL() << "no LimitError";
  } catch (const ra::LimitError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/x/s.toml: transect 't': about 5 000 000 particles (detail)"),
              std::string::npos) << m;
    EXPECT_NE(m.find("exceed run.max_particles = 4 000 000"), std::string::npos) << m;
    EXPECT_NE(m.find("raise run.max_particles in /x/s.toml"), std::string::npos) << m;
  }
  // At the limit: accepted.
  EXPECT_NO_THROW(ra::check_particle_limit("/x/s.toml", "t", 4.0e6, 4'000'000, ""));
}
