#include "app/run/run_outputs.hpp"

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "app/io/atomic_file.hpp"
#include "app/io/hdf5_file.hpp"
#include "app/io/hdf5_util.hpp"
#include "app/output_files.hpp"
#include "app/run/run_figures.hpp"

namespace runout::run {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool beyond_source(const TransectRun& r, double station) { return station > r.setup.slope.x_end_m; }

double factor_at(const TransectRun& r, double k_conv, double station) {
  return beyond_source(r, station) ? k_conv : 1.0;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// Bins of a marker: those whose centre lies in [begin, end]; for a point, the bin holding it.
std::vector<std::size_t> marker_bins(const Envelopes& e, double ds, double begin, double end) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double s = e.station_m[k];
    if (begin == end ? std::abs(s - begin) <= 0.5 * ds : (s >= begin && s <= end)) out.push_back(k);
  }
  return out;
}

}  // namespace

double reported_deposit_m(const TransectRun& r, double k_conv, std::size_t k) {
  const Envelopes& e = r.recorder->envelopes();
  return std::max(0.0, e.surface_change_m(k)) * factor_at(r, k_conv, e.station_m[k]);
}

nlohmann::json transect_summary(const scenario::Scenario& sc, const TransectRun& r) {
  const Recorder& rec = *r.recorder;
  const Envelopes& e = rec.envelopes();
  const double k_conv = sc.slope ? sc.slope->lateral_convergence : 1.0;
  const double ds = rec.options().spacing_m;
  nlohmann::json j;
  j["transect"] = r.id;
  j["particles"] = r.slope.particles.size();
  j["steps"] = r.steps;
  j["dt_s"] = r.dt_s;
  j["simulated_s"] = r.simulated_s;
  j["stop_reason"] = r.stop_reason;
  j["wall_s"] = r.wall_s;
  j["runout_wall_s"] = r.runout_wall_s;
  j["sleep"] = {{"on", sc.run.sleep}, {"fell_asleep", r.fell_asleep}, {"woke", r.woke}};
  j["neighbour_lists"] = {{"skin_m", r.skin_m}, {"builds", r.list_builds}, {"cell_size_m", r.cell_size_m}};
  j["resumed"] = r.resumed;
  j["trigger"] = r.trigger;
  j["material_parts_not_modelled"] = r.setup.unsupported;
  j["settle"] = {{"converged", r.settle.converged}, {"steps", r.settle.steps},
                 {"max_displacement_m", r.settle.max_displacement_m},
                 {"max_displacement_from_station_m", r.settle_worst_from_m},
                 {"true_material_max_displacement_m", r.settle.true_displacement_m},
                 {"displacement_limit_m", r.settle.true_limit_m},
                 {"holding_material", {{"fric_at_least", sc.run.settle_fric},
                                       {"rr_fric_at_least", sc.run.settle_rr_fric}}},
                 {"bonds_installed_after_settling", r.settle.bonds_installed},
                 {"dry_hold_displacement_m", r.settle.hold_displacement_m},
                 {"dry_hold_limit_m", r.settle.hold_limit_m}, {"stands_dry", r.settle.stands}};
  j["left_domain"] = {{"particles", r.escaped}, {"kinetic_energy_J", r.escaped_kinetic_J},
                      {"note", "disks that passed an end wall or fell through the terrain are "
                               "frozen where they left (absorbing boundary)"}};
  j["bond_breaks"] = {{"tension", r.bond_breaks_tension}, {"shear", r.bond_breaks_shear}};
  j["lateral_convergence"] = k_conv;

  // Runout: the front at the end; the angle of reach from the crown (top of the source at
  // source_from_m) to the front tip, tan a = H / L (Fahrboeschung).
  const Series& s = rec.series();
  const double front = s.front_m.empty() ? kNaN : s.front_m.back();
  double front_max = kNaN;
  for (double f : s.front_m) front_max = std::isnan(front_max) ? f : std::max(front_max, f);
  const double crown_x = r.setup.slope.x_begin_m;
  const double crown_z = r.slope.ground.at(crown_x);
  const double L = front - crown_x, H = crown_z - r.slope.ground.at(front);
  j["runout"] = {{"front_station_m", number_or_null(front)},
                 {"front_station_max_m", number_or_null(front_max)},
                 {"source_toe_m", rec.options().source_toe_m},
                 {"travel_beyond_toe_m", number_or_null(front - rec.options().source_toe_m)},
                 {"length_from_crown_m", number_or_null(L)},
                 {"drop_from_crown_m", number_or_null(H)},
                 {"angle_of_reach_deg", number_or_null(L > 0 ? std::atan2(H, L) * 180.0 / M_PI : kNaN)}};
  double ke_t = 0.0, ke_r = 0.0;
  for (std::size_t k = 0; k < s.time_s.size(); ++k) {
    ke_t = std::max(ke_t, s.ke_translational_J[k]);
    ke_r = std::max(ke_r, s.ke_rotational_J[k]);
  }
  j["kinetic_energy"] = {{"peak_translational_J", ke_t}, {"peak_rotational_J", ke_r},
                         {"rotational_over_translational", ke_t > 0 ? ke_r / ke_t : 0.0}};

  // Markers and their field checks.
  nlohmann::json markers = nlohmann::json::array();
  for (const scenario::Marker& m : sc.markers) {
    const auto bins = marker_bins(e, ds, m.begin_m(), m.end_m());
    nlohmann::json mj = {{"name", m.name}, {"from_m", m.begin_m()}, {"to_m", m.end_m()},
                         {"bins", bins.size()}};
    if (bins.empty()) {
      mj["note"] = "no station bin lies on the marker (outside the transect?)";
      markers.push_back(mj);
      continue;
    }
    double sum = 0.0, dmax = 0.0, arrival = kNaN, vmax = 0.0, pmax = 0.0, hmax = 0.0;
    for (std::size_t k : bins) {
      const double d = reported_deposit_m(r, k_conv, k);
      sum += d;
      dmax = std::max(dmax, d);
      if (std::isfinite(e.arrival_time_s[k]))
        arrival = std::isnan(arrival) ? e.arrival_time_s[k] : std::min(arrival, e.arrival_time_s[k]);
      vmax = std::max(vmax, e.max_velocity_m_s[k]);
      pmax = std::max(pmax, e.max_pressure_pa[k]);
      hmax = std::max(hmax, e.max_flow_height_m[k] * factor_at(r, k_conv, e.station_m[k]));
    }
    const double mean = sum / static_cast<double>(bins.size());
    mj["deposit_depth_mean_m"] = mean;
    mj["deposit_depth_max_m"] = dmax;
    mj["max_flow_height_m"] = hmax;
    mj["arrival_time_s"] = number_or_null(arrival);
    mj["max_velocity_m_s"] = vmax;
    mj["max_pressure_pa"] = pmax;
    if (m.field_depth_m || m.field_depth_range_m) {
      nlohmann::json check = {{"compared", "deposit_depth_mean_m"}, {"source", m.source}};
      if (m.field_depth_m) {
        check["value_m"] = *m.field_depth_m;
        check["error_m"] = mean - *m.field_depth_m;
      }
      if (m.field_depth_range_m) {
        const auto [lo, hi] = *m.field_depth_range_m;
        check["range_m"] = {lo, hi};
        check["result"] = (mean >= lo && mean <= hi) ? "pass" : "miss";
      }
      mj["field_check"] = check;
    }
    markers.push_back(mj);
  }
  j["markers"] = markers;

  // Provenance: where each zone of origin (and the eroded bed) ended up.
  if (!rec.snapshots().empty()) {
    const Snapshot& fin = rec.snapshots().back();
    struct Acc { std::size_t n = 0; double sum_dx = 0, max_dx = -1e300, sum_x = 0, sum_depth = 0; };
    std::map<std::string, Acc> acc;
    for (std::size_t id = 0; id < fin.x.size(); ++id) {
      if (r.slope.layer.at(id) == 2) continue;  // fixed base disks
      const std::string key = r.slope.layer[id] == 1 ? "erodible bed"
                                                     : "zone " + std::to_string(r.slope.zone.at(id));
      Acc& a = acc[key];
      const double dx = fin.x[id] - rec.x0()[id];
      ++a.n;
      a.sum_dx += dx;
      a.max_dx = std::max(a.max_dx, dx);
      a.sum_x += fin.x[id];
      // Depth below the final surface at the disk's station.
      const double st = std::clamp(fin.x[id], e.station_m.front(), e.station_m.back());
      const auto k = static_cast<std::size_t>(std::clamp<double>(
          std::floor((st - rec.options().x_begin_m) / ds), 0.0, static_cast<double>(e.size() - 1)));
      const double surface = e.ground_z_m[k] + e.surface_change_m(k);
      a.sum_depth += surface - fin.y[id];
    }
    nlohmann::json pj = nlohmann::json::object();
    for (const auto& [key, a] : acc) {
      const auto n = static_cast<double>(a.n);
      pj[key] = {{"particles", a.n}, {"mean_travel_m", a.sum_dx / n}, {"max_travel_m", a.max_dx},
                 {"mean_final_station_m", a.sum_x / n},
                 {"mean_depth_below_final_surface_m", a.sum_depth / n}};
    }
    j["provenance_by_origin"] = pj;
  }
  return j;
}

