// Simulation::visit_state: the complete evolving state of a run, for exact checkpoints.
// Everything that step() reads and that is not rebuilt from the constructor's arguments is
// listed here; a restored simulation continues bit-identically (tests/core/test_state.cpp).
#include <stdexcept>

#include "core/simulation.hpp"
#include "core/state_visitor.hpp"

namespace runout::core {

namespace {

void visit_energy(StateVisitor& v, const char* name, Energy& e) {
  double* f[] = {&e.kinetic_translational, &e.kinetic_rotational, &e.potential, &e.strain,
                 &e.potential_attraction, &e.dissipated_dashpot, &e.dissipated_friction,
                 &e.dissipated_rolling, &e.dissipated_local_damping, &e.released_bond_breakage,
                 &e.dissipated_pore_drag, &e.dissipated_sleep, &e.work_walls, &e.work_external, &e.work_pore_water};
  constexpr std::size_t n = sizeof f / sizeof f[0];
  std::vector<double> a(n);
  for (std::size_t k = 0; k < n; ++k) a[k] = *f[k];
  v.item(name, a);
  if (!v.loading()) return;
  if (a.size() != n)
    throw std::runtime_error(std::string("state item '") + name + "': expected " +
                             std::to_string(n) + " values, got " + std::to_string(a.size()));
  for (std::size_t k = 0; k < n; ++k) *f[k] = a[k];
}

}  // namespace

void Simulation::visit_state(StateVisitor& v) {
  // Particles (current order; the kernel re-sorts them).
  v.item("p.x", p_.x);
  v.item("p.y", p_.y);
  v.item("p.vx", p_.vx);
  v.item("p.vy", p_.vy);
  v.item("p.omega", p_.omega);
  v.item("p.fx", p_.fx);
  v.item("p.fy", p_.fy);
  v.item("p.moment", p_.moment);
  v.item("p.radius", p_.radius);
  v.item("p.mass", p_.mass);
  v.item("p.inv_mass", p_.inv_mass);
  v.item("p.inv_inertia", p_.inv_inertia);
  v.item("p.material", p_.material);
  v.item("p.id", p_.id);
  v.item("p.fx_ext", p_.fx_ext);
  v.item("p.fy_ext", p_.fy_ext);
  // Walls (they may move).
  v.item("w.vx", w_.vx);
  v.item("w.vy", w_.vy);
  v.item("w.velocity_x", w_.velocity_x);
  v.item("w.velocity_y", w_.velocity_y);
  // Settings a run may change.
  v.scalar("s.gravity_x", s_.gravity_x);
  v.scalar("s.gravity_y", s_.gravity_y);
  v.scalar("s.local_damping", s_.local_damping);
  // Clock and search.
  v.scalar("time", time_);
  v.scalar("dt", dt_);
  v.scalar("skin", skin_);
  v.scalar("wall_shift", wall_shift_);
  v.scalar("max_disp", max_disp_);
  v.scalar("needs_rebuild", needs_rebuild_);
  v.scalar("forces_ready", forces_ready_);
  v.scalar("stats.rebuilds", stats_.rebuilds);
  v.scalar("stats.steps", stats_.steps);
  // Contact store with its history.
  v.item("pairs.row_start", pairs_.row_start);
  v.item("pairs.i", pairs_.i);
  v.item("pairs.j", pairs_.j);
  v.item("pairs.hist_t", pairs_.hist_t);
  v.item("pairs.hist_r", pairs_.hist_r);
  v.item("pairs.out_fx", pairs_.out_fx);
  v.item("pairs.out_fy", pairs_.out_fy);
  v.item("pairs.out_mi", pairs_.out_mi);
  v.item("pairs.out_mj", pairs_.out_mj);
  v.item("wc.start", wc_.start);
  v.item("wc.feature", wc_.feature);
  v.item("wc.hist_t", wc_.hist_t);
  v.item("wc.hist_r", wc_.hist_r);
  v.item("wc.touching", wc_.touching);
  v.item("bonds.i", bonds_.i);
  v.item("bonds.j", bonds_.j);
  v.item("bonds.fn", bonds_.fn);
  v.item("bonds.fs", bonds_.fs);
  v.item("bonds.mb", bonds_.mb);
  v.item("bonds.out_fx", bonds_.out_fx);
  v.item("bonds.out_fy", bonds_.out_fy);
  v.item("bonds.out_mi", bonds_.out_mi);
  v.item("bonds.out_mj", bonds_.out_mj);
  v.item("bonds.failed", bonds_.failed);
  v.item("bonds.strength", bonds_.strength);
  v.item("bonds.start", bonds_.start);
  v.item("bonds.index", bonds_.index);
  // Anchored disks, by id (anchor()); mapped to the restored order.
  v.item("anchored_by_id", anchored_id_);
  if (v.loading()) map_anchored();
  // Break log, as columns.
  {
    std::vector<double> t, x, y;
    std::vector<std::uint32_t> a, b;
    std::vector<std::uint8_t> mode;
    for (const BondBreak& k : breaks_) {
      t.push_back(k.time_s);
      x.push_back(k.x);
      y.push_back(k.y);
      a.push_back(k.id_i);
      b.push_back(k.id_j);
      mode.push_back(k.mode);
    }
    v.item("breaks.time_s", t);
    v.item("breaks.x", x);
    v.item("breaks.y", y);
    v.item("breaks.id_i", a);
    v.item("breaks.id_j", b);
    v.item("breaks.mode", mode);
    if (v.loading()) {
      if (x.size() != t.size() || y.size() != t.size() || a.size() != t.size() ||
          b.size() != t.size() || mode.size() != t.size())
        throw std::runtime_error("state: the break log's columns differ in length");
      breaks_.clear();
      for (std::size_t k = 0; k < t.size(); ++k) breaks_.push_back({t[k], x[k], y[k], a[k], b[k], mode[k]});
    }
  }
  // Wall grid (rebuilt with the lists; restored so the next rebuild happens when it would).
  v.scalar("wg.x0", wg_x0_);
  v.scalar("wg.y0", wg_y0_);
  v.scalar("wg.h", wg_h_);
  v.scalar("wg.nx", wg_nx_);
  v.scalar("wg.ny", wg_ny_);
  v.item("wg.start", wg_start_);
  v.item("wg.seg", wg_seg_);
  // Energy ledger.
  v.item("blk.dashpot", blk_dashpot_);
  v.item("blk.friction", blk_friction_);
  v.item("blk.rolling", blk_rolling_);
  v.item("blk.pore_work", blk_pore_work_);
  v.item("blk.pore_drag", blk_pore_drag_);
  // Pore water (set by a trigger during the run).
  v.scalar("pore.on", pore_);
  v.scalar("pore.rho_w", pw_.rho_w_kg_m3);
  v.scalar("pore.saturated_all", pw_.saturated_all);
  v.scalar("pore.seepage_below_surface_only", pw_.seepage_below_surface_only);
  v.item("pore.surface_x", pw_.surface_x_m);
  v.item("pore.surface_y", pw_.surface_y_m);
  {
    auto seep = static_cast<std::uint64_t>(pw_.seepage);
    v.scalar("pore.seepage", seep);
    if (v.loading()) pw_.seepage = static_cast<PoreWater::Seepage>(seep);
  }
  v.scalar("pore.dir_x", pw_.seepage_dir_x);
  v.scalar("pore.dir_y", pw_.seepage_dir_y);
  v.scalar("pore.gradient", pw_.seepage_gradient);
  v.scalar("pore.porosity", pw_.porosity);
  v.scalar("pore.drag", pw_.drag_kg_m3_s);
  v.scalar("pore.unit_dir_x", pw_dir_x_);
  v.scalar("pore.unit_dir_y", pw_dir_y_);
  if (v.loading()) pw_table_ = pw_.surface_x_m.size() >= 2 ? PhreaticTable(pw_) : PhreaticTable{};
  v.item("pore.fx", pore_fx_);
  v.item("pore.fy", pore_fy_);
  visit_energy(v, "dissipated", dissipated_);
  v.item("wall_fx", wall_fx_);
  // Sleeping (empty while off), with the skip flags so that a restored run skips the same work.
  v.scalar("sleep.enabled", s_.sleep.enabled);
  v.scalar("sleep.speed", s_.sleep.speed_m_s);
  v.scalar("sleep.steps", s_.sleep.steps);
  v.scalar("sleep.force_ratio", s_.sleep.force_ratio);
  v.item("sleep.asleep", asleep_);
  v.item("sleep.calm", calm_);
  v.item("sleep.pair_skip", pair_skip_);
  v.item("sleep.quiet", quiet_);
  v.item("sleep.wall_fx", sleep_wfx_);
  v.item("sleep.wall_fy", sleep_wfy_);
  v.item("sleep.wall_poly", sleep_wpoly_);
  v.scalar("sleep.flags_age", flags_age_);
  v.scalar("sleep.count", sleeping_);
  v.scalar("sleep.skip_valid", skip_valid_);
  v.scalar("stats.fell_asleep", stats_.fell_asleep);
  v.scalar("stats.woke", stats_.woke);
  v.item("wall_fy", wall_fy_);
  if (v.loading()) {
    if (p_.x.size() != p_.id.size() || p_.radius.size() != p_.x.size())
      throw std::runtime_error("state: particle arrays differ in length");
    if (w_.vx.size() != w_.polyline.size())
      throw std::runtime_error("state: the wall vertex count differs from the scene's");
    choose_pair_chunks();  // of the restored list (the constructor chose them for its own)
    wg_current_ = false;   // the box it serves is not stored: the next build makes a grid
  }
}

}  // namespace runout::core
