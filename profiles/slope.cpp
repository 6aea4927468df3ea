#include "profiles/slope.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace runout::profiles {

namespace {
// Fixed disks of radius r_min tangent to the base line from below, one every 2 r_min along
// it, skipping any that would overlap the previous one (at concave kinks of the base).
void add_rough_base(PackedSlope& s, const SlopeOptions& opt) {
  const double r = opt.packing.r_min_m;
  const Polyline& b = s.body.base;
  double last_x = -std::numeric_limits<double>::infinity(), last_y = 0.0;
  for (std::size_t k = 0; k + 1 < b.size(); ++k) {
    const double ex = b.x[k + 1] - b.x[k], ez = b.z[k + 1] - b.z[k];
    const double len = std::hypot(ex, ez);
    const double nx = ez / len, nz = -ex / len;  // downward normal of a left-to-right segment
    for (double t = r; t <= len - r + 1e-9; t += 2.0 * r) {
      const double cx = b.x[k] + ex * t / len + nx * r, cy = b.z[k] + ez * t / len + nz * r;
      if (std::hypot(cx - last_x, cy - last_y) < 2.0 * r * 0.99) continue;
      const auto id = s.particles.add(cx, cy, r, opt.density, opt.particle_material);
      s.particles.fix(id);
      s.zone.push_back(0);
      s.grid_column.push_back(static_cast<int>(std::floor((cx - opt.x_begin_m) / opt.grid_column_m)));
      s.grid_row.push_back(-1);
      s.layer.push_back(2);
      last_x = cx;
      last_y = cy;
    }
  }
}
}  // namespace

PackedSlope build_slope(const Profile& profile, const SlopeOptions& opt) {
  PackedSlope s;
  const Polyline original{profile.x, profile.z};
  const double tol = opt.simplify_tolerance_m > 0.0 ? opt.simplify_tolerance_m
                                                    : 0.1 * opt.packing.r_min_m;
  Simplified g = simplify(original, tol);
  s.ground = std::move(g.line);
  s.ground_deviation = g.deviation;

  Polyline base;
  if (opt.slip_surface || (opt.use_profile_bedrock && profile.bedrock)) {
    const Polyline raw =
        opt.slip_surface ? *opt.slip_surface : Polyline{profile.x, *profile.bedrock};
    Simplified b = simplify(raw, tol);
    base = std::move(b.line);
    s.base_deviation = b.deviation;
  } else if (opt.erodible_bed_m > 0.0) {
    // Source depth up to x_end, bed depth beyond: a vertical step in the base at x_end.
    if (!(opt.erodible_to_m > opt.x_end_m))
      throw ProfileError("erodible bed: erodible_to_m = " + std::to_string(opt.erodible_to_m) +
                         " m must lie beyond the end of the source, " +
                         std::to_string(opt.x_end_m) + " m");
    const double step = 1e-3;  // [m] horizontal width of the step in the base
    const double x_step = opt.x_end_m + step;
    for (std::size_t k = 0; k < s.ground.size() && s.ground.x[k] < opt.x_end_m; ++k) {
      base.x.push_back(s.ground.x[k]);
      base.z.push_back(s.ground.z[k] - opt.soil_thickness_m);
    }
    base.x.push_back(opt.x_end_m);
    base.z.push_back(s.ground.at(opt.x_end_m) - opt.soil_thickness_m);
    base.x.push_back(x_step);
    base.z.push_back(s.ground.at(x_step) - opt.erodible_bed_m);
    for (std::size_t k = 0; k < s.ground.size(); ++k)
      if (s.ground.x[k] > x_step) {
        base.x.push_back(s.ground.x[k]);
        base.z.push_back(s.ground.z[k] - opt.erodible_bed_m);
      }
  } else {
    base = offset_down(s.ground, opt.soil_thickness_m);
  }

  // One particle diameter (the largest) must fit everywhere in the body.
  const double body_end = opt.erodible_bed_m > 0.0 ? opt.erodible_to_m : opt.x_end_m;
  s.body = build_body(s.ground, base, opt.x_begin_m, body_end, 2.0 * opt.packing.r_max_m);
  s.wall_lines = make_wall_lines(s.ground, s.body, opt.end_wall_height_m);
  s.wall_ids = add_walls(s.walls, s.wall_lines, opt.wall_material, !opt.open_end);
  s.segment_zones = zones_by_inclination(s.ground, opt.zone_breaks_deg);
  s.markers = place_markers(profile.markers, s.ground);

  s.packing = pack_polygon(s.body.px, s.body.pz, opt.packing);
  const std::size_t n = s.packing.size();
  s.particles.reserve(n);
  s.zone.resize(n);
  s.grid_column.resize(n);
  s.grid_row.resize(n);
  s.layer.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = s.packing.x[i], y = s.packing.y[i];
    const auto id = s.particles.add(x, y, s.packing.r[i], opt.density, opt.particle_material);
    s.zone[id] = zone_at(s.ground, s.segment_zones, x);
    s.grid_column[id] = static_cast<int>(std::floor((x - opt.x_begin_m) / opt.grid_column_m));
    s.grid_row[id] = static_cast<int>(std::floor((s.ground.at(x) - y) / opt.grid_row_m));
    s.layer[id] = x > opt.x_end_m ? 1 : 0;
  }
  if (opt.rough_base) add_rough_base(s, opt);
  return s;
}