namespace {

void write_envelopes_csv(const scenario::Scenario& sc, const TransectRun& r,
                         const std::filesystem::path& path) {
  const Recorder& rec = *r.recorder;
  const Envelopes& e = rec.envelopes();
  const double k_conv = sc.slope ? sc.slope->lateral_convergence : 1.0;
  app::write_atomically(path, [&](std::ostream& f) {
    f << "# along-station envelopes of transect " << r.id << " (" << sc.file.string() << ")\n"
      << "# profile: " << r.input.profile.source << "\n"
      << "# station_m: centre of a bin of " << rec.options().spacing_m
      << " m along the profile; depths vertical, as bulk thickness at porosity "
      << rec.options().porosity << " (docs/outputs.md)\n"
      << "# deposit_depth_m: final surface minus pre-failure ground, >= 0\n"
      << "# lateral_convergence = " << k_conv << " applied to depths beyond station "
      << r.setup.slope.x_end_m << " m\n"
      << "# arrival_threshold_m = " << rec.options().arrival_threshold_m << "\n"
      << "# arrival_time_s: after the trigger; empty = never reached\n"
      << "station_m,ground_z_m,max_flow_height_m,max_velocity_m_s,deposit_depth_m,"
         "arrival_time_s,max_pressure_pa\n";
    f << std::setprecision(9);
    for (std::size_t k = 0; k < e.size(); ++k) {
      const double fac = factor_at(r, k_conv, e.station_m[k]);
      f << e.station_m[k] << ',' << e.ground_z_m[k] << ',' << e.max_flow_height_m[k] * fac << ','
        << e.max_velocity_m_s[k] << ',' << reported_deposit_m(r, k_conv, k) << ',';
      if (std::isfinite(e.arrival_time_s[k])) f << e.arrival_time_s[k];
      f << ',' << e.max_pressure_pa[k] << '\n';
    }
  });
}

void write_series_csv(const TransectRun& r, const std::filesystem::path& path) {
  const Series& s = r.recorder->series();
  app::write_atomically(path, [&](std::ostream& f) {
    f << "# time series of transect " << r.id << "; energies per metre of width [J]\n"
      << "time_s,ke_translational_J,ke_rotational_J,potential_J,strain_J,dissipated_J,"
         "work_external_J,front_m,max_speed_m_s,contacts,bonds,flowing\n";
    f << std::setprecision(10);
    for (std::size_t k = 0; k < s.time_s.size(); ++k)
      f << s.time_s[k] << ',' << s.ke_translational_J[k] << ',' << s.ke_rotational_J[k] << ','
        << s.potential_J[k] << ',' << s.strain_J[k] << ',' << s.dissipated_J[k] << ','
        << s.work_external_J[k] << ',' << s.front_m[k] << ',' << s.max_speed_m_s[k] << ','
        << s.contacts[k] << ',' << s.bonds[k] << ',' << s.flowing[k] << '\n';
  });
}

template <class T>
void dataset(H5::Group& g, const char* name, const std::vector<T>& v, const H5::PredType& ft,
             const H5::PredType& mt, const char* unit, const std::string& what) {
  io::h5::put_dataset(g, name, v, ft, mt, unit, what);
}

void dataset2(H5::Group& g, const char* name, const std::vector<double>& v, hsize_t cols,
              const char* unit, const std::string& what) {
  const hsize_t dims[2] = {v.size() / cols, cols};
  H5::DataSet ds = g.createDataSet(name, H5::PredType::IEEE_F64LE, H5::DataSpace(2, dims),
                                   io::h5::untimed_dataset());
  if (!v.empty()) ds.write(v.data(), H5::PredType::NATIVE_DOUBLE);
  io::h5::put_string(ds, "unit", unit);
  io::h5::put_string(ds, "description", what);
}

std::vector<std::int32_t> ints(const std::vector<int>& v) { return {v.begin(), v.end()}; }

// The snapshot fields the scenario asks for (output.fields); position, radius and id are
// always written.
struct Fields {
  bool velocity = false, displacement = false, depth = false, zone = false, grid = false,
       material = false, kinetic_energy = false;
  explicit Fields(const std::vector<std::string>& names) {
    for (const std::string& f : names) {
      velocity |= f == "velocity";
      displacement |= f == "displacement";
      depth |= f == "depth";
      zone |= f == "zone";
      grid |= f == "grid";
      material |= f == "material";
      kinetic_energy |= f == "kinetic_energy";
    }
  }
};

void write_run_h5(const TransectRun& r, const std::filesystem::path& path, const Fields& want) {
  const Recorder& rec = *r.recorder;
  const auto F64 = H5::PredType::IEEE_F64LE;
  const auto D = H5::PredType::NATIVE_DOUBLE;
  H5::Exception::dontPrint();
  // Built in memory and written by runout, not by HDF5: a full disk is then a reported error
  // and no truncated run.h5 (app/io/hdf5_file.hpp, tests/cli/full_disk.sh).
  io::write_h5_file(path, "writing", [&](H5::H5File& f) {
    {
      io::h5::put_string(f, "format", "runout run");
      io::h5::put_string(f, "transect", r.id);
      io::h5::put_string(f, "coordinates", "x = station along the profile [m], y = elevation [m]");
      io::h5::put_string(f, "units", "SI; energies per metre of width (disks of unit thickness)");
      H5::Group g = f.createGroup("ground");
      dataset(g, "x", r.slope.ground.x, F64, D, "m", "station of the pre-failure ground");
      dataset(g, "z", r.slope.ground.z, F64, D, "m", "elevation of the pre-failure ground");
      H5::Group se = f.createGroup("series");
      const Series& s = rec.series();
      dataset(se, "time_s", s.time_s, F64, D, "s", "time after the trigger");
      dataset(se, "ke_translational_J", s.ke_translational_J, F64, D, "J", "sum 0.5 m v^2");
      dataset(se, "ke_rotational_J", s.ke_rotational_J, F64, D, "J", "sum 0.5 I omega^2");
      dataset(se, "potential_J", s.potential_J, F64, D, "J", "gravitational potential");
      dataset(se, "strain_J", s.strain_J, F64, D, "J", "stored in contact springs");
      dataset(se, "dissipated_J", s.dissipated_J, F64, D, "J", "dissipated since the start");
      dataset(se, "work_external_J", s.work_external_J, F64, D, "J", "work of walls and pore water");
      dataset(se, "front_m", s.front_m, F64, D, "m", "station of the flow front");
      dataset(se, "max_speed_m_s", s.max_speed_m_s, F64, D, "m/s", "fastest disk");
      dataset(se, "contacts", s.contacts, F64, D, "1", "contacts in touch");
      dataset(se, "bonds", s.bonds, F64, D, "1", "intact parallel bonds");
      dataset(se, "flowing", s.flowing, F64, D, "1", "disks faster than moving_speed_m_s");
      H5::Group en = f.createGroup("envelopes");
      const Envelopes& e = rec.envelopes();
      dataset(en, "station_m", e.station_m, F64, D, "m", "bin centre");
      dataset(en, "ground_z_m", e.ground_z_m, F64, D, "m", "pre-failure ground");
      dataset(en, "initial_thickness_m", e.initial_thickness_m, F64, D, "m", "bulk thickness at the trigger");
      dataset(en, "final_thickness_m", e.final_thickness_m, F64, D, "m", "bulk thickness at the end");
      dataset(en, "max_flow_height_m", e.max_flow_height_m, F64, D, "m", "2D, before lateral convergence");
      dataset(en, "max_velocity_m_s", e.max_velocity_m_s, F64, D, "m/s", "max mean speed of flowing disks");
      dataset(en, "max_pressure_pa", e.max_pressure_pa, F64, D, "Pa", "max rho_bulk v^2");
      dataset(en, "arrival_time_s", e.arrival_time_s, F64, D, "s", "NaN = never reached");
      H5::Group sn = f.createGroup("snapshots");
      const std::vector<std::int32_t> zone = ints(r.slope.zone), col = ints(r.slope.grid_column),
                                      row = ints(r.slope.grid_row), layer = ints(r.slope.layer);
      for (std::size_t k = 0; k < rec.snapshots().size(); ++k) {
        const Snapshot& p = rec.snapshots()[k];
        H5::Group g2 = sn.createGroup(fmt::format("{:04d}", k));
        io::h5::put_scalar(g2, "time_s", F64, D, p.time_s);
        const std::size_t n = p.x.size();
        std::vector<double> xyz(3 * n), vel(3 * n), speed(n), disp(n), ke(n);
        for (std::size_t i = 0; i < n; ++i) {
          // 0.5 m v^2 + 0.5 I omega^2, I = 0.5 m r^2 (disk of unit thickness) [J per m]
          const double m = r.slope.particles.mass[i];
          ke[i] = 0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
                  0.25 * m * p.radius[i] * p.radius[i] * p.omega[i] * p.omega[i];
          xyz[3 * i] = p.x[i];
          xyz[3 * i + 1] = p.y[i];
          xyz[3 * i + 2] = 0.0;
          vel[3 * i] = p.vx[i];
          vel[3 * i + 1] = p.vy[i];
          vel[3 * i + 2] = 0.0;
          speed[i] = std::hypot(p.vx[i], p.vy[i]);
          disp[i] = std::hypot(p.x[i] - rec.x0()[i], p.y[i] - rec.y0()[i]);
        }
        dataset2(g2, "position", xyz, 3, "m", "x (station), y (elevation), 0");
        dataset(g2, "radius", p.radius, F64, D, "m", "disk radius");
        dataset(g2, "id", p.id, H5::PredType::STD_U32LE, H5::PredType::NATIVE_UINT32, "1", "particle id");
        if (want.velocity) {
          dataset2(g2, "velocity", vel, 3, "m/s", "vx, vy, 0");
          dataset(g2, "speed", speed, F64, D, "m/s", "|v|");
          dataset(g2, "spin", p.omega, F64, D, "rad/s", "angular velocity, counter-clockwise");
        }
        if (want.displacement)
          dataset(g2, "displacement", disp, F64, D, "m", "distance from the position at the trigger");
        if (want.kinetic_energy)
          dataset(g2, "kinetic_energy", ke, F64, D, "J", "0.5 m v^2 + 0.5 I omega^2 per m of width");
        if (want.zone) {
          dataset(g2, "zone", zone, H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, "1", "inclination zone of origin; 0 = fixed base");
          dataset(g2, "layer", layer, H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, "1", "0 source, 1 erodible bed, 2 fixed base");
        }
        if (want.grid) {
          dataset(g2, "grid_column", col, H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, "1", "initial grid column (paper Fig. 4)");
          dataset(g2, "grid_row", row, H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, "1", "initial grid row");
        }
        if (want.material) {
          const std::vector<std::int32_t> mat(r.slope.particles.material.begin(), r.slope.particles.material.end());
          dataset(g2, "material", mat, H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32, "1", "material index");
        }
        if (want.depth) {
          // Per station: bulk thickness of the mobile disks at this time and its change since
          // the trigger (the deposit depth convention of envelopes.csv, at this time).
          core::Particles q = r.slope.particles;  // by id: masses and which disks are fixed
          q.x = p.x;
          q.y = p.y;
          const std::vector<double> th = rec.bulk_thickness(q);
          std::vector<double> change(th.size());
          for (std::size_t b = 0; b < th.size(); ++b) change[b] = th[b] - rec.envelopes().initial_thickness_m[b];
          dataset(g2, "station_m", rec.envelopes().station_m, F64, D, "m", "station bin centres");
          dataset(g2, "bulk_thickness_m", th, F64, D, "m", "bulk thickness of mobile soil per station");
          dataset(g2, "depth_change_m", change, F64, D, "m", "bulk thickness minus that at the trigger (deposit > 0, erosion < 0)");
        }
      }
    }
  });
}

void write_xdmf(const TransectRun& r, const std::filesystem::path& path, const std::string& h5name,
                const Fields& want) {
  const Recorder& rec = *r.recorder;
  app::write_atomically(path, [&](std::ostream& f) {
    f << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"" << r.id << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < rec.snapshots().size(); ++k) {
      const Snapshot& p = rec.snapshots()[k];
      const std::size_t n = p.x.size();
      const std::string g = fmt::format("{}:/snapshots/{:04d}/", h5name, k);
      f << "   <Grid Name=\"t" << k << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << p.time_s << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"" << n
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << g << "position</DataItem></Geometry>\n";
      auto attr = [&](const char* name, const char* type, const char* num, int prec, int cols) {
        f << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\"Node\">"
          << "<DataItem Dimensions=\"" << n << (cols > 1 ? " 3" : "") << "\" NumberType=\"" << num
          << "\" Precision=\"" << prec << "\" Format=\"HDF\">" << g << name << "</DataItem></Attribute>\n";
      };
      attr("radius", "Scalar", "Float", 8, 1);
      if (want.velocity) {
        attr("velocity", "Vector", "Float", 8, 3);
        attr("speed", "Scalar", "Float", 8, 1);
        attr("spin", "Scalar", "Float", 8, 1);
      }
      if (want.displacement) attr("displacement", "Scalar", "Float", 8, 1);
      if (want.kinetic_energy) attr("kinetic_energy", "Scalar", "Float", 8, 1);
      if (want.zone) {
        attr("zone", "Scalar", "Int", 4, 1);
        attr("layer", "Scalar", "Int", 4, 1);
      }
      if (want.grid) {
        attr("grid_column", "Scalar", "Int", 4, 1);
        attr("grid_row", "Scalar", "Int", 4, 1);
      }
      if (want.material) attr("material", "Scalar", "Int", 4, 1);
      f << "   </Grid>\n";
    }
    f << "  </Grid>\n </Domain>\n</Xdmf>\n";
  });
}

}  // namespace

