#include "app/io/hdf5_slope.hpp"

#include <H5Cpp.h>

#include <sstream>

#include "app/io/atomic_file.hpp"
#include "app/io/error.hpp"
#include "app/io/hdf5_file.hpp"
#include "app/io/hdf5_util.hpp"

namespace runout::io {

namespace {

using namespace h5;

constexpr const char* kCoordinates =
    "x = horizontal station along the profile [m], y = elevation [m]: engineering coordinates "
    "of the cross-section plane, not map coordinates";
constexpr const char* kUnits =
    "SI throughout: lengths in m, density in kg/m^3, angles in deg. Disks of unit thickness "
    "(1 m, PFC2D convention): mass per metre of width = density * pi * radius^2. Each dataset "
    "states its unit in the attribute 'unit' ('1' = a count, index or label)";

std::string join(const std::vector<std::string>& v, char sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? std::string(1, sep) : "") + v[i];
  return s;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::istringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  if (s.back() == sep) out.emplace_back();
  return out;
}

}  // namespace

void write_slope_h5(const std::filesystem::path& path, const SlopeData& s) {
  check_consistent(s, path.string());
  H5::Exception::dontPrint();
  const SlopeProvenance& p = s.provenance;
  // Built in memory and written by runout, not by HDF5: a full disk is then a reported error
  // (app/io/hdf5_file.hpp).
  write_h5_file(path, "writing", [&](H5::H5File& f) {
    {
      put_string(f, "format", kSlopeFormat);
      put_scalar(f, "format_version", H5::PredType::STD_I32LE, H5::PredType::NATIVE_INT32,
                 std::int32_t{kSlopeFormatVersion});
      put_string(f, "created_by", p.created_by);
      put_string(f, "coordinates", kCoordinates);
      put_string(f, "units", kUnits);
      put_string(f, "profile", p.profile);
      put_string(f, "profile_notes", join(p.profile_notes, '\n'));
      put_scalar(f, "x_begin_m", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, p.x_begin_m);
      put_scalar(f, "x_end_m", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, p.x_end_m);
      put_scalar(f, "soil_thickness_m", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                 p.soil_thickness_m);
      put_scalar(f, "r_min_m", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, p.r_min_m);
      put_scalar(f, "r_max_m", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, p.r_max_m);
      put_scalar(f, "target_porosity", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                 p.target_porosity);
      put_scalar(f, "porosity", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, p.porosity);
      put_scalar(f, "seed", H5::PredType::STD_U64LE, H5::PredType::NATIVE_UINT64, p.seed);
      put_scalar(f, "density_kg_m3", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                 p.density_kg_m3);
      put_scalar(f, "settled", H5::PredType::STD_U8LE, H5::PredType::NATIVE_UINT8,
                 static_cast<std::uint8_t>(p.settled ? 1 : 0));
      put_doubles(f, "zone_breaks_deg", p.zone_breaks_deg);
      put_scalar(f, "grid_column_m", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                 p.grid_column_m);
      put_scalar(f, "grid_row_m", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                 p.grid_row_m);

      H5::Group g = f.createGroup("particles");
      const auto& F64 = H5::PredType::IEEE_F64LE;
      const auto& D = H5::PredType::NATIVE_DOUBLE;
      const auto& I32 = H5::PredType::STD_I32LE;
      const auto& NI32 = H5::PredType::NATIVE_INT32;
      put_dataset(g, "id", s.id, H5::PredType::STD_U32LE, H5::PredType::NATIVE_UINT32, "1",
                  "stable particle id");
      put_dataset(g, "x", s.x, F64, D, "m", "centre: horizontal station along the profile");
      put_dataset(g, "y", s.y, F64, D, "m", "centre: elevation");
      put_dataset(g, "radius", s.radius, F64, D, "m", "disk radius (unit thickness)");
      put_dataset(g, "zone", s.zone, I32, NI32, "1",
                  "inclination zone of the ground above the disk: 1 + number of "
                  "zone_breaks_deg <= the ground inclination");
      put_dataset(g, "grid_column", s.grid_column, I32, NI32, "1",
                  "tag grid column at packing: floor((x - x_begin_m) / grid_column_m)");
      put_dataset(g, "grid_row", s.grid_row, I32, NI32, "1",
                  "tag grid row at packing: floor(depth below the ground / grid_row_m)");

      H5::Group w = f.createGroup("walls");
      put_string(w, "kinds", join(s.wall_kind, ','));
      put_string(w, "description",
                 "rigid wall polylines; polyline k has the vertices first_vertex[k] to "
                 "first_vertex[k+1] - 1; kinds lists the kind of each polyline");
      put_dataset(w, "x", s.wall_x, F64, D, "m", "vertex: horizontal station along the profile");
      put_dataset(w, "y", s.wall_y, F64, D, "m", "vertex: elevation");
      put_dataset(w, "first_vertex", s.first_vertex, I32, NI32, "1",
                  "index of the first vertex of each polyline, and the vertex count last "
                  "(polylines + 1 entries)");
      H5::Group gr = f.createGroup("ground");
      put_string(gr, "description",
                 "simplified ground surface over the whole profile (over the soil body the "
                 "terrain wall is the body's base, not the ground)");
      put_dataset(gr, "x", s.ground_x, F64, D, "m", "vertex: horizontal station along the profile");
      put_dataset(gr, "y", s.ground_y, F64, D, "m", "vertex: ground elevation");
    }
  });
}

