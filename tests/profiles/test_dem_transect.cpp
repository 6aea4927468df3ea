// DEM transects: a synthetic GeoTIFF in EPSG:32643 (UTM 43N, the Malin zone) with a known
// surface, lines in a GeoPackage; sampling reproduces the surface, and bad inputs fail.
#include <gdal_priv.h>
#include <gtest/gtest.h>

#include "tests/support/synthetic_raster.hpp"
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "profiles/dem_transect.hpp"

namespace rp = runout::profiles;
namespace fs = std::filesystem;

namespace {

constexpr double kX0 = 500000.0, kY0 = 2120300.0;  // top-left corner [m], EPSG:32643
constexpr double kPixel = 2.0;                     // [m]
constexpr int kNx = 200, kNy = 150;

// Known surface: a plane, a twist term bilinear interpolation reproduces exactly, and a
// quadratic term it does not. Linear interpolation of a x^2 between nodes h apart errs by
// at most a h^2 / 4 = 2e-4 * 2^2 / 4 = 2e-4 m, inside the 1 mm required.
double surface(double x, double y) {
  const double u = x - kX0, v = y - kY0;
  return 900.0 - 0.12 * u + 0.05 * v + 2e-5 * u * v + 2e-4 * u * u;
}

class DemTransect : public ::testing::Test {
 protected:
  void SetUp() override {
    GDALAllRegister();
    dir_ = fs::temp_directory_path() / ("runout_dem_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Writes the surface sampled at pixel centres; optionally with a CRS and a nodata pixel.
  std::string write_dem(const std::string& name, bool with_crs, int nodata_i = -1,
                        int nodata_j = -1) const {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
    GDALDatasetUniquePtr ds(drv->Create(path(name).c_str(), kNx, kNy, 1, GDT_Float64, nullptr));
    double gt[6] = {kX0, kPixel, 0.0, kY0, 0.0, -kPixel};
    ds->SetGeoTransform(gt);
    if (with_crs) {
      OGRSpatialReference srs;
      srs.importFromEPSG(32643);
      ds->SetSpatialRef(&srs);
    }
    std::vector<double> z(static_cast<std::size_t>(kNx) * kNy);
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i)
        z[static_cast<std::size_t>(j) * kNx + i] =
            surface(kX0 + (i + 0.5) * kPixel, kY0 - (j + 0.5) * kPixel);
    GDALRasterBand* b = ds->GetRasterBand(1);
    if (nodata_i >= 0) {
      b->SetNoDataValue(-9999.0);
      z[static_cast<std::size_t>(nodata_j) * kNx + nodata_i] = -9999.0;
    }
    EXPECT_EQ(b->RasterIO(GF_Write, 0, 0, kNx, kNy, z.data(), kNx, kNy, GDT_Float64, 0, 0),
              CE_None);
    return path(name);
  }

  // Writes lines (vertices in EPSG:32643) to a GeoPackage layer in the given EPSG code.
  std::string write_lines(
      const std::string& name, int epsg,
      const std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>>& lines)
      const {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
    GDALDatasetUniquePtr ds(drv->Create(path(name).c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference utm, srs;
    utm.importFromEPSG(32643);
    utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    srs.importFromEPSG(epsg);
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&utm, &srs));
    OGRLayer* layer = ds->CreateLayer("transects", &srs, wkbLineString, nullptr);
    OGRFieldDefn field("name", OFTString);
    layer->CreateField(&field);
    for (const auto& [label, pts] : lines) {
      OGRFeature f(layer->GetLayerDefn());
      f.SetField("name", label.c_str());
      OGRLineString ls;
      for (auto [x, y] : pts) {
        double px = x, py = y;
        ct->Transform(1, &px, &py);
        ls.addPoint(px, py);
      }
      f.SetGeometry(&ls);
      EXPECT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
    }
    return path(name);
  }

  // Writes one feature `label` as a MULTILINESTRING of `parts` (EPSG:32643) to a GeoPackage.
  std::string write_multiline(const std::string& name, const std::string& label,
                              const std::vector<std::vector<std::pair<double, double>>>& parts) const {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
    GDALDatasetUniquePtr ds(drv->Create(path(name).c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference utm;
    utm.importFromEPSG(32643);
    OGRLayer* layer = ds->CreateLayer("transects", &utm, wkbMultiLineString, nullptr);
    OGRFieldDefn field("name", OFTString);
    layer->CreateField(&field);
    OGRFeature f(layer->GetLayerDefn());
    f.SetField("name", label.c_str());
    OGRMultiLineString ml;
    for (const auto& pts : parts) {
      OGRLineString ls;
      for (auto [x, y] : pts) ls.addPoint(x, y);
      ml.addGeometry(&ls);
    }
    f.SetGeometry(&ml);
    EXPECT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
    return path(name);
  }

  std::string error_of(const std::string& dem, const std::string& lines) const {
    try {
      rp::sample_transects(dem, lines, {});
    } catch (const rp::ProfileError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no ProfileError";
    return {};
  }

  fs::path dir_;
};

using Line = std::vector<std::pair<double, double>>;
const Line kStraight{{kX0 + 20.0, kY0 - 30.0}, {kX0 + 300.0, kY0 - 250.0}};
const Line kBent{{kX0 + 50.0, kY0 - 20.0}, {kX0 + 150.0, kY0 - 120.0}, {kX0 + 380.0, kY0 - 140.0}};

void check_reproduces_surface(const rp::Transect& t, double spacing, const Line& line) {
  ASSERT_GE(t.station_m.size(), 10u);
  EXPECT_EQ(t.crs, "EPSG:32643");
  EXPECT_FALSE(t.utm_from_geographic);
  double length = 0.0;
  for (std::size_t k = 0; k + 1 < line.size(); ++k)
    length += std::hypot(line[k + 1].first - line[k].first, line[k + 1].second - line[k].second);
  // Stations: 0, spacing, 2 spacing ..., and the end of the line (1e-6 m: reprojection
  // round trips of the vertices).
  EXPECT_NEAR(t.station_m.front(), 0.0, 1e-6);
  EXPECT_NEAR(t.station_m.back(), length, 1e-6);
  for (std::size_t k = 1; k + 1 < t.station_m.size(); ++k)
    EXPECT_NEAR(t.station_m[k] - t.station_m[k - 1], spacing, 1e-6);
  for (std::size_t k = 0; k < t.station_m.size(); ++k)
    EXPECT_NEAR(t.z_m[k], surface(t.map_x[k], t.map_y[k]), 1e-3) << "station " << t.station_m[k];
}

}  // namespace

TEST_F(DemTransect, ReproducesAKnownSurfaceWithin1mm) {
  const std::string dem = write_dem("dem.tif", true);
  const std::string lines =
      write_lines("lines.gpkg", 32643, {{"straight", kStraight}, {"bent", kBent}});
  rp::TransectOptions opt;
  opt.spacing_m = 0.7;
  const auto ts = rp::sample_transects(dem, lines, opt);
  ASSERT_EQ(ts.size(), 2u);
  EXPECT_EQ(ts[0].name, "straight");
  check_reproduces_surface(ts[0], 0.7, kStraight);
  check_reproduces_surface(ts[1], 0.7, kBent);
  const rp::Profile p = ts[1].to_profile(dem);
  EXPECT_EQ(p.size(), ts[1].station_m.size());
}

TEST_F(DemTransect, ReprojectsGeographicLinesToTheDemCrs) {
  const std::string dem = write_dem("dem.tif", true);
  const std::string lines = write_lines("lines4326.gpkg", 4326, {{"straight", kStraight}});
  const auto ts = rp::sample_transects(dem, lines, {});
  ASSERT_EQ(ts.size(), 1u);
  check_reproduces_surface(ts[0], 1.0, kStraight);
}

TEST_F(DemTransect, RasterWithoutCrsIsAnError) {
  const std::string m = error_of(write_dem("nocrs.tif", false),
                                 write_lines("l.gpkg", 32643, {{"straight", kStraight}}));
  EXPECT_NE(m.find("no coordinate reference system"), std::string::npos) << m;
}

TEST_F(DemTransect, LinePartlyOutsideIsAnError) {
  const Line out{{kX0 + 20.0, kY0 - 30.0}, {kX0 + 450.0, kY0 - 30.0}};  // raster is 400 m wide
  const std::string m =
      error_of(write_dem("dem.tif", true), write_lines("l.gpkg", 32643, {{"long", out}}));
  EXPECT_NE(m.find("'long'"), std::string::npos) << m;
  EXPECT_NE(m.find("outside"), std::string::npos) << m;
}

TEST_F(DemTransect, NodataAlongTheLineIsAnError) {
  // Pixel (60, 15) lies on the horizontal line y = Y0 - 31 m.
  const Line l{{kX0 + 20.0, kY0 - 31.0}, {kX0 + 300.0, kY0 - 31.0}};
  const std::string m =
      error_of(write_dem("nd.tif", true, 60, 15), write_lines("l.gpkg", 32643, {{"row", l}}));
  EXPECT_NE(m.find("nodata"), std::string::npos) << m;
  EXPECT_NE(m.find("(60, 15)"), std::string::npos) << m;
}

// A layer declared multi-part holds its single lines as MULTILINESTRINGs of one part: such a
// line is sampled as that line (the same 1 mm check); one of two parts is refused by name.
TEST_F(DemTransect, MultiLineOfOnePartIsThatLine) {
  const std::string dem = write_dem("dem.tif", true);
  const auto ts = rp::sample_transects(dem, write_multiline("m1.gpkg", "single", {kBent}), {});
  ASSERT_EQ(ts.size(), 1u);
  EXPECT_EQ(ts[0].name, "single");
  check_reproduces_surface(ts[0], 1.0, kBent);
}

TEST_F(DemTransect, MultiLineOfTwoPartsIsAnError) {
  const std::string m =
      error_of(write_dem("dem.tif", true), write_multiline("m2.gpkg", "pair", {kStraight, kBent}));
  EXPECT_NE(m.find("'pair'"), std::string::npos) << m;
  EXPECT_NE(m.find("of 2 parts"), std::string::npos) << m;
  EXPECT_NE(m.find("Multipart to Singleparts"), std::string::npos) << m;
}

TEST_F(DemTransect, EmptyLineIsAnError) {
  const std::string m =
      error_of(write_dem("dem.tif", true), write_lines("l.gpkg", 32643, {{"void", {}}}));
  EXPECT_NE(m.find("'void'"), std::string::npos) << m;
  EXPECT_NE(m.find("empty"), std::string::npos) << m;
}

TEST_F(DemTransect, GeographicDemIsWalkedInTheUtmZoneOfTheLine) {
  // 0.0001 deg pixels around Malin (73.68 E, 19.16 N: UTM 43N); a plane in lon/lat,
  // which bilinear interpolation reproduces exactly.
  const double lon0 = 73.67, lat0 = 19.17, d = 1e-4;
  auto plane = [&](double lon, double lat) {
    return 800.0 + 1000.0 * (lon - lon0) + 500.0 * (lat - lat0);
  };
  const std::string dem = path("geo.tif");
  ASSERT_TRUE(runout::test::write_synthetic_geotiff(dem, 4326, lon0, lat0, d, 200, 200, plane));
  // A line in UTM 43N inside the raster (about 2 km square).
  OGRSpatialReference geo, utm;
  geo.importFromEPSG(4326);
  geo.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  utm.importFromEPSG(32643);
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> g2u(OGRCreateCoordinateTransformation(&geo, &utm));
  double ax = lon0 + 0.003, ay = lat0 - 0.004, bx = lon0 + 0.015, by = lat0 - 0.016;
  g2u->Transform(1, &ax, &ay);
  g2u->Transform(1, &bx, &by);
  const std::string lines = write_lines("l.gpkg", 4326, {{"geo", {{ax, ay}, {bx, by}}}});
  const auto ts = rp::sample_transects(dem, lines, {});
  ASSERT_EQ(ts.size(), 1u);
  const rp::Transect& t = ts[0];
  EXPECT_TRUE(t.utm_from_geographic);
  EXPECT_EQ(t.crs, "EPSG:32643");
  EXPECT_NEAR(t.station_m.back(), std::hypot(bx - ax, by - ay), 1e-6);
  std::unique_ptr<OGRCoordinateTransformation> u2g(OGRCreateCoordinateTransformation(&utm, &geo));
  for (std::size_t k = 0; k < t.station_m.size(); ++k) {
    double lon = t.map_x[k], lat = t.map_y[k];
    u2g->Transform(1, &lon, &lat);
    // 1 mm: the plane is reproduced exactly; the UTM round trip is good to micrometres.
    EXPECT_NEAR(t.z_m[k], plane(lon, lat), 1e-3) << "station " << t.station_m[k];
  }
}

TEST_F(DemTransect, SelfCrossingLineIsAnError) {
  const double x0 = kStraight.front().first, y0 = kStraight.front().second;
  const std::vector<std::pair<double, double>> loop = {
      {x0, y0}, {x0 + 100.0, y0 + 100.0}, {x0 + 100.0, y0}, {x0, y0 + 100.0}};
  const std::string m =
      error_of(write_dem("dem.tif", true), write_lines("l.gpkg", 32643, {{"bowtie", loop}}));
  EXPECT_NE(m.find("'bowtie'"), std::string::npos) << m;
  EXPECT_NE(m.find("crosses itself"), std::string::npos) << m;
}

// Found by fuzzing (tests/fuzz/corpus/dem_transect/, docs/reliability.md).
TEST_F(DemTransect, RasterNarrowerThanTwoPixelsIsAnError) {
  // One column: bilinear sampling needs the 2 x 2 pixel centres around a station (this read
  // pixel -1 before); the vertical line runs along the column's centres.
  const std::string dem = path("column.tif");
  ASSERT_TRUE(runout::test::write_synthetic_geotiff(dem, 32643, kX0, kY0, kPixel, 1, 50,
                                                    [](double, double) { return 5.0; }));
  const Line down{{kX0 + 1.0, kY0 - 5.0}, {kX0 + 1.0, kY0 - 60.0}};
  const std::string m = error_of(dem, write_lines("l.gpkg", 32643, {{"down", down}}));
  EXPECT_NE(m.find("1 x 50 pixels; sampling needs at least 2 x 2"), std::string::npos) << m;
}

TEST_F(DemTransect, LineWithTooManyStationsIsAnError) {
  // 3 x 3 pixels of 10 000 km: a 2e7 m line inside the raster at 1 m spacing is refused
  // before 2e7 stations are allocated (a hang, then out of memory, before).
  const double px = 1e7;
  const std::string dem = path("coarse.tif");
  ASSERT_TRUE(runout::test::write_synthetic_geotiff(dem, 32643, kX0, kY0, px, 3, 3,
                                                    [](double, double) { return 5.0; }));
  const Line huge{{kX0 + 0.5 * px + 1.0, kY0 - px}, {kX0 + 2.5 * px - 1.0, kY0 - px}};
  const std::string m = error_of(dem, write_lines("l.gpkg", 32643, {{"huge", huge}}));
  EXPECT_NE(m.find("'huge' is 19999998 m long"), std::string::npos) << m;
  EXPECT_NE(m.find("more than 10000000 stations"), std::string::npos) << m;
}

TEST_F(DemTransect, FarAwayVertexIsOutsideNotUndefined) {
  // 1e300 m: the pixel index does not fit an int; the line is reported outside the raster,
  // at its first vertex, before any station is walked.
  const Line far{{kX0 + 20.0, kY0 - 30.0}, {1e300, kY0 - 31.0}};
  const std::string m =
      error_of(write_dem("dem.tif", true), write_lines("l.gpkg", 32643, {{"far", far}}));
  EXPECT_NE(m.find("'far': vertex 2 at (1e+300, "), std::string::npos) << m;
  EXPECT_NE(m.find("lies outside the pixel centres"), std::string::npos) << m;
}
