#pragma once
// Whether a packing has been static for a while after its trigger (`run.stop_static_s`), so
// that its run can end early instead of simulating the whole duration: a slope that stands,
// or a deposit that has come to rest. After the trigger the loads are constant (gravity,
// buoyancy and seepage of core/pore_water.hpp, fixed walls; a ramped trigger is waited
// out), and the model has no time-dependent weakening: a bond breaks only under load
// (core/contact_bond.hpp), a contact slides only at its Coulomb limit. A window of
// `window_s` simulated seconds in which no bond broke, no disk was flowing (Recorder: faster
// than output.moving_speed_m_s and moved more than its diameter since the trigger) and no
// disk moved more than its own radius from where it was at the window's start is a packing
// in equilibrium, up to rattlers trembling in their pores. A window that fails restarts at
// that record. The state is visited by checkpoints, so a resumed run stops at the same step
// as an uninterrupted one.
#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "core/state_visitor.hpp"

namespace runout::run {

class StaticWatch {
 public:
  explicit StaticWatch(double window_s) : window_s_(window_s) {}

  /// At a record at `step` (after the trigger; `dt_s` the step). `eligible`: the trigger is
  /// fully applied and the first second after it is over (as for the at-rest stop); while
  /// not, no window is open. `flowing` and `bonds`: the record's counts. Returns true when
  /// the packing has been static for the whole window.
  bool is_static(std::uint64_t step, double dt_s, bool eligible, double flowing, double bonds,
                 const core::Particles& p);

  /// The largest displacement over the last complete window, in radii of the disk (for
  /// reports); 0 before a window completed.
  [[nodiscard]] double last_window_radii() const { return last_radii_; }

  void visit_state(core::StateVisitor& v);

 private:
  void open(std::uint64_t step, double bonds, const core::Particles& p);

  double window_s_;
  bool open_ = false;
  std::uint64_t start_step_ = 0;
  double start_bonds_ = 0.0;
  std::vector<double> x0_, y0_;  ///< positions at the window's start, by particle id [m]
  double last_radii_ = 0.0;
};

}  // namespace runout::run
