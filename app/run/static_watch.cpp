#include "app/run/static_watch.hpp"

#include <algorithm>
#include <cmath>

namespace runout::run {

void StaticWatch::open(std::uint64_t step, double bonds, const core::Particles& p) {
  open_ = true;
  start_step_ = step;
  start_bonds_ = bonds;
  x0_.assign(p.size(), 0.0);
  y0_.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    x0_[p.id[i]] = p.x[i];
    y0_[p.id[i]] = p.y[i];
  }
}

bool StaticWatch::is_static(std::uint64_t step, double dt_s, bool eligible, double flowing,
                           double bonds, const core::Particles& p) {
  if (window_s_ <= 0.0) return false;
  if (!eligible) {
    open_ = false;
    return false;
  }
  if (!open_ || flowing > 0.0 || bonds != start_bonds_) {
    open(step, bonds, p);
    return false;
  }
  if (static_cast<double>(step - start_step_) * dt_s < window_s_ * (1.0 - 1e-9)) return false;
  double radii = 0.0;  // largest displacement over the window / the disk's radius
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] == 0.0) continue;  // fixed (the rough base) or frozen after leaving
    const double dx = p.x[i] - x0_[p.id[i]], dy = p.y[i] - y0_[p.id[i]];
    radii = std::max(radii, std::sqrt(dx * dx + dy * dy) / p.radius[i]);
  }
  last_radii_ = radii;
  if (radii < 1.0) return true;
  open(step, bonds, p);
  return false;
}

void StaticWatch::visit_state(core::StateVisitor& v) {
  v.scalar("static.open", open_);
  v.scalar("static.start_step", start_step_);
  v.scalar("static.start_bonds", start_bonds_);
  v.scalar("static.last_radii", last_radii_);
  v.item("static.x0", x0_);
  v.item("static.y0", y0_);
}

}  // namespace runout::run