namespace {

// Positions indexed by particle id (the kernel reorders particles).
void positions_by_id(const core::Particles& p, std::vector<double>& x, std::vector<double>& y) {
  x.resize(p.size());
  y.resize(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    x[p.id[k]] = p.x[k];
    y[p.id[k]] = p.y[k];
  }
}

// Largest distance between two id-indexed position sets; returns it and its id.
double max_distance(const std::vector<double>& xa, const std::vector<double>& ya,
                    const std::vector<double>& xb, const std::vector<double>& yb,
                    std::uint32_t& who) {
  double worst = 0.0;
  for (std::size_t i = 0; i < xa.size(); ++i) {
    const double d = std::hypot(xb[i] - xa[i], yb[i] - ya[i]);
    if (d > worst) {
      worst = d;
      who = static_cast<std::uint32_t>(i);
    }
  }
  return worst;
}

}  // namespace

core::Settings settle_settings(const SettleOptions& opt, double r_max) {
  core::Settings st = opt.settings;
  if (opt.bond_gap_m > 0.0) st.skin = std::max(st.skin > 0.0 ? st.skin : 0.2 * r_max, opt.bond_gap_m);
  return st;
}

SettledSlope settle(PackedSlope& slope, const core::MaterialTable& materials,
                    const SettleOptions& opt) {
  SettleReport rep;
  double rmax = 0.0, rmin = std::numeric_limits<double>::infinity();
  for (double r : slope.particles.radius) {
    rmax = std::max(rmax, r);
    rmin = std::min(rmin, r);
  }
  core::Settings st = settle_settings(opt, rmax);
  const double run_damping = st.local_damping;
  st.local_damping = opt.local_damping;
  core::MaterialTable holding;
  for (std::size_t k = 0; k < materials.size(); ++k) {
    core::Material m = materials[k];
    m.fric = std::max(m.fric, opt.holding_fric);
    m.rr_fric = std::max(m.rr_fric, opt.holding_rr_fric);
    holding.add(m);
  }
  std::vector<double> x0, y0, x1, y1, x2, y2;
  positions_by_id(slope.particles, x0, y0);
  SettledSlope out{core::Simulation(slope.particles, slope.walls, holding, st), {}};
  core::Simulation& sim = out.sim;
  // The rough base is bedrock: anchored, so that the kernel neither lists its disks' contacts
  // with each other nor bonds them (about half of the pairs and bonds of a Malin section).
  {
    std::vector<std::uint32_t> base;
    for (std::size_t k = 0; k < slope.layer.size(); ++k)
      if (slope.layer[k] == 2) base.push_back(static_cast<std::uint32_t>(k));
    sim.anchor(base);
  }

  // 1. Settle as the holding material, with local damping; 2. again as the true material.
  double mass = 0.0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    if (sim.particles().inv_mass[i] > 0.0) mass += sim.particles().mass[i];
  const double g = std::hypot(st.gravity_x, st.gravity_y);
  rep.threshold_J = opt.kinetic_fraction * mass * g * slope.body.mean_thickness_m;
  const std::uint64_t every = std::max<std::uint64_t>(1, opt.check_every);
  // Runs until the kinetic energy stays below the threshold (true), or max_steps, or (when
  // from_x is given) until a disk has moved farther than `limit` from there (false: failing).
  auto settle_until_quiet = [&](std::uint64_t& steps, const std::vector<double>* from_x,
                                const std::vector<double>* from_y, double limit) {
    int quiet = 0;
    steps = 0;
    std::vector<double> xn, yn;
    while (steps < opt.max_steps) {
      sim.run(every);
      steps += every;
      rep.kinetic_J = sim.energy().kinetic();
      quiet = rep.kinetic_J < rep.threshold_J ? quiet + 1 : 0;
      if (quiet >= std::max(1, opt.quiet_checks)) return true;
      if (from_x) {
        positions_by_id(sim.particles(), xn, yn);
        std::uint32_t who = 0;
        if (max_distance(*from_x, *from_y, xn, yn, who) > limit) return false;
      }
    }
    return false;
  };
  rep.held_converged = rep.converged = settle_until_quiet(rep.steps, nullptr, nullptr, 0.0);
  positions_by_id(sim.particles(), x1, y1);
  rep.max_displacement_m = max_distance(x0, y0, x1, y1, rep.max_displacement_id);
  // The true materials take over, contact forces kept (a shear force above the true mu Fn
  // slips); the bonds are installed on the settled packing, stress-free; the packing then
  // finds its equilibrium as the true material.
  sim.set_friction(materials);
  if (opt.bond_gap_m > 0.0) rep.bonds_installed = sim.install_bonds(opt.bond_gap_m);
  rep.true_limit_m = opt.true_displacement_m > 0.0 ? opt.true_displacement_m : 2.0 * slope.body.mean_thickness_m;
  if (rep.converged) {
    rep.converged = settle_until_quiet(rep.true_steps, &x1, &y1, rep.true_limit_m);
    positions_by_id(sim.particles(), x2, y2);
    std::uint32_t who = 0;
    rep.true_displacement_m = max_distance(x1, y1, x2, y2, who);
    x1 = x2;
    y1 = y2;
  }
  rep.time_s = sim.time();
  // The settled state back to the slope, in id order, so that the tags stay parallel.
  {
    core::Particles p = sim.particles();
    std::vector<std::uint32_t> order(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) order[p.id[k]] = static_cast<std::uint32_t>(k);
    p.reorder(order);
    slope.particles = std::move(p);
  }

  sim.set_local_damping(opt.hold_local_damping);

  // 3. The hold: does it stand with its own strength?
  rep.hold_limit_m = opt.hold_displacement_m > 0.0 ? opt.hold_displacement_m : 0.01 * rmin;
  if (rep.converged && opt.hold_time_s > 0.0) {
    sim.run(static_cast<std::uint64_t>(std::ceil(opt.hold_time_s / sim.dt())));
    positions_by_id(sim.particles(), x2, y2);
    std::uint32_t who = 0;
    rep.hold_displacement_m = max_distance(x1, y1, x2, y2, who);
    rep.hold_kinetic_J = sim.energy().kinetic();
  }
  sim.set_local_damping(run_damping);
  rep.bonds_intact = sim.bonds().size();
  for (const core::BondBreak& b : sim.bond_breaks()) (b.mode == 1 ? rep.breaks_tension : rep.breaks_shear) += 1;
  rep.stands = rep.converged && rep.max_displacement_m < rep.true_limit_m &&
               rep.true_displacement_m < rep.true_limit_m &&
               rep.hold_displacement_m >= 0.0 && rep.hold_displacement_m < rep.hold_limit_m;
  out.report = rep;
  return out;
}

}  // namespace runout::profiles
