// `runout transect` end to end on a synthetic GeoTIFF (EPSG:32643, a known surface) and
// GeoJSON lines: profile CSVs that read_profile_csv reads back and that reproduce the
// surface within 1 mm, the GeoPackage of the lines, and errors that name the file.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <utility>
#include <vector>

#include "io_fixture.hpp"
#include "profiles/profile_csv.hpp"
#include "tests/support/synthetic_raster.hpp"

namespace rp = runout::profiles;
using runout_io_test::IoTest;
using runout_io_test::q;
using runout_io_test::run;

namespace {

constexpr double kX0 = 500000.0, kY0 = 2120300.0;  // top-left corner [m], EPSG:32643
constexpr double kPixel = 2.0;                     // [m]
constexpr int kNx = 150, kNy = 100;                // 300 m x 200 m

// A plane, a twist term that bilinear interpolation reproduces exactly, and a quadratic
// term it does not: interpolating a u^2 between nodes h apart errs by at most a h^2 / 4 =
// 2e-4 m (a = 2e-4 /m, h = 2 m). With the CSV's 0.1 mm rounding of x, y and z (about 0.05
// mm each, times slopes below 0.3) the total stays well inside 1 mm.
double surface(double x, double y) {
  const double u = x - kX0, v = y - kY0;
  return 900.0 - 0.12 * u + 0.05 * v + 2e-5 * u * v + 2e-4 * u * u;
}

using Line = std::vector<std::pair<double, double>>;
const Line kUpper{{kX0 + 20.0, kY0 - 30.0}, {kX0 + 200.0, kY0 - 150.0}};
const Line kToe{{kX0 + 40.0, kY0 - 20.0}, {kX0 + 120.0, kY0 - 90.0}, {kX0 + 270.0, kY0 - 110.0}};

class TransectCommand : public IoTest {
 protected:
  void SetUp() override {
    IoTest::SetUp();
    GDALAllRegister();
  }

  std::string write_dem(const std::string& name) const {
    const std::string p = path(name).string();
    EXPECT_TRUE(runout::test::write_synthetic_geotiff(p, 32643, kX0, kY0, kPixel, kNx, kNy, surface));
    return p;
  }

