#include "app/run/trigger.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace runout::run {

namespace {
// The water table as a polyline: the pre-failure ground lowered by `depth_m` (vertical).
void surface_below_ground(const profiles::Polyline& ground, double depth_m, std::vector<double>& x,
                          std::vector<double>& y) {
  x = ground.x;
  y = ground.z;
  for (double& v : y) v -= depth_m;
}
}  // namespace

TriggerDriver::TriggerDriver(const scenario::Trigger& trigger, const profiles::PackedSlope& slope,
                             double soil_thickness_m, double porosity)
    : trigger_(trigger), ground_(slope.ground), soil_thickness_m_(soil_thickness_m),
      porosity_(porosity) {
  using K = scenario::Trigger::Kind;
  const std::string ramp = trigger_.ramp_s > 0.0 ? fmt::format(", ramped over {} s", trigger_.ramp_s)
                                                 : std::string(", at once");
  switch (trigger_.kind) {
    case K::Saturation:
      description_ = std::string("saturation: every disk (slope and debris) under water: buoyancy rho_w g V, and "
                     "slope-parallel seepage i = sin(theta) of the ground above (core/pore_water.hpp)") +
                     (trigger_.seepage_in_debris ? " on every disk" : " below the pre-failure ground only") +
                     ramp + (trigger_.ramp_s > 0.0 ? " (the water table rises from the soil's base to the ground)" : "");
      break;
    case K::PhreaticRise:
      description_ = fmt::format("phreatic rise: the water table rises from the soil's base ({} m "
                                 "below the ground) to {} m below the ground, with buoyancy and "
                                 "slope-parallel seepage", soil_thickness_m_, trigger_.phreatic_depth_m) + ramp;
      break;
    case K::BondDegradation:
      description_ = fmt::format("bond degradation: pb_coh and pb_ten of every bond drop to {} of "
                                 "their value", trigger_.bond_strength_factor) + ramp;
      break;
  }
  if (trigger_.kind != K::BondDegradation && trigger_.bond_strength_factor < 1.0)
    description_ += fmt::format("; wetting weakens every bond: pb_coh and pb_ten drop to {} of their "
                                "value", trigger_.bond_strength_factor);
}

void TriggerDriver::apply(core::Simulation& sim, double t_s) {
  using K = scenario::Trigger::Kind;
  const double f = trigger_.ramp_s > 0.0 ? std::clamp(t_s / trigger_.ramp_s, 0.0, 1.0) : 1.0;
  if (f == applied_fraction_) return;
  if (trigger_.bond_strength_factor < 1.0) {
    // Strength goes from 1 to the factor; scale by the ratio to what is applied already.
    const double before = applied_fraction_ < 0.0 ? 1.0 : 1.0 - applied_fraction_ * (1.0 - trigger_.bond_strength_factor);
    const double now = 1.0 - f * (1.0 - trigger_.bond_strength_factor);
    if (before > 0.0) sim.scale_bond_strength(now / before);
  }
  if (trigger_.kind != K::BondDegradation) {
    core::PoreWater w;
    // Seepage per bulk volume i gamma_w (Craig): a disk's share of the bulk volume is its
    // area / (1 - n), n the packing's 2D porosity.
    w.porosity = porosity_;
    w.seepage = core::PoreWater::Seepage::SlopeParallel;
    const double base = soil_thickness_m_;
    const double top = trigger_.kind == K::Saturation ? 0.0 : std::min(base, trigger_.phreatic_depth_m);
    const double depth = base + f * (top - base);
    surface_below_ground(ground_, depth, w.surface_x_m, w.surface_y_m);
    // Saturated debris: once the table is at the ground, everything is under water, including
    // debris that runs out above the pre-failure ground.
    w.saturated_all = trigger_.kind == K::Saturation && f >= 1.0;
    w.seepage_below_surface_only = !trigger_.seepage_in_debris;
    sim.set_pore_water(std::move(w));
  }
  applied_fraction_ = f;
}

}  // namespace runout::run
