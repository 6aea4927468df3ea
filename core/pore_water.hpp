#pragma once
// Pore-water forces on the particles of a saturated slope (Simulation::set_pore_water).
//
// A mobile particle whose centre lies below the phreatic surface (or every mobile particle,
// with saturated_all; fixed particles feel nothing) feels, per metre of thickness:
//  (a) buoyancy      F_b = -rho_w V g                 (Archimedes, g the gravity vector)
//  (b) seepage       F_s = rho_w |g| i V_s d          (the seepage force j = i gamma_w per
//                                                      unit volume of soil of soil-mechanics
//                                                      texts, e.g. Craig's Soil Mechanics)
//  (c) drag          F_d = -drag V v                  (optional linear drag, off by default)
// with V = pi r^2 the disk's solid volume (area per metre of thickness, the volume the
// mass m = rho_s pi r^2 uses), and V_s = V / (1 - porosity) the particle's share of the bulk
// volume for the seepage force (porosity = 0 by default: V_s = V).
//
// Why V and not a bulk share for buoyancy: buoyancy acts on the solid volume only, exactly.
// The seepage force j = i gamma_w acts per unit volume of soil (solid + pores), so on a
// particle it is i gamma_w V/(1 - n). A 2D disk packing has a porosity (~0.1-0.2) unrelated
// to the 3D soil's (~0.4), so the kernel does not guess n: with the default n = 0 the
// driving force of a saturated infinite slope is rho_s g V sin(beta) per particle (weight
// less buoyancy plus seepage), against gamma_sat z sin(beta) per bulk volume in the
// continuum; pass the soil's porosity to get the continuum's seepage force instead.
//
// Seepage direction and gradient:
//  - SlopeParallel (default): the flow net of an infinite slope with slope-parallel
//    seepage: flow parallel to the local phreatic segment, downhill, with hydraulic
//    gradient i = sin(theta), theta the segment's inclination to the horizontal (the plane
//    normal to g). As a vector, F_s = rho_w V_s (t . g) t with t the unit tangent of the
//    segment above the particle. Needs the surface polyline.
//  - Fixed: a user direction (normalised here) and gradient i.
//  - None: buoyancy only (hydrostatic water).
//
// The surface is a polyline y(x) with strictly increasing x; beyond its ends it continues
// flat at the end heights (no slope-parallel seepage there). Each particle is looked up
// every step (binary search), so particles change state as they move.
//
// Drag: linear in the particle velocity relative to still water, F_d = -drag V v. drag
// [kg/(m^3 s)] is the drag per unit solid volume. For a skeleton of porosity n and
// intrinsic permeability kappa [m^2] moving through still water of viscosity mu_w, Darcy's
// law makes the interaction force per unit bulk volume n^2 mu_w / kappa times the relative
// velocity, so drag = n^2 mu_w / (kappa (1 - n)). The explicit update needs
// drag * dt / rho_s < 1 (checked).
//
// Not modelled: pore pressure generation by deformation (undrained loading, liquefaction),
// suction above the phreatic line, water flowing with the particles, and fluid forces on
// walls. The forces do work, booked as Energy::work_pore_water (buoyancy, seepage) and
// Energy::dissipated_pore_drag (drag).
#include <algorithm>
#include <cstdint>
#include <vector>

namespace runout::core {

struct PoreWater {
  enum class Seepage : std::uint8_t { None, SlopeParallel, Fixed };

  double rho_w_kg_m3 = 1000.0;      ///< water density [kg/m^3]
  bool saturated_all = false;       ///< every particle is below the water table
  /// With saturated_all: seepage only below the phreatic surface; particles above it (debris
  /// that has run out over the ground) feel buoyancy but no seepage force, since the water in
  /// a moving debris mass moves with it rather than through it down the slope.
  bool seepage_below_surface_only = false;
  std::vector<double> surface_x_m;  ///< phreatic surface vertices, strictly increasing [m]
  std::vector<double> surface_y_m;  ///< phreatic surface heights [m]
  Seepage seepage = Seepage::SlopeParallel;
  double seepage_dir_x = 0.0;       ///< Fixed: seepage direction (normalised by the kernel) [-]
  double seepage_dir_y = 0.0;
  double seepage_gradient = 0.0;    ///< Fixed: hydraulic gradient i [-]
  double porosity = 0.0;            ///< seepage force on V/(1 - porosity); 0 = solid volume [-]
  double drag_kg_m3_s = 0.0;        ///< linear drag per unit solid volume; 0 = none [kg/(m^3 s)]
};

/// Checks the description; throws InputError naming the field, the value and what is valid.
void validate(const PoreWater& w);

/// Height of the phreatic surface at x and the unit tangent (tx, ty) of the segment there
/// (pointing towards +x); flat (t = (1, 0)) beyond the ends. Needs >= 2 vertices.
void phreatic_surface(const PoreWater& w, double x, double& y, double& tx, double& ty);

/// The phreatic surface with each segment's slope and unit tangent worked out once:
/// phreatic_surface() finds them at each call (a division and a hypot), and the kernel asks
/// for every wet disk at every step. at() gives the same numbers, bit for bit.
class PhreaticTable {
 public:
  PhreaticTable() = default;
  explicit PhreaticTable(const PoreWater& w);
  /// As phreatic_surface(w, x, y, tx, ty); needs >= 2 vertices.
  void at(double x, double& y, double& tx, double& ty) const {
    std::size_t hint = 0;
    at(x, y, tx, ty, hint);
  }
  /// The same, trying the segment of the last call first: hint is the index it found
  /// (0 before the first call; the caller keeps it). The same segment as a search, so the
  /// same bits; disks in cell order mostly share or neighbour their segment. Inline: the
  /// pore pass calls it for every mobile disk each step.
  void at(double x, double& y, double& tx, double& ty, std::size_t& hint) const {
    tx = 1.0;
    ty = 0.0;
    if (x <= x_.front()) {
      y = y_.front();
      return;
    }
    if (x >= x_.back()) {
      y = y_.back();
      return;
    }
    // k: the first vertex beyond x (upper_bound), 1 <= k < size here.
    std::size_t k = hint;
    if (!(k >= 1 && k < x_.size() && x_[k - 1] <= x && x < x_[k]))
      hint = k = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin());
    y = y_[k - 1] + (x - x_[k - 1]) * slope_[k - 1];
    tx = tx_[k - 1];
    ty = ty_[k - 1];
  }

 private:
  std::vector<double> x_, y_;         ///< the vertices [m]
  std::vector<double> slope_;         ///< per segment k-1..k: dy / dx [-]
  std::vector<double> tx_, ty_;       ///< per segment: unit tangent towards +x [-]
};

}  // namespace runout::core
