#include "app/run/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace runout::run {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Area of the disk part left of x = xc + u: integral of the chord 2 sqrt(r^2 - t^2) from -r
// to u, i.e. r^2 (asin c + c sqrt(1 - c^2) + pi/2) with c = u/r clamped to [-1, 1].
double left_area(double u, double r) {
  const double c = std::clamp(u / r, -1.0, 1.0);
  return r * r * (std::asin(c) + c * std::sqrt(1.0 - c * c) + 0.5 * std::numbers::pi);
}
}  // namespace

double disk_area_between(double xc, double r, double a, double b) {
  return left_area(b - xc, r) - left_area(a - xc, r);
}

Recorder::Recorder(const RecorderOptions& opt, const profiles::Polyline& ground,
                   const core::Particles& p)
    : opt_(opt) {
  if (!(opt.spacing_m > 0.0) || !(opt.x_end_m > opt.x_begin_m))
    throw std::invalid_argument("recorder: need spacing > 0 and x_end > x_begin");
  const auto n = static_cast<std::size_t>(std::ceil((opt.x_end_m - opt.x_begin_m) / opt.spacing_m));
  env_.station_m.resize(n);
  env_.ground_z_m.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    env_.station_m[k] = opt.x_begin_m + (static_cast<double>(k) + 0.5) * opt.spacing_m;
    env_.ground_z_m[k] = ground.at(env_.station_m[k]);
  }
  env_.final_thickness_m.assign(n, 0.0);
  env_.max_flow_height_m.assign(n, 0.0);
  env_.max_velocity_m_s.assign(n, 0.0);
  env_.max_pressure_pa.assign(n, 0.0);
  env_.arrival_time_s.assign(n, kNaN);
  x0_.resize(p.size());
  y0_.resize(p.size());
  r_.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    x0_.at(p.id[i]) = p.x[i];
    y0_.at(p.id[i]) = p.y[i];
    r_.at(p.id[i]) = p.radius[i];
  }
  bin(p, [&](std::size_t i) { return p.inv_mass[i] > 0.0; }, env_.initial_thickness_m, nullptr,
      nullptr);
}

template <class Select>
void Recorder::bin(const core::Particles& p, Select select, std::vector<double>& thickness,
                   std::vector<double>* mass_speed, std::vector<double>* mass) const {
  const std::size_t n = env_.station_m.size();
  const double ds = opt_.spacing_m;
  thickness.assign(n, 0.0);
  if (mass_speed) mass_speed->assign(n, 0.0);
  if (mass) mass->assign(n, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!select(i)) continue;
    const double r = p.radius[i], xc = p.x[i];
    const double area = std::numbers::pi * r * r;
    const double speed = std::hypot(p.vx[i], p.vy[i]);
    const auto lo = static_cast<std::ptrdiff_t>(std::floor((xc - r - opt_.x_begin_m) / ds));
    const auto hi = static_cast<std::ptrdiff_t>(std::floor((xc + r - opt_.x_begin_m) / ds));
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(lo, 0);
         k <= std::min<std::ptrdiff_t>(hi, static_cast<std::ptrdiff_t>(n) - 1); ++k) {
      const double a = opt_.x_begin_m + static_cast<double>(k) * ds;
      const double part = disk_area_between(xc, r, a, a + ds);
      thickness[k] += part;
      if (mass_speed) (*mass_speed)[k] += p.mass[i] * speed * part / area;
      if (mass) (*mass)[k] += p.mass[i] * part / area;
    }
  }
  const double to_thickness = 1.0 / (ds * (1.0 - opt_.porosity));
  for (double& t : thickness) t *= to_thickness;
}

