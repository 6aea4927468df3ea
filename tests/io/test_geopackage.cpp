// walls.gpkg and transects.gpkg: opened with GDAL, the right layers, feature counts,
// fields, coordinates and CRS (none for the cross-section, the map CRS for transects).
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include "app/io/error.hpp"
#include "app/io/geopackage.hpp"
#include "io_fixture.hpp"

namespace io = runout::io;
namespace rp = runout::profiles;
using runout_io_test::IoTest;

namespace {

GDALDatasetUniquePtr open_vector(const std::filesystem::path& p) {
  GDALAllRegister();
  GDALDatasetUniquePtr ds(GDALDataset::Open(p.string().c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  EXPECT_TRUE(ds) << p;
  return ds;
}

long long sql_int(GDALDataset& ds, const std::string& sql) {
  OGRLayer* r = ds.ExecuteSQL(sql.c_str(), nullptr, nullptr);
  EXPECT_NE(r, nullptr) << sql;
  if (!r) return -999;
  OGRFeatureUniquePtr f(r->GetNextFeature());
  const long long v = f ? f->GetFieldAsInteger64(0) : -999;
  ds.ReleaseResultSet(r);
  return v;
}

// A straight transect in the given CRS from (x0, y0) with n samples 1 m apart eastwards.
rp::Transect transect(const std::string& name, const std::string& crs, double x0, double y0,
                      int n, bool geographic_dem) {
  rp::Transect t;
  t.name = name;
  t.crs = crs;
  t.utm_from_geographic = geographic_dem;
  for (int k = 0; k < n; ++k) {
    t.station_m.push_back(k);
    t.map_x.push_back(x0 + k);
    t.map_y.push_back(y0);
    t.z_m.push_back(800.0 - 0.1 * k);
  }
  return t;
}

}  // namespace

using GeoPackage = IoTest;

TEST_F(GeoPackage, WallsLayerHasEveryPolylineWithItsVerticesAndNoCrs) {
  const io::SlopeData s = runout_io_test::small_slope();
  io::write_walls_gpkg(path("walls.gpkg"), s);
  EXPECT_EQ(files(), std::vector<std::string>{"walls.gpkg"}) << "a temporary was left behind";

  GDALDatasetUniquePtr ds = open_vector(path("walls.gpkg"));
  ASSERT_TRUE(ds);
  ASSERT_EQ(ds->GetLayerCount(), 1);
  OGRLayer* layer = ds->GetLayerByName("walls");
  ASSERT_NE(layer, nullptr);
  EXPECT_EQ(wkbFlatten(layer->GetGeomType()), wkbLineString);
  ASSERT_EQ(layer->GetFeatureCount(), s.polyline_count());
  // Engineering coordinates: GeoPackage srs_id -1 (undefined Cartesian), never taken for
  // longitude and latitude, and the description says what the coordinates are.
  EXPECT_EQ(sql_int(*ds, "SELECT srs_id FROM gpkg_contents WHERE table_name = 'walls'"), -1);
  EXPECT_EQ(sql_int(*ds, "SELECT srs_id FROM gpkg_geometry_columns WHERE table_name = 'walls'"),
            -1);
  const OGRSpatialReference* srs = layer->GetSpatialRef();
  if (srs) {
    EXPECT_FALSE(srs->IsGeographic());
  }
  const char* description = layer->GetMetadataItem("DESCRIPTION");
  ASSERT_NE(description, nullptr);
  EXPECT_NE(std::string(description).find("NOT map coordinates"), std::string::npos);
  EXPECT_NE(std::string(description).find("no CRS"), std::string::npos);

  layer->ResetReading();
  int seen = 0;
  for (auto& f : *layer) {
    const int k = f->GetFieldAsInteger("wall_id");
    ASSERT_GE(k, 0);
    ASSERT_LT(k, s.polyline_count());
    EXPECT_EQ(std::string(f->GetFieldAsString("kind")), s.wall_kind[k]);
    const OGRLineString* ls = f->GetGeometryRef()->toLineString();
    ASSERT_EQ(ls->getNumPoints(), s.first_vertex[k + 1] - s.first_vertex[k]);
    for (int v = 0; v < ls->getNumPoints(); ++v) {
      // Doubles go through WKB unchanged.
      EXPECT_EQ(ls->getX(v), s.wall_x[s.first_vertex[k] + v]);
      EXPECT_EQ(ls->getY(v), s.wall_y[s.first_vertex[k] + v]);
    }
    ++seen;
  }
  EXPECT_EQ(seen, 3);
  // The geometry blobs carry the same srs_id (bytes 5-8 of the GeoPackage header).
  EXPECT_EQ(sql_int(*ds, "SELECT count(*) FROM walls WHERE typeof(geom) = 'blob' AND "
                         "substr(geom, 5, 4) = X'FFFFFFFF'"),
            3);
}

TEST_F(GeoPackage, TransectsLayerIsInTheirMapCrs) {
  const std::vector<rp::Transect> ts{transect("upper road", "EPSG:32643", 500100.0, 2120000.0, 11, false),
                                     transect("nala", "EPSG:32643", 500300.0, 2119800.0, 6, false)};
  io::write_transects_gpkg(path("transects.gpkg"), ts, {"upper_road", "nala"},
                           {"dem.tif", "EPSG:32643", "lines.geojson", 1.0});
  GDALDatasetUniquePtr ds = open_vector(path("transects.gpkg"));
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayerByName("transects");
  ASSERT_NE(layer, nullptr);
  ASSERT_EQ(layer->GetFeatureCount(), 2);
  const OGRSpatialReference* srs = layer->GetSpatialRef();
  ASSERT_NE(srs, nullptr);
  EXPECT_STREQ(srs->GetAuthorityCode(nullptr), "32643");
  layer->ResetReading();
  OGRFeatureUniquePtr f(layer->GetNextFeature());
  ASSERT_TRUE(f);
  EXPECT_STREQ(f->GetFieldAsString("id"), "upper_road");
  EXPECT_STREQ(f->GetFieldAsString("name"), "upper road");
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("length_m"), 10.0);
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("spacing_m"), 1.0);
  EXPECT_EQ(f->GetFieldAsInteger("samples"), 11);
  EXPECT_STREQ(f->GetFieldAsString("crs"), "EPSG:32643");
  EXPECT_FALSE(f->IsFieldSetAndNotNull(f->GetFieldIndex("utm_zone")));  // DEM projected
  const OGRLineString* ls = f->GetGeometryRef()->toLineString();
  ASSERT_EQ(ls->getNumPoints(), 11);
  EXPECT_EQ(ls->getX(0), 500100.0);
  EXPECT_EQ(ls->getY(10), 2120000.0);
  EXPECT_EQ(ls->getX(10), 500110.0);
}

