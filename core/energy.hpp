#pragma once
// Energy bookkeeping [J per metre of thickness]. With fixed walls the balance
//   kinetic + potential + strain + dissipated = initial total + work by moving walls
// holds to the integrator's accuracy.
namespace runout::core {

struct Energy {
  double kinetic_translational = 0.0;  ///< sum 0.5 m v^2 [J]
  double kinetic_rotational = 0.0;     ///< sum 0.5 I omega^2 [J]
  double potential = 0.0;              ///< gravitational, -sum m g.x [J]
  double strain = 0.0;                 ///< stored in contact springs (normal, shear, rolling) [J]
  double dissipated_dashpot = 0.0;     ///< normal and shear dashpots [J]
  double dissipated_friction = 0.0;    ///< Coulomb slip [J]
  double dissipated_rolling = 0.0;     ///< rolling-resistance slip [J]
  double dissipated_local_damping = 0.0;  ///< PFC local (non-viscous) damping [J]
  double released_bond_breakage = 0.0;  ///< strain energy of bonds when they broke [J]
  double work_walls = 0.0;             ///< work done on the particles by moving walls [J]
  double work_external = 0.0;          ///< work of the external forces (Particles::fx_ext) [J]

  [[nodiscard]] double kinetic() const { return kinetic_translational + kinetic_rotational; }
  [[nodiscard]] double dissipated() const {
    return dissipated_dashpot + dissipated_friction + dissipated_rolling +
           dissipated_local_damping + released_bond_breakage;
  }
  /// Conserved quantity: constant in time up to integration error.
  [[nodiscard]] double balance() const {
    return kinetic() + potential + strain + dissipated() - work_walls - work_external;
  }
};

}  // namespace runout::core