  // GeoJSON lines in EPSG:32643 with a 'name' field.
  std::string write_lines(const std::string& name,
                          const std::vector<std::pair<std::string, Line>>& lines) const {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GeoJSON");
    const std::string p = path(name).string();
    GDALDatasetUniquePtr ds(drv->Create(p.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference srs;
    srs.importFromEPSG(32643);
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    OGRLayer* layer = ds->CreateLayer("lines", &srs, wkbLineString, nullptr);
    OGRFieldDefn field("name", OFTString);
    layer->CreateField(&field);
    for (const auto& [label, pts] : lines) {
      OGRFeature f(layer->GetLayerDefn());
      f.SetField("name", label.c_str());
      OGRLineString ls;
      for (auto [x, y] : pts) ls.addPoint(x, y);
      f.SetGeometry(&ls);
      EXPECT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
    }
    return p;
  }
};

double length(const Line& l) {
  double s = 0.0;
  for (std::size_t k = 0; k + 1 < l.size(); ++k)
    s += std::hypot(l[k + 1].first - l[k].first, l[k + 1].second - l[k].second);
  return s;
}

void check_csv(const std::filesystem::path& csv, const Line& line, double spacing,
               const std::string& dem) {
  const rp::Profile p = rp::read_profile_csv(csv.string());  // throws if it does not parse
  ASSERT_GE(p.size(), 10u);
  EXPECT_EQ(p.x_column, "station_m");
  ASSERT_EQ(p.extra.count("map_x_m"), 1u);
  ASSERT_EQ(p.extra.count("map_y_m"), 1u);
  const auto& mx = p.extra.at("map_x_m");
  const auto& my = p.extra.at("map_y_m");
  EXPECT_NEAR(p.x.front(), 0.0, 1e-9);
  EXPECT_NEAR(p.x.back(), length(line), 1e-4);  // printed to 0.1 mm
  for (std::size_t k = 1; k + 1 < p.size(); ++k) EXPECT_NEAR(p.x[k] - p.x[k - 1], spacing, 1e-4);
  for (std::size_t k = 0; k < p.size(); ++k)
    EXPECT_NEAR(p.z[k], surface(mx[k], my[k]), 1e-3) << csv << " station " << p.x[k];
  // Start and end of the line.
  EXPECT_NEAR(mx.front(), line.front().first, 1e-4);
  EXPECT_NEAR(my.back(), line.back().second, 1e-4);
  // Provenance in the '#' header: the DEM, the CRS and the spacing.
  std::string header;
  for (const auto& c : p.comments) header += c + "\n";
  EXPECT_NE(header.find(dem), std::string::npos) << header;
  EXPECT_NE(header.find("crs: EPSG:32643"), std::string::npos) << header;
  EXPECT_NE(header.find("spacing_m: 0.7"), std::string::npos) << header;
}

}  // namespace

TEST_F(TransectCommand, WritesProfileCsvsThatReproduceTheSurfaceWithin1mm) {
  const std::string dem = write_dem("dem.tif");
  const std::string lines = write_lines("lines.geojson", {{"upper slope", kUpper}, {"toe", kToe}});
  std::string out, err;
  const int rc = run("transect --dem " + q(dem) + " --lines " + q(lines) +
                         " --spacing 0.7 --out " + q(path("out")),
                     dir_, out, err);
  ASSERT_EQ(rc, 0) << err;
  check_csv(path("out/transect_upper_slope.csv"), kUpper, 0.7, dem);
  check_csv(path("out/transect_toe.csv"), kToe, 0.7, dem);
  EXPECT_NE(out.find("transect_toe.csv"), std::string::npos) << out;

  GDALDatasetUniquePtr ds(GDALDataset::Open(path("out/transects.gpkg").string().c_str(),
                                            GDAL_OF_VECTOR | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayerByName("transects");
  ASSERT_NE(layer, nullptr);
  EXPECT_EQ(layer->GetFeatureCount(), 2);
  ASSERT_NE(layer->GetSpatialRef(), nullptr);
  EXPECT_STREQ(layer->GetSpatialRef()->GetAuthorityCode(nullptr), "32643");
  layer->ResetReading();
  OGRFeatureUniquePtr f(layer->GetNextFeature());
  ASSERT_TRUE(f);
  EXPECT_STREQ(f->GetFieldAsString("id"), "upper_slope");
  EXPECT_NEAR(f->GetFieldAsDouble("length_m"), length(kUpper), 1e-6);
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("spacing_m"), 0.7);
  // Nothing else in the folder: no temporaries.
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(path("out")))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"transect_toe.csv", "transect_upper_slope.csv",
                                             "transects.gpkg"}));
}

