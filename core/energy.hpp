#pragma once
// Energy bookkeeping [J per metre of thickness]. The balance
//   kinetic + potential + strain + attraction + dissipated
//     = initial total + work by moving walls + external work + pore-water work
// holds to the integrator's accuracy.
namespace runout::core {

struct Energy {
  double kinetic_translational = 0.0;  ///< sum 0.5 m v^2 [J]
  double kinetic_rotational = 0.0;     ///< sum 0.5 I omega^2 [J]
  double potential = 0.0;              ///< gravitational, -sum m g.x [J]
  double strain = 0.0;                 ///< stored in contact springs (normal, shear, rolling) [J]
  double potential_attraction = 0.0;   ///< potential of the short-range attraction, <= 0 [J]
  double dissipated_dashpot = 0.0;     ///< normal and shear dashpots [J]
  double dissipated_friction = 0.0;    ///< Coulomb slip [J]
  double dissipated_rolling = 0.0;     ///< rolling-resistance slip [J]
  double dissipated_local_damping = 0.0;  ///< PFC local (non-viscous) damping [J]
  double released_bond_breakage = 0.0;  ///< strain energy of bonds when they broke [J]
  double dissipated_pore_drag = 0.0;   ///< linear drag of the pore water (PoreWater::drag) [J]
  /// Kinetic energy of disks when they were put to sleep (SleepOptions; 0 without) [J]
  double dissipated_sleep = 0.0;
  double work_walls = 0.0;             ///< work done on the particles by moving walls [J]
  double work_external = 0.0;          ///< work of the external forces (Particles::fx_ext) [J]
  double work_pore_water = 0.0;        ///< work of buoyancy and seepage forces [J]

  [[nodiscard]] double kinetic() const { return kinetic_translational + kinetic_rotational; }
  [[nodiscard]] double dissipated() const {
    return dissipated_dashpot + dissipated_friction + dissipated_rolling +
           dissipated_local_damping + released_bond_breakage + dissipated_pore_drag +
           dissipated_sleep;
  }
  /// Conserved quantity: constant in time up to integration error.
  [[nodiscard]] double balance() const {
    return kinetic() + potential + strain + potential_attraction + dissipated() - work_walls -
           work_external - work_pore_water;
  }
};

}  // namespace runout::core
