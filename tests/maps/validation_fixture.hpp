#pragma once
// Shared by the validation tests: a scratch folder per test, small rasters in a run folder
// (tests/support/synthetic_raster.hpp) and field files written with OGR.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "tests/support/run_runout.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/synthetic_raster.hpp"

namespace runout_maps_test {

namespace fs = std::filesystem;

// A 10 x 10 grid of 10 m cells in UTM 43N near Malin (19.16 N, 73.69 E).
constexpr int kEpsg = 32643;
constexpr double kX0 = 436000.0, kY0 = 2119000.0, kCell = 10.0;
constexpr int kN = 10;

inline double cx(int col) { return kX0 + (col + 0.5) * kCell; }
inline double cy(int row) { return kY0 - (row + 0.5) * kCell; }

class MapsTest : public runout::test::ScratchDirTest {
 protected:
  MapsTest() : ScratchDirTest("maps") {}
  void SetUp() override {
    GDALAllRegister();
    ScratchDirTest::SetUp();
    fs::create_directories(run_dir());
  }

 public:  // helpers outside the tests read the run folder
  [[nodiscard]] fs::path run_dir() const { return dir_ / "run"; }
};

/// Writes run/<name> on the standard grid: value(col, row); cells where value is NaN get
/// the nodata value -9999 (set on the band).
inline void write_run_raster(const fs::path& file, const std::function<double(int, int)>& value,
                             int epsg = kEpsg, int nx = kN, int ny = kN, double x0 = kX0) {
  ASSERT_TRUE(runout::test::write_synthetic_geotiff(
      file.string(), epsg, x0, kY0, kCell, nx, ny, [&](double x, double y) {
        const int col = static_cast<int>((x - x0) / kCell), row = static_cast<int>((kY0 - y) / kCell);
        const double v = value(col, row);
        return std::isnan(v) ? -9999.0 : v;
      }));
  GDALDatasetUniquePtr ds(GDALDataset::Open(file.c_str(), GDAL_OF_RASTER | GDAL_OF_UPDATE));
  ASSERT_TRUE(ds);
  ds->GetRasterBand(1)->SetNoDataValue(-9999.0);
}

using FieldValue = std::variant<double, std::string>;
struct Feature {
  std::string wkt;
  std::map<std::string, FieldValue> fields;
};
struct Layer {
  std::string name;
  OGRwkbGeometryType type;
  std::vector<Feature> features;
  int epsg = kEpsg;  ///< 0: no CRS
};

/// Writes a vector file (driver from the extension: .gpkg, .geojson, .shp) of the layers.
inline void write_field(const fs::path& file, const std::vector<Layer>& layers) {
  const std::string ext = file.extension().string();
  const char* drv_name = ext == ".geojson" ? "GeoJSON" : ext == ".shp" ? "ESRI Shapefile" : "GPKG";
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName(drv_name);
  ASSERT_NE(drv, nullptr);
  GDALDatasetUniquePtr ds(drv->Create(file.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  ASSERT_TRUE(ds);
  for (const auto& l : layers) {
    OGRSpatialReference srs;
    if (l.epsg) {
      srs.importFromEPSG(l.epsg);
      srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    }
    OGRLayer* lay = ds->CreateLayer(l.name.c_str(), l.epsg ? &srs : nullptr, l.type, nullptr);
    ASSERT_NE(lay, nullptr);
    // Field index by the name asked for (a Shapefile truncates names to 10 characters).
    std::map<std::string, int> made;
    for (const auto& f : l.features)
      for (const auto& [k, v] : f.fields) {
        if (made.count(k)) continue;
        OGRFieldDefn fd(k.c_str(), std::holds_alternative<double>(v) ? OFTReal : OFTString);
        ASSERT_EQ(lay->CreateField(&fd), OGRERR_NONE);
        made[k] = lay->GetLayerDefn()->GetFieldCount() - 1;
      }
    for (const auto& f : l.features) {
      OGRFeature feat(lay->GetLayerDefn());
      OGRGeometry* g = nullptr;
      ASSERT_EQ(OGRGeometryFactory::createFromWkt(f.wkt.c_str(), nullptr, &g), OGRERR_NONE) << f.wkt;
      feat.SetGeometryDirectly(g);
      for (const auto& [k, v] : f.fields) {
        if (std::holds_alternative<double>(v))
          feat.SetField(made.at(k), std::get<double>(v));
        else
          feat.SetField(made.at(k), std::get<std::string>(v).c_str());
      }
      ASSERT_EQ(lay->CreateFeature(&feat), OGRERR_NONE);
    }
  }
}

/// WKT of the rectangle over cells col0..col1-1, row0..row1-1 (edges on cell boundaries).
inline std::string cells_polygon(int col0, int col1, int row0, int row1) {
  const double xa = kX0 + col0 * kCell, xb = kX0 + col1 * kCell;
  const double ya = kY0 - row1 * kCell, yb = kY0 - row0 * kCell;
  std::ostringstream s;
  s.precision(12);
  s << "POLYGON((" << xa << ' ' << ya << ',' << xb << ' ' << ya << ',' << xb << ' ' << yb << ','
    << xa << ' ' << yb << ',' << xa << ' ' << ya << "))";
  return s.str();
}

inline std::string point_wkt(double x, double y) {
  std::ostringstream s;
  s.precision(15);
  s << "POINT(" << x << ' ' << y << ')';
  return s.str();
}

using runout::test::run;

}  // namespace runout_maps_test
