#include "app/io/geopackage.hpp"

#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <memory>
#include <sstream>

#include "app/io/atomic_file.hpp"
#include "app/io/error.hpp"
#include "app/io/gdal_errors.hpp"
#include "profiles/crs_name.hpp"

namespace runout::io {

namespace {

// ": MSG" of GDAL's last error, and the first one of the write in progress if that differs.
std::string last_gdal_error() {
  const char* m = CPLGetLastErrorMsg();
  const std::string last = m && *m ? std::string(": ") + m : std::string();
  return last + GdalFirstError::active_note(last);
}

GDALDriver& gpkg_driver(const std::filesystem::path& path) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
  if (!drv) throw IoError(path.string() + ": this GDAL build has no GeoPackage (GPKG) driver");
  return *drv;
}

GDALDatasetUniquePtr create_gpkg(const std::filesystem::path& path, const std::string& tmp) {
  CPLErrorReset();
  GDALDatasetUniquePtr ds(gpkg_driver(path).Create(tmp.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) throw IoError(path.string() + ": cannot create the GeoPackage" + last_gdal_error());
  return ds;
}

// srs: nullptr for none; not const because GDAL 3.6's CreateLayer takes it so.
OGRLayer& create_layer(GDALDataset& ds, const std::filesystem::path& path, const char* name,
                       OGRSpatialReference* srs, const std::string& description) {
  CPLStringList lco;
  lco.SetNameValue("IDENTIFIER", name);
  lco.SetNameValue("DESCRIPTION", description.c_str());
  OGRLayer* layer = ds.CreateLayer(name, srs, wkbLineString, lco.List());
  if (!layer)
    throw IoError(path.string() + ": cannot create layer '" + name + "'" + last_gdal_error());
  return *layer;
}

void add_field(OGRLayer& layer, const std::filesystem::path& path, const char* name,
               OGRFieldType type) {
  OGRFieldDefn f(name, type);
  if (layer.CreateField(&f) != OGRERR_NONE)
    throw IoError(path.string() + ": cannot create field '" + name + "'" + last_gdal_error());
}

void add_feature(OGRLayer& layer, OGRFeature& f, const std::filesystem::path& path) {
  if (layer.CreateFeature(&f) != OGRERR_NONE)
    throw IoError(path.string() + ": cannot write a feature to layer '" + layer.GetName() + "'" +
                  last_gdal_error());
}

// Closes the dataset; GDAL 3.6 reports errors at closing only through the error state.
void close(GDALDatasetUniquePtr& ds, const std::filesystem::path& path) {
  CPLErrorReset();
  ds.reset();
  if (CPLGetLastErrorType() >= CE_Failure)
    throw IoError(path.string() + ": writing the GeoPackage failed" + last_gdal_error());
}

// GDAL 3.6 records a layer created without a CRS as srs_id 0, "undefined geographic",
// which readers (GDAL, QGIS) then take for longitude and latitude. Cross-section
// coordinates are Cartesian (station, elevation in metres): srs_id -1 is the GeoPackage
// code for "undefined Cartesian", which GDAL reads back as an engineering CRS. The srs_id
// is set in the two registry tables and in each geometry blob's header (bytes 5-8; -1 is
// 0xFFFFFFFF in either byte order); SQLite's || yields text, so the result is cast back to
// a BLOB (all bytes kept). Run through GDAL, which provides the SQL functions the
// spatial-index triggers call.
void mark_undefined_cartesian(const std::string& tmp, const std::filesystem::path& path,
                              const std::string& table) {
  CPLErrorReset();
  GDALDatasetUniquePtr ds(GDALDataset::Open(tmp.c_str(), GDAL_OF_VECTOR | GDAL_OF_UPDATE));
  if (!ds) throw IoError(path.string() + ": cannot reopen the GeoPackage" + last_gdal_error());
  const std::string statements[] = {
      "UPDATE gpkg_contents SET srs_id = -1 WHERE table_name = '" + table + "'",
      "UPDATE gpkg_geometry_columns SET srs_id = -1 WHERE table_name = '" + table + "'",
      "UPDATE \"" + table +
          "\" SET geom = CAST(substr(geom, 1, 4) || X'FFFFFFFF' || substr(geom, 9) AS BLOB)",
  };
  for (const std::string& sql : statements) {
    CPLErrorReset();
    OGRLayer* r = ds->ExecuteSQL(sql.c_str(), nullptr, nullptr);
    if (r) ds->ReleaseResultSet(r);
    if (CPLGetLastErrorType() >= CE_Failure)
      throw IoError(path.string() + ": cannot mark layer '" + table +
                    "' as undefined Cartesian" + last_gdal_error());
  }
  close(ds, path);
}

OGRSpatialReference srs_from(const std::string& crs, const std::filesystem::path& path) {
  OGRSpatialReference srs;
  if (srs.SetFromUserInput(crs.c_str()) != OGRERR_NONE)
    throw IoError(path.string() + ": unknown CRS '" + crs + "'");
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

struct CtDeleter {
  void operator()(OGRCoordinateTransformation* ct) const {
    OGRCoordinateTransformation::DestroyCT(ct);
  }
};

using profiles::crs_name;

}  // namespace

void write_walls_gpkg(const std::filesystem::path& path, const SlopeData& slope) {
  check_consistent(slope, path.string());
  const std::string description =
      "Wall polylines of the cross-section " + slope.provenance.profile +
      ". Coordinates: x = horizontal station along the profile [m], y = elevation [m]. "
      "These are engineering coordinates of the profile plane, NOT map coordinates: the "
      "layer has no CRS (srs_id -1, undefined Cartesian). kind: terrain = ground, head "
      "scarp step, soil base and toe step; left_end / right_end = vertical walls closing the "
      "domain. wall_id = polyline index, as in walls.csv and slope.h5.";
  const GdalFirstError first;  // the cause of a failed write (full disk), not its follow-ons
  write_via_temporary(path, [&](const std::string& tmp) {
    GDALDatasetUniquePtr ds = create_gpkg(path, tmp);
    OGRLayer& layer = create_layer(*ds, path, "walls", nullptr, description);
    add_field(layer, path, "wall_id", OFTInteger);
    add_field(layer, path, "kind", OFTString);
    for (int k = 0; k < slope.polyline_count(); ++k) {
      OGRFeature f(layer.GetLayerDefn());
      f.SetField("wall_id", k);
      f.SetField("kind", slope.wall_kind[k].c_str());
      OGRLineString ls;
      for (int v = slope.first_vertex[k]; v < slope.first_vertex[k + 1]; ++v)
        ls.addPoint(slope.wall_x[v], slope.wall_y[v]);
      f.SetGeometry(&ls);
      add_feature(layer, f, path);
    }
    close(ds, path);
    mark_undefined_cartesian(tmp, path, "walls");
  });
}

void write_transects_gpkg(const std::filesystem::path& path,
                          const std::vector<profiles::Transect>& transects,
                          const std::vector<std::string>& ids, const TransectSource& source) {
  if (ids.size() != transects.size())
    throw IoError(path.string() + ": " + std::to_string(ids.size()) + " ids for " +
                  std::to_string(transects.size()) + " transects");
  if (transects.empty()) throw IoError(path.string() + ": no transects to write");
  bool one_crs = true;
  for (const auto& t : transects) one_crs = one_crs && t.crs == transects.front().crs;
  const std::string layer_crs = one_crs ? transects.front().crs : "EPSG:4326";
  OGRSpatialReference srs = srs_from(layer_crs, path);

  std::ostringstream d;
  d << "Transect lines sampled from the DEM " << source.dem << " (" << source.dem_crs
    << ") along the lines of " << source.lines << " every " << source.spacing_m
    << " m (and at each line's end). Geometry: the sample points, in " << layer_crs << ". ";
  if (!one_crs)
    d << "The lines were walked in different UTM zones (field crs); they are stored in "
         "EPSG:4326 here. ";
  d << "Fields: id (file transect_<id>.csv), name, length_m [m], spacing_m [m], samples, crs "
       "(CRS the stations were measured in), utm_zone (set when a geographic DEM was walked "
       "in that UTM zone).";

  const GdalFirstError first;  // the cause of a failed write (full disk), not its follow-ons
  write_via_temporary(path, [&](const std::string& tmp) {
    GDALDatasetUniquePtr ds = create_gpkg(path, tmp);
    OGRLayer& layer = create_layer(*ds, path, "transects", &srs, d.str());
    add_field(layer, path, "id", OFTString);
    add_field(layer, path, "name", OFTString);
    add_field(layer, path, "length_m", OFTReal);
    add_field(layer, path, "spacing_m", OFTReal);
    add_field(layer, path, "samples", OFTInteger);
    add_field(layer, path, "crs", OFTString);
    add_field(layer, path, "utm_zone", OFTString);
    for (std::size_t i = 0; i < transects.size(); ++i) {
      const profiles::Transect& t = transects[i];
      std::vector<double> x = t.map_x, y = t.map_y;
      if (t.crs != layer_crs) {
        const OGRSpatialReference from = srs_from(t.crs, path);
        std::unique_ptr<OGRCoordinateTransformation, CtDeleter> ct(
            OGRCreateCoordinateTransformation(&from, &srs));
        if (!ct || !ct->Transform(static_cast<int>(x.size()), x.data(), y.data()))
          throw IoError(path.string() + ": cannot transform transect '" + t.name + "' from " +
                        t.crs + " to " + layer_crs);
      }
      OGRFeature f(layer.GetLayerDefn());
      f.SetField("id", ids[i].c_str());
      f.SetField("name", t.name.c_str());
      f.SetField("length_m", t.station_m.empty() ? 0.0 : t.station_m.back());
      f.SetField("spacing_m", source.spacing_m);
      f.SetField("samples", static_cast<int>(t.station_m.size()));
      f.SetField("crs", t.crs.c_str());
      if (t.utm_from_geographic) f.SetField("utm_zone", utm_zone_label(t.crs).c_str());
      OGRLineString ls;
      for (std::size_t k = 0; k < x.size(); ++k) ls.addPoint(x[k], y[k]);
      f.SetGeometry(&ls);
      add_feature(layer, f, path);
    }
    close(ds, path);
  });
}

std::string utm_zone_label(const std::string& crs) {
  const std::string prefix = "EPSG:32";
  if (crs.size() != prefix.size() + 3 || crs.compare(0, prefix.size(), prefix) != 0) return {};
  const char hemi = crs[prefix.size()], d1 = crs[prefix.size() + 1], d2 = crs[prefix.size() + 2];
  if ((hemi != '6' && hemi != '7') || d1 < '0' || d1 > '9' || d2 < '0' || d2 > '9') return {};
  const int zone = 10 * (d1 - '0') + (d2 - '0');
  if (zone < 1 || zone > 60) return {};
  return std::to_string(zone) + (hemi == '6' ? "N" : "S");
}

std::string raster_crs(const std::string& raster_path) {
  GDALAllRegister();
  CPLErrorReset();
  GDALDatasetUniquePtr ds(GDALDataset::Open(raster_path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw IoError(raster_path + ": cannot open as a GDAL raster" + last_gdal_error());
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  if (!srs || srs->IsEmpty()) return "none";
  return crs_name(*srs);
}

}  // namespace runout::io