TEST_F(GeoPackage, TransectsInDifferentUtmZonesAreStoredInWgs84) {
  // A geographic DEM across the 72 E zone boundary: lines walked in UTM 43N and 44N.
  const std::vector<rp::Transect> ts{transect("west", "EPSG:32643", 700000.0, 2120000.0, 3, true),
                                     transect("east", "EPSG:32644", 300000.0, 2120000.0, 3, true)};
  io::write_transects_gpkg(path("t.gpkg"), ts, {"west", "east"},
                           {"geo.tif", "EPSG:4326", "lines.gpkg", 1.0});
  GDALDatasetUniquePtr ds = open_vector(path("t.gpkg"));
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayer(0);
  ASSERT_NE(layer, nullptr);
  ASSERT_NE(layer->GetSpatialRef(), nullptr);
  EXPECT_STREQ(layer->GetSpatialRef()->GetAuthorityCode(nullptr), "4326");
  layer->ResetReading();
  for (auto& f : *layer) {
    const OGRLineString* ls = f->GetGeometryRef()->toLineString();
    // Longitude first (x): 200 km east of 75 E (43N) is about 76.9 E, 200 km west of 81 E
    // (44N) about 79.1 E, both at about 19.2 N.
    const std::string id = f->GetFieldAsString("id");
    const bool west = id == "west";
    EXPECT_NEAR(ls->getX(0), west ? 76.9 : 79.1, 0.1) << id;
    EXPECT_NEAR(ls->getY(0), 19.17, 0.1) << id;
    EXPECT_STREQ(f->GetFieldAsString("utm_zone"), west ? "43N" : "44N");
  }
}

TEST(UtmZoneLabel, NamesNorthAndSouthZonesOnly) {
  EXPECT_EQ(io::utm_zone_label("EPSG:32643"), "43N");
  EXPECT_EQ(io::utm_zone_label("EPSG:32701"), "1S");
  EXPECT_EQ(io::utm_zone_label("EPSG:32661"), "");  // UPS north, not a UTM zone
  EXPECT_EQ(io::utm_zone_label("EPSG:4326"), "");
  EXPECT_EQ(io::utm_zone_label("EPSG:326ab"), "");
}
