#pragma once
// What a run records while it simulates a cross-section: time series of energy and of the
// front, along-station envelopes (max flow height, max velocity, max pressure, arrival
// time, final deposit depth) and particle snapshots. Pure computation on the kernel's
// state; the writers are in app/io/run_h5.* and app/run/run_outputs.*.
//
// Depth convention (docs/outputs.md): vertical. A station bin of width ds holds the area of
// every disk part between its edges (exact circular-segment areas); the bulk thickness of
// a set of disks there is that area / (ds * (1 - porosity)): the vertical depth the same
// material has at the packing's porosity. The base of the soil is a fixed wall, so the
// change of bulk thickness is the change of the surface: deposit depth = final surface
// minus pre-failure ground, vertical.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/simulation.hpp"
#include "core/state_visitor.hpp"
#include "profiles/geometry.hpp"

namespace runout::run {

struct RecorderOptions {
  double x_begin_m = 0.0;            ///< first station bin edge [m]
  double x_end_m = 0.0;              ///< last station bin edge [m]
  double spacing_m = 1.0;            ///< bin width [m]
  double porosity = 0.15;            ///< 2D porosity of the bulk material [-]
  double density_kg_m3 = 1570.0;     ///< particle density [kg/m^3]
  double arrival_threshold_m = 0.3;  ///< flow height that marks arrival [m]
  double moving_speed_m_s = 0.1;     ///< faster than this = flowing [m/s]
  double source_toe_m = 0.0;         ///< downslope end of the source (front at t = 0) [m]
};

/// Along-station envelopes; one entry per bin.
struct Envelopes {
  std::vector<double> station_m;          ///< bin centre [m]
  std::vector<double> ground_z_m;         ///< pre-failure ground at the centre [m]
  std::vector<double> initial_thickness_m;  ///< bulk thickness of mobile soil at t = 0 [m]
  std::vector<double> final_thickness_m;    ///< ... at the end [m]
  /// max over time of the flowing bulk thickness [m]; flowing = faster than
  /// moving_speed_m_s and moved more than its own diameter since the trigger
  std::vector<double> max_flow_height_m;
  std::vector<double> max_velocity_m_s;   ///< max over time of the mean speed of flowing disks [m/s]
  std::vector<double> max_pressure_pa;    ///< max over time of rho_bulk v^2 [Pa]
  std::vector<double> arrival_time_s;     ///< first time the flow height >= threshold; NaN: never
  [[nodiscard]] std::size_t size() const { return station_m.size(); }
  /// final surface minus pre-failure ground [m], negative where material left.
  [[nodiscard]] double surface_change_m(std::size_t k) const {
    return final_thickness_m[k] - initial_thickness_m[k];
  }
};

struct Series {
  std::vector<double> time_s;
  std::vector<double> ke_translational_J, ke_rotational_J, potential_J, strain_J,
      dissipated_J, work_external_J;   ///< per metre of width [J]
  std::vector<double> front_m;         ///< station of the farthest moved disk's leading edge [m]
  std::vector<double> max_speed_m_s;   ///< fastest disk [m/s]
  std::vector<double> contacts, bonds, flowing;  ///< counts
};

/// Particle state at one time, by particle id.
struct Snapshot {
  double time_s = 0.0;  ///< after the trigger [s]
  std::vector<double> x, y, vx, vy, omega, radius;
  std::vector<std::uint32_t> id;
};

class Recorder {
 public:
  /// `initial` is the state at the trigger, in any order (ids 0..N-1).
  Recorder(const RecorderOptions& opt, const profiles::Polyline& ground,
           const core::Particles& initial);

  /// Updates the series and envelopes with the state at time t after the trigger [s].
  void record(const core::Simulation& sim, double t_s);
  /// Adds a snapshot at time t [s].
  void snapshot(const core::Simulation& sim, double t_s);
  /// Final thickness from the last state.
  void finish(const core::Simulation& sim);

  [[nodiscard]] const Envelopes& envelopes() const { return env_; }
  [[nodiscard]] const Series& series() const { return series_; }
  [[nodiscard]] const std::vector<Snapshot>& snapshots() const { return snaps_; }
  [[nodiscard]] const RecorderOptions& options() const { return opt_; }
  /// Initial positions by id [m].
  [[nodiscard]] const std::vector<double>& x0() const { return x0_; }
  [[nodiscard]] const std::vector<double>& y0() const { return y0_; }
  [[nodiscard]] double peak_kinetic_J() const { return peak_ke_; }

  /// Bulk thickness per station bin of the mobile disks of `p` (inv_mass > 0) [m], as the
  /// envelopes use it.
  [[nodiscard]] std::vector<double> bulk_thickness(const core::Particles& p) const;

  /// Checkpoint state (series, envelopes, snapshots, peak).
  void visit_state(core::StateVisitor& v);

 private:
  /// Bulk thickness per bin of the disks for which select(i) is true [m]; also the
  /// area-weighted sum of mass * speed and of mass per bin.
  template <class Select>
  void bin(const core::Particles& p, Select select, std::vector<double>& thickness,
           std::vector<double>* mass_speed, std::vector<double>* mass) const;

  RecorderOptions opt_;
  Envelopes env_;
  Series series_;
  std::vector<Snapshot> snaps_;
  std::vector<double> x0_, y0_, r_;
  double peak_ke_ = 0.0;
  std::vector<double> h_, ms_, m_;  // scratch
};

/// Area of a disk of radius r centred at xc between x = a and x = b (a <= b) [m^2].
double disk_area_between(double xc, double r, double a, double b);

}  // namespace runout::run