TEST_F(TransectCommand, MissingDemIsAnErrorNamingTheFile) {
  const std::string lines = write_lines("lines.geojson", {{"upper", kUpper}});
  std::string out, err;
  const int rc = run("transect --dem " + q(path("no_such_dem.tif")) + " --lines " + q(lines) +
                         " --out " + q(path("out")),
                     dir_, out, err);
  EXPECT_NE(rc, 0);
  EXPECT_NE(err.find("no_such_dem.tif"), std::string::npos) << err;
  EXPECT_NE(err.find("does not exist"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(path("out")));
}

TEST_F(TransectCommand, LineOutsideTheRasterIsAnErrorNamingTheFiles) {
  const std::string dem = write_dem("dem.tif");
  const Line out_of_dem{{kX0 + 20.0, kY0 - 30.0}, {kX0 + 420.0, kY0 - 30.0}};  // 300 m wide
  const std::string lines = write_lines("lines.geojson", {{"too long", out_of_dem}});
  std::string out, err;
  const int rc = run("transect --dem " + q(dem) + " --lines " + q(lines) + " --out " +
                         q(path("out")),
                     dir_, out, err);
  EXPECT_NE(rc, 0);
  EXPECT_NE(err.find("lines.geojson: line 'too long'"), std::string::npos) << err;
  EXPECT_NE(err.find("outside"), std::string::npos) << err;
  EXPECT_NE(err.find("dem.tif"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(path("out/transects.gpkg")));
}

TEST_F(TransectCommand, BadSpacingIsRefused) {
  std::string out, err;
  const int rc = run("transect --dem a.tif --lines b.gpkg --spacing 0 --out x", dir_, out, err);
  EXPECT_NE(rc, 0);
  EXPECT_NE(err.find("--spacing"), std::string::npos) << err;
}

TEST_F(TransectCommand, HelpDescribesEveryOption) {
  std::string out, err;
  ASSERT_EQ(run("transect --help", dir_, out, err), 0) << err;
  for (const char* opt : {"--dem", "--lines", "--layer", "--band", "--spacing", "--out"})
    EXPECT_NE(out.find(opt), std::string::npos) << opt << " missing from\n" << out;
  EXPECT_NE(out.find("station spacing along each line [m]"), std::string::npos) << out;
}

TEST_F(TransectCommand, GeographicDemIsWalkedInUtmAndTheFilesSaySo) {
  // 0.0001 deg pixels around Malin (73.68 E, 19.16 N: UTM 43N), a plane in lon/lat.
  const double lon0 = 73.67, lat0 = 19.17, d = 1e-4;
  const std::string dem = path("geo.tif").string();
  ASSERT_TRUE(runout::test::write_synthetic_geotiff(
      dem, 4326, lon0, lat0, d, 120, 120,
      [&](double lon, double lat) { return 800.0 + 1000.0 * (lon - lon0) + 500.0 * (lat0 - lat); }));
  // A line without CRS: taken to be in the DEM's (lon, lat).
  const std::string lines = path("geo_lines.geojson").string();
  {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GeoJSON");
    GDALDatasetUniquePtr ds(drv->Create(lines.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRLayer* layer = ds->CreateLayer("lines", nullptr, wkbLineString, nullptr);
    OGRFeature f(layer->GetLayerDefn());
    OGRLineString ls;
    ls.addPoint(lon0 + 0.002, lat0 - 0.002);
    ls.addPoint(lon0 + 0.009, lat0 - 0.010);
    f.SetGeometry(&ls);
    ASSERT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
  }
  std::string out, err;
  ASSERT_EQ(run("transect --dem " + q(dem) + " --lines " + q(lines) + " --spacing 5 --out " +
                    q(path("out")),
                dir_, out, err),
            0)
      << err;
  // No 'name' field: the id is 'feature_<fid>'.
  std::vector<std::filesystem::path> csvs;
  for (const auto& e : std::filesystem::directory_iterator(path("out")))
    if (e.path().extension() == ".csv") csvs.push_back(e.path());
  ASSERT_EQ(csvs.size(), 1u);
  EXPECT_EQ(csvs[0].filename().string().rfind("transect_feature_", 0), 0u) << csvs[0];
  const rp::Profile p = rp::read_profile_csv(csvs[0].string());
  EXPECT_GT(p.size(), 100u);  // about 1.1 km at 5 m
  std::string header;
  for (const auto& c : p.comments) header += c + "\n";
  EXPECT_NE(header.find("crs: EPSG:32643 (UTM zone 43N)"), std::string::npos) << header;
  EXPECT_NE(header.find("the DEM is geographic (EPSG:4326)"), std::string::npos) << header;

  GDALDatasetUniquePtr ds(GDALDataset::Open(path("out/transects.gpkg").string().c_str(),
                                            GDAL_OF_VECTOR | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  OGRLayer* layer = ds->GetLayer(0);
  ASSERT_NE(layer->GetSpatialRef(), nullptr);
  EXPECT_STREQ(layer->GetSpatialRef()->GetAuthorityCode(nullptr), "32643");
  layer->ResetReading();
  OGRFeatureUniquePtr f(layer->GetNextFeature());
  ASSERT_TRUE(f);
  EXPECT_STREQ(f->GetFieldAsString("utm_zone"), "43N");
  EXPECT_STREQ(f->GetFieldAsString("crs"), "EPSG:32643");
}