void Recorder::record(const core::Simulation& sim, double t) {
  const core::Particles& p = sim.particles();
  const double vmin = opt_.moving_speed_m_s;
  std::size_t flowing = 0;
  bin(p,
      [&](std::size_t i) {
        // Flowing: faster than vmin and moved more than its diameter since the trigger, so
        // that a bed set trembling in place (by saturation, say) is not taken for the flow.
        if (p.inv_mass[i] == 0.0 || std::hypot(p.vx[i], p.vy[i]) <= vmin) return false;
        const std::uint32_t id = p.id[i];
        const bool f = std::hypot(p.x[i] - x0_[id], p.y[i] - y0_[id]) > 2.0 * r_[id];
        flowing += f;
        return f;
      },
      h_, &ms_, &m_);
  const double rho_bulk = opt_.density_kg_m3 * (1.0 - opt_.porosity);
  for (std::size_t k = 0; k < h_.size(); ++k) {
    env_.max_flow_height_m[k] = std::max(env_.max_flow_height_m[k], h_[k]);
    if (h_[k] < opt_.arrival_threshold_m) continue;
    if (std::isnan(env_.arrival_time_s[k])) env_.arrival_time_s[k] = t;
    const double v = m_[k] > 0.0 ? ms_[k] / m_[k] : 0.0;
    env_.max_velocity_m_s[k] = std::max(env_.max_velocity_m_s[k], v);
    env_.max_pressure_pa[k] = std::max(env_.max_pressure_pa[k], rho_bulk * v * v);  // p = rho v^2
  }
  // Front: the leading edge of the farthest disk that has moved more than its diameter.
  double front = opt_.source_toe_m, vmax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] == 0.0) continue;
    vmax = std::max(vmax, std::hypot(p.vx[i], p.vy[i]));
    const std::uint32_t id = p.id[i];
    const double d = std::hypot(p.x[i] - x0_[id], p.y[i] - y0_[id]);
    if (d > 2.0 * r_[id]) front = std::max(front, p.x[i] + p.radius[i]);
  }
  const core::Energy e = sim.energy();
  peak_ke_ = std::max(peak_ke_, e.kinetic());
  Series& s = series_;
  s.time_s.push_back(t);
  s.ke_translational_J.push_back(e.kinetic_translational);
  s.ke_rotational_J.push_back(e.kinetic_rotational);
  s.potential_J.push_back(e.potential);
  s.strain_J.push_back(e.strain);
  s.dissipated_J.push_back(e.dissipated());
  s.work_external_J.push_back(e.work_external + e.work_walls);
  s.front_m.push_back(front);
  s.max_speed_m_s.push_back(vmax);
  s.contacts.push_back(static_cast<double>(sim.contact_count()));
  s.bonds.push_back(static_cast<double>(sim.bonds().size()));
  s.flowing.push_back(static_cast<double>(flowing));
}

void Recorder::snapshot(const core::Simulation& sim, double t) {
  const core::Particles& p = sim.particles();
  Snapshot s;
  s.time_s = t;
  const std::size_t n = p.size();
  s.x.resize(n);
  s.y.resize(n);
  s.vx.resize(n);
  s.vy.resize(n);
  s.omega.resize(n);
  s.radius.resize(n);
  s.id.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = p.id[i];
    s.x.at(k) = p.x[i];
    s.y[k] = p.y[i];
    s.vx[k] = p.vx[i];
    s.vy[k] = p.vy[i];
    s.omega[k] = p.omega[i];
    s.radius[k] = p.radius[i];
    s.id[k] = k;
  }
  snaps_.push_back(std::move(s));
}

std::vector<double> Recorder::bulk_thickness(const core::Particles& p) const {
  std::vector<double> t;
  bin(p, [&](std::size_t i) { return p.inv_mass[i] > 0.0; }, t, nullptr, nullptr);
  return t;
}

void Recorder::finish(const core::Simulation& sim) {
  const core::Particles& p = sim.particles();
  bin(p, [&](std::size_t i) { return p.inv_mass[i] > 0.0; }, env_.final_thickness_m, nullptr,
      nullptr);
}

void Recorder::visit_state(core::StateVisitor& v) {
  v.scalar("rec.peak_ke", peak_ke_);
  v.item("rec.x0", x0_);
  v.item("rec.y0", y0_);
  v.item("rec.r", r_);
  v.item("rec.env.initial_thickness_m", env_.initial_thickness_m);
  Series& s = series_;
  v.item("rec.series.time_s", s.time_s);
  v.item("rec.series.ke_translational_J", s.ke_translational_J);
  v.item("rec.series.ke_rotational_J", s.ke_rotational_J);
  v.item("rec.series.potential_J", s.potential_J);
  v.item("rec.series.strain_J", s.strain_J);
  v.item("rec.series.dissipated_J", s.dissipated_J);
  v.item("rec.series.work_external_J", s.work_external_J);
  v.item("rec.series.front_m", s.front_m);
  v.item("rec.series.max_speed_m_s", s.max_speed_m_s);
  v.item("rec.series.contacts", s.contacts);
  v.item("rec.series.bonds", s.bonds);
  v.item("rec.series.flowing", s.flowing);
  v.item("rec.env.max_flow_height_m", env_.max_flow_height_m);
  v.item("rec.env.max_velocity_m_s", env_.max_velocity_m_s);
  v.item("rec.env.max_pressure_pa", env_.max_pressure_pa);
  v.item("rec.env.arrival_time_s", env_.arrival_time_s);
  std::vector<double> times;
  for (const Snapshot& sn : snaps_) times.push_back(sn.time_s);
  v.item("rec.snap.time_s", times);
  if (v.loading()) snaps_.assign(times.size(), Snapshot{});
  for (std::size_t k = 0; k < times.size(); ++k) {
    Snapshot& sn = snaps_[k];
    sn.time_s = times[k];
    const std::string b = "rec.snap." + std::to_string(k) + ".";
    v.item((b + "x").c_str(), sn.x);
    v.item((b + "y").c_str(), sn.y);
    v.item((b + "vx").c_str(), sn.vx);
    v.item((b + "vy").c_str(), sn.vy);
    v.item((b + "omega").c_str(), sn.omega);
    v.item((b + "radius").c_str(), sn.radius);
    v.item((b + "id").c_str(), sn.id);
  }
}

}  // namespace runout::run