nlohmann::json write_transect_outputs(const scenario::Scenario& sc, const TransectRun& r,
                                      const std::filesystem::path& dir) {
  app::make_output_dir(dir);
  // Left in place if a write below fails or the process is stopped (run_transect.hpp).
  app::write_atomically(dir / kOutputsIncomplete, [](std::ostream& f) {
    f << "runout was writing this transect's outputs and did not finish; transect.json marks "
         "a finished transect. `runout run --resume` or `runout map` runs it again.\n";
  });
  write_envelopes_csv(sc, r, dir / "envelopes.csv");
  write_series_csv(r, dir / "series.csv");
  const Fields want(sc.output.fields);
  write_run_h5(r, dir / "run.h5", want);
  write_xdmf(r, dir / "run.xdmf", "run.h5", want);
  const std::vector<std::string> figures = write_run_figures(sc, r, dir);
  nlohmann::json j = transect_summary(sc, r);
  j["digest"] = run_digest(sc, r.id);
  j["files"] = {"envelopes.csv", "series.csv", "run.h5", "run.xdmf"};
  for (const std::string& name : figures) j["files"].push_back(name);
  app::write_atomically(dir / "transect.json", [&](std::ostream& f) { f << j.dump(2) << '\n'; });
  std::error_code ec;  // finished: transect.json says so
  if (std::filesystem::remove(dir / kOutputsIncomplete, ec); ec)
    throw std::runtime_error((dir / kOutputsIncomplete).string() + ": cannot remove: " + ec.message());
  return j;
}

}  // namespace runout::run