SlopeData read_slope_h5(const std::filesystem::path& path) {
  H5::Exception::dontPrint();
  const std::lock_guard<std::recursive_mutex> lock(h5::file_mutex());
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw IoError(path.string() + ": no such file");
  const bool is_hdf5 = guard(path, "checking the file", [&] {
    return H5::H5File::isHdf5(path.string());
  });
  if (!is_hdf5) throw IoError(path.string() + ": not an HDF5 file");
  SlopeData s;
  SlopeProvenance& p = s.provenance;
  const H5::H5File f = guard(path, "opening", [&] { return H5::H5File(path.string(), H5F_ACC_RDONLY); });
  auto attr = [&](const char* name, auto&& reader) {
    if (!guard(path, std::string("looking for attribute ") + name,
               [&] { return f.attrExists(name); }))
      throw IoError(path.string() + ": root attribute '" + name + "' is missing");
    guard(path, std::string("reading attribute ") + name, reader);
  };
  std::string format;
  attr("format", [&] { format = get_string(f, "format"); });
  if (format != kSlopeFormat)
    throw IoError(path.string() + ": attribute 'format' is '" + format + "'; need '" +
                  kSlopeFormat + "'");
  std::int32_t version = 0;
  attr("format_version", [&] {
    version = get_scalar<std::int32_t>(f, "format_version", H5::PredType::NATIVE_INT32);
  });
  if (version != kSlopeFormatVersion)
    throw IoError(path.string() + ": format_version " + std::to_string(version) +
                  "; this runout reads version " + std::to_string(kSlopeFormatVersion));
  auto dbl = [&](const char* name, double& v) {
    attr(name, [&] { v = get_scalar<double>(f, name, H5::PredType::NATIVE_DOUBLE); });
  };
  attr("created_by", [&] { p.created_by = get_string(f, "created_by"); });
  attr("profile", [&] { p.profile = get_string(f, "profile"); });
  attr("profile_notes", [&] { p.profile_notes = split(get_string(f, "profile_notes"), '\n'); });
  dbl("x_begin_m", p.x_begin_m);
  dbl("x_end_m", p.x_end_m);
  dbl("soil_thickness_m", p.soil_thickness_m);
  dbl("r_min_m", p.r_min_m);
  dbl("r_max_m", p.r_max_m);
  dbl("target_porosity", p.target_porosity);
  dbl("porosity", p.porosity);
  attr("seed", [&] { p.seed = get_scalar<std::uint64_t>(f, "seed", H5::PredType::NATIVE_UINT64); });
  dbl("density_kg_m3", p.density_kg_m3);
  attr("settled", [&] {
    p.settled = get_scalar<std::uint8_t>(f, "settled", H5::PredType::NATIVE_UINT8) != 0;
  });
  attr("zone_breaks_deg", [&] { p.zone_breaks_deg = get_doubles(f, "zone_breaks_deg"); });
  dbl("grid_column_m", p.grid_column_m);
  dbl("grid_row_m", p.grid_row_m);

  const auto& D = H5::PredType::NATIVE_DOUBLE;
  const auto& I32 = H5::PredType::NATIVE_INT32;
  s.id = get_dataset<std::uint32_t>(f, path, "/particles/id", H5::PredType::NATIVE_UINT32);
  s.x = get_dataset<double>(f, path, "/particles/x", D);
  s.y = get_dataset<double>(f, path, "/particles/y", D);
  s.radius = get_dataset<double>(f, path, "/particles/radius", D);
  s.zone = get_dataset<std::int32_t>(f, path, "/particles/zone", I32);
  s.grid_column = get_dataset<std::int32_t>(f, path, "/particles/grid_column", I32);
  s.grid_row = get_dataset<std::int32_t>(f, path, "/particles/grid_row", I32);
  s.wall_x = get_dataset<double>(f, path, "/walls/x", D);
  s.wall_y = get_dataset<double>(f, path, "/walls/y", D);
  s.first_vertex = get_dataset<std::int32_t>(f, path, "/walls/first_vertex", I32);
  s.ground_x = get_dataset<double>(f, path, "/ground/x", D);
  s.ground_y = get_dataset<double>(f, path, "/ground/y", D);
  s.wall_kind = guard(path, "reading /walls attribute kinds", [&] {
    const H5::Group w = f.openGroup("/walls");
    if (!w.attrExists("kinds"))
      throw IoError(path.string() + ": attribute 'kinds' of /walls is missing");
    return split(get_string(w, "kinds"), ',');
  });
  check_consistent(s, path.string());
  return s;
}

}  // namespace runout::io
