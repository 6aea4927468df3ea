// `runout map` end to end: a synthetic DEM (EPSG:32643), two DEM transect lines and a CSV
// transect in a scenario, synthetic envelope files; the maps it writes, and its errors for a
// missing transect, a bad envelope file and a threshold that does not match.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <fstream>

#include "app/cmd_map.hpp"
#include "maps/raster_io.hpp"
#include "maps/rasterise.hpp"
#include "maps_fixture.hpp"
#include "tests/support/synthetic_raster.hpp"

namespace rm = runout::maps;
using runout_maps_test::MapStepTest;
using runout_maps_test::q;
using runout_maps_test::run;
using runout_maps_test::slurp;

namespace {

constexpr double kX0 = 500000.0, kY0 = 2120300.0;  // DEM top-left corner [m]
constexpr double kPixel = 2.0;
constexpr int kN = 100;  // 200 m x 200 m

double ground(double, double y) { return 1000.0 + 0.3 * (y - kY0); }

// Fields along both lines as functions of the station (distance from the line's north end).
double h_of(double s) { return 2.01 - 0.01 * s; }  // >= 0.5 m up to s = 151 m
double d_of(double s) { return 0.005 * s; }

const char* kScenario = R"([site]
name = "synthetic"
crs = "EPSG:32643"

[[transects]]
id = "west"
dem = "dem.tif"
lines = "lines.gpkg"
line_name = "west"
spacing_m = 2.0

[[transects]]
id = "east"
dem = "dem.tif"
lines = "lines.gpkg"
line_name = "east"
spacing_m = 2.0

[[transects]]
id = "section"
csv = "p.csv"

[materials.soil]
dmin_m = 0.1
dmax_m = 0.2

[slope]
material = "soil"
source_from_m = 0.0
source_to_m = 10.0
soil_thickness_m = 1.0
erodible_bed_m = 0.0
lateral_convergence = 1.0

[[markers]]
name = "Village"
station_m = 100.0

[map]
support_distance_m = 40.0
)";

class MapCommand : public MapStepTest {
 protected:
  void SetUp() override {
    MapStepTest::SetUp();
    GDALAllRegister();
    ASSERT_TRUE(runout::test::write_synthetic_geotiff(path("dem.tif").string(), 32643, kX0, kY0,
                                                      kPixel, kN, kN, ground));
    write_lines();
    std::ofstream(path("p.csv")) << "x_m,z_m\n0,10\n10,0\n";
    std::ofstream(path("s.toml")) << kScenario;
    write_envelope("west", 0.5);
    write_envelope("east", 0.5);
  }

  // North-south lines (by default west and east, 60 m apart), drawn from north to south
  // (stations grow south).
  void write_lines(const std::vector<std::pair<std::string, double>>& lines = {{"west", 60.0},
                                                                               {"east", 120.0}}) const {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
    GDALDatasetUniquePtr ds(
        drv->Create(path("lines.gpkg").c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    OGRSpatialReference srs;
    srs.importFromEPSG(32643);
    OGRLayer* layer = ds->CreateLayer("lines", &srs, wkbLineString, nullptr);
    OGRFieldDefn field("name", OFTString);
    layer->CreateField(&field);
    for (const auto& [name, x] : lines) {
      OGRFeature f(layer->GetLayerDefn());
      f.SetField("name", name.c_str());
      OGRLineString ls;
      ls.addPoint(kX0 + x, kY0 - 20.0);
      ls.addPoint(kX0 + x, kY0 - 180.0);
      f.SetGeometry(&ls);
      ASSERT_EQ(layer->CreateFeature(&f), OGRERR_NONE);
    }
  }

  void write_envelope(const std::string& id, double threshold) const {
    std::filesystem::create_directories(path("out") / id);
    const auto e = runout_maps_test::make_envelope(
        runout_maps_test::range(0.0, 160.0, 2.0),
        {[](double s) { return ground(0.0, kY0 - 20.0 - s); }, h_of, [](double) { return 3.0; },
         d_of, [](double s) { return 0.1 * s; }, [](double) { return 1.0e4; }},
        threshold);
    std::ofstream f(path("out") / id / "envelopes.csv");
    rm::write_envelopes(f, e);
  }

  // --no-run: the tests give the envelopes; a missing one is an error, not a simulation.
  int run_map(std::string& out, std::string& err) const {
    return run("map " + q(path("s.toml")) + " --out " + q(path("out")) + " --no-run", dir_, out, err);
  }
};

std::vector<std::string> tifs(const std::filesystem::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".tif") v.push_back(e.path().filename().string());
  return v;
}

}  // namespace

TEST(Sha256, KnownVector) {
  // FIPS 180-2 example: SHA-256("abc").
  const auto p = std::filesystem::temp_directory_path() / ("runout_sha_" + std::to_string(::getpid()));
  std::ofstream(p) << "abc";
  EXPECT_EQ(rm::sha256_of_file(p),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  std::filesystem::remove(p);
}

TEST_F(MapCommand, WritesTheMapsOnTheDemGrid) {
  std::string out, err;
  ASSERT_EQ(run_map(out, err), 0) << out << err;
  EXPECT_NE(out.find("transect 'section': skipped: a CSV profile"), std::string::npos) << out;
  for (const char* f : {"deposit_depth", "max_flow_height", "max_velocity", "max_pressure",
                        "arrival_time", "intensity_class", "support"}) {
    EXPECT_TRUE(std::filesystem::exists(path("out") / (std::string(f) + ".tif"))) << f;
    EXPECT_TRUE(std::filesystem::exists(path("out") / (std::string(f) + ".qml"))) << f;
  }
  for (const char* f : {"runout_extent.gpkg", "map.png", "map.json"})
    EXPECT_TRUE(std::filesystem::exists(path("out") / f)) << f;

  GDALDatasetUniquePtr ds(GDALDataset::Open((path("out") / "deposit_depth.tif").c_str(),
                                            GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  double gt[6];
  ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
  EXPECT_EQ(gt[0], kX0);  // the DEM's grid
  EXPECT_EQ(gt[1], kPixel);
  EXPECT_EQ(gt[3], kY0);
  EXPECT_EQ(ds->GetRasterXSize(), kN);
  EXPECT_STREQ(ds->GetSpatialRef()->GetAuthorityCode(nullptr), "32643");
  EXPECT_EQ(std::string(ds->GetMetadataItem("SCENARIO_SHA256")), rm::sha256_of_file(path("s.toml")));
  EXPECT_STREQ(ds->GetMetadataItem("DEPTH_CONVENTION"), "vertical");
  EXPECT_STREQ(ds->GetMetadataItem("ARRIVAL_THRESHOLD_M"), "0.5");
  EXPECT_STREQ(ds->GetMetadataItem("SUPPORT_DISTANCE_M"), "40");
  EXPECT_STREQ(ds->GetMetadataItem("TRANSECTS"), "west,east");

  // Between the lines the deposit is linear in the northing (0.005 per metre of station);
  // Float32 storage rounds it to ~1e-7 relative, hence 1e-5 m.
  std::vector<float> d(kN * kN);
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, kN, kN, d.data(), kN, kN, GDT_Float32,
                                           0, 0),
            CE_None);
  int checked = 0;
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) {
      const double x = kX0 + (i + 0.5) * kPixel, y = kY0 - (j + 0.5) * kPixel;
      const double s = kY0 - 20.0 - y;
      if (x > kX0 + 60.0 && x < kX0 + 120.0 && s > 0.0 && s < 160.0) {
        ASSERT_NEAR(d[j * kN + i], d_of(s), 1e-5) << i << " " << j;
        ++checked;
      }
      if (x < kX0 + 20.0 - 1.0 || x > kX0 + 160.0 + 1.0) {  // beyond the 40 m support
        ASSERT_EQ(d[j * kN + i], -9999.0f) << i << " " << j;
      }
    }
  EXPECT_EQ(checked, 30 * 80);

  // The transects layer: angle of reach over the stretch with h >= 0.5 m (stations 0..150 m).
  GDALDatasetUniquePtr v(GDALDataset::Open((path("out") / "runout_extent.gpkg").c_str(),
                                           GDAL_OF_VECTOR | GDAL_OF_READONLY));
  ASSERT_TRUE(v);
  OGRLayer* tl = v->GetLayerByName("transects");
  ASSERT_NE(tl, nullptr);
  EXPECT_EQ(tl->GetFeatureCount(), 2);
  tl->ResetReading();
  std::unique_ptr<OGRFeature> f(tl->GetNextFeature());
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("runout_length_m"), 150.0);
  EXPECT_NEAR(f->GetFieldAsDouble("tan_reach"), 0.3, 1e-12);  // the DEM's 0.3 slope
  EXPECT_NEAR(f->GetFieldAsDouble("arrival_s_village"), 10.0, 1e-12);  // t = 0.1 s per m
  EXPECT_NE(slurp(path("out") / "map.json").find("\"assessed_cells\""), std::string::npos);
}

// Two transects with one id would write to one result folder (DIR/<id>): refused, by
// `runout map` and by `runout run`, naming both. Here, a layer read whole whose line names
// become the same id ("a b" and "a_b": "all_a_b"), and a CSV transect with the id a line
// gets ("all_c").
TEST_F(MapCommand, TransectsWithOneIdAreRefused) {
  write_lines({{"a b", 60.0}, {"a_b", 120.0}, {"c", 90.0}});
  // kScenario with its transects replaced: one over the whole layer, one CSV transect.
  std::string one_layer = kScenario;
  const auto t0 = one_layer.find("[[transects]]"), t1 = one_layer.find("[materials.soil]");
  one_layer.replace(t0, t1 - t0, "[[transects]]\nid = \"all\"\ndem = \"dem.tif\"\nlines = \"lines.gpkg\"\n"
                                 "spacing_m = 2.0\n[[transects]]\nid = \"CSV_ID\"\ncsv = \"p.csv\"\n");
  auto with_csv_id = [&](const std::string& id) {
    std::string t = one_layer;
    t.replace(t.find("CSV_ID"), 6, id);
    return t;
  };
  const std::string lines = path("lines.gpkg").string();
  std::ofstream(path("s.toml")) << with_csv_id("section");
  for (const char* cmd : {"map", "run"}) {
    std::string out, err;
    EXPECT_NE(run(std::string(cmd) + " " + q(path("s.toml")) + " --out " + q(path(std::string("o_") + cmd)), dir_, out, err), 0) << cmd;
    EXPECT_NE(err.find("line 'a b' of " + lines + " (transect 'all') and line 'a_b' of " + lines +
                       " (transect 'all') both have the transect id 'all_a_b'"), std::string::npos)
        << cmd << ": " << err;
  }
  write_lines({{"a", 60.0}, {"c", 120.0}});
  std::ofstream(path("s.toml")) << with_csv_id("all_c");
  std::string out, err;
  EXPECT_NE(run("run " + q(path("s.toml")) + " --out " + q(path("o_csv")), dir_, out, err), 0);
  EXPECT_NE(err.find("line 'c' of " + lines + " (transect 'all') and transect 'all_c' (" +
                     path("p.csv").string() + ") both have the transect id 'all_c'"), std::string::npos)
      << err;
  EXPECT_FALSE(std::filesystem::exists(path("o_csv") / "all_c"));
}

// line_name must pick one line: two lines of that name are refused.
TEST_F(MapCommand, LineNameOfTwoLinesIsRefused) {
  write_lines({{"west", 60.0}, {"west", 120.0}, {"east", 90.0}});
  std::string out, err;
  EXPECT_NE(run_map(out, err), 0);
  EXPECT_NE(err.find("transect 'west': line_name = \"west\" names 2 lines of " +
                     path("lines.gpkg").string()), std::string::npos) << err;
  EXPECT_TRUE(tifs(path("out")).empty());  // nothing written
}

TEST_F(MapCommand, MissingTransectIsNamedWithTheCommandThatMakesIt) {
  std::filesystem::remove(path("out") / "east" / "envelopes.csv");
  std::string out, err;
  EXPECT_NE(run_map(out, err), 0);
  EXPECT_NE(err.find("transect 'east': no results"), std::string::npos) << err;
  EXPECT_NE(err.find("`runout run "), std::string::npos) << err;
  EXPECT_TRUE(tifs(path("out")).empty());  // nothing written
}

// A raster grid over map.max_raster_cells is refused before any envelope is read, any
// transect is run or any raster is allocated (app/limits.hpp). 200 m / 1 mm = 200 000 cells
// a side, 4e10 in all: the int columns of maps::Grid could not even hold the product, and the
// rasters would need about 2.4 TB. "Before the work": the east envelopes are removed, so a
// check that came after reading them would report the missing transect instead.
TEST_F(MapCommand, RasterOverTheCellLimitIsRefusedBeforeAnyWork) {
  std::ofstream(path("s.toml"), std::ios::app) << "cell_size_m = 0.001\n";  // into [map]
  std::filesystem::remove(path("out") / "east" / "envelopes.csv");
  std::string out, err;
  EXPECT_NE(run_map(out, err), 0);
  EXPECT_NE(err.find(path("s.toml").string()), std::string::npos) << err;
  EXPECT_NE(err.find("map.cell_size_m = 0.001 m over the DEM"), std::string::npos) << err;
  EXPECT_NE(err.find("(200 m x 200 m) gives 200 000 x 200 000 = 40 000 000 000 raster cells"),
            std::string::npos) << err;
  EXPECT_NE(err.find("map.max_raster_cells = 100 000 000"), std::string::npos) << err;
  EXPECT_NE(err.find("raise map.max_raster_cells in"), std::string::npos) << err;
  EXPECT_TRUE(tifs(path("out")).empty());
  EXPECT_FALSE(std::filesystem::exists(path("out") / "map.json"));

  // Raised above the count (and with the envelopes back), the same grid is checked no more:
  // a coarser 4 m cell keeps the test fast, 50 x 50 cells under a limit of 2 500.
  write_envelope("east", 0.5);
  std::string text = slurp(path("s.toml"));
  text.replace(text.find("cell_size_m = 0.001"), 19, "cell_size_m = 4.0\nmax_raster_cells = 2500");
  std::ofstream(path("s.toml")) << text;
  ASSERT_EQ(run_map(out, err), 0) << out << err;
  EXPECT_TRUE(std::filesystem::exists(path("out") / "map.json"));
  // One cell fewer allowed than the grid has: refused.
  text.replace(text.find("max_raster_cells = 2500"), 23, "max_raster_cells = 2499");
  std::ofstream(path("s.toml")) << text;
  EXPECT_NE(run_map(out, err), 0);
  EXPECT_NE(err.find("50 x 50 = 2 500 raster cells, more than map.max_raster_cells = 2 499"),
            std::string::npos) << err;
}

TEST_F(MapCommand, BadEnvelopeFileIsNamedWithLineAndValue) {
  std::ofstream(path("out") / "west" / "envelopes.csv")
      << "# arrival_threshold_m = 0.5\n"
         "station_m,ground_z_m,max_flow_height_m,max_velocity_m_s,deposit_depth_m,"
         "arrival_time_s,max_pressure_pa\n0,1000,1,1,0,0,10\n2,999,1,-3,0,0,10\n";
  std::string out, err;
  EXPECT_NE(run_map(out, err), 0);
  EXPECT_NE(err.find("west/envelopes.csv:4: column 4 (max_velocity_m_s) = '-3'"), std::string::npos)
      << err;
  EXPECT_TRUE(tifs(path("out")).empty());
}

TEST_F(MapCommand, ThresholdMustMatchTheScenario) {
  write_envelope("east", 0.3);
  std::string out, err;
  EXPECT_NE(run_map(out, err), 0);
  EXPECT_NE(err.find("east/envelopes.csv: arrival_threshold_m = 0.3 m, but the scenario's "
                     "output.arrival_threshold_m is 0.5 m"),
            std::string::npos)
      << err;
}

TEST_F(MapCommand, EnsureCallbackCanMakeMissingResults) {
  // The hook `runout run` will use: called once per mapped transect, in scenario order, and
  // free to make a missing envelope file before returning its path. Also a coarser grid.
  std::filesystem::remove(path("out") / "east" / "envelopes.csv");
  std::ofstream(path("s5.toml")) << kScenario << "cell_size_m = 5.0\n";
  std::vector<std::string> asked;
  const runout::app::EnsureTransectResults ensure = [&](const std::string& id) {
    asked.push_back(id);
    const auto f = path("out") / id / "envelopes.csv";
    if (!std::filesystem::exists(f)) write_envelope(id, 0.5);
    return f;
  };
  ASSERT_EQ(runout::app::run_map({path("s5.toml").string(), path("out").string()}, ensure), 0);
  EXPECT_EQ(asked, (std::vector<std::string>{"west", "east"}));
  GDALDatasetUniquePtr ds(GDALDataset::Open((path("out") / "support.tif").c_str(),
                                            GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  EXPECT_EQ(ds->GetRasterXSize(), 40);  // 200 m in 5 m cells
  double gt[6];
  ds->GetGeoTransform(gt);
  EXPECT_EQ(gt[1], 5.0);
  EXPECT_EQ(gt[0], kX0);
}

// [ensemble]: three members whose envelopes are constant along both lines, so that every
// assessed cell has a known class in each: none (h = 0), medium (h = 0.8 m: h > 0 but not
// > 1 m) and strong (h = 2 m, v = 3 m/s; Swiss rule, data/intensity/swiss-debris-flow.toml).
// A constant field interpolates to the same constant in every triangle, so each cell's
// probability is exactly known: P(>= medium) = 2/3 and P(>= strong) = 1/3 wherever the
// scenario's own map is assessed, nodata elsewhere (same stations, so the same support).
TEST_F(MapCommand, EnsembleGivesTheFractionOfMembersAtEachClass) {
  std::ofstream(path("s.toml"), std::ios::app)
      << "\n[ensemble]\nvary = [\"materials.soil.fric=0.2,0.3,0.4\"]\n";
  struct M {
    const char* folder;
    double h_m, v_m_s;
  };
  for (const M& m : {M{"fric-0.2", 0.0, 0.0}, M{"fric-0.3", 0.8, 3.0}, M{"fric-0.4", 2.0, 3.0}})
    for (const char* id : {"west", "east"}) {
      const auto d = path("out") / "ensemble" / m.folder / id;
      std::filesystem::create_directories(d);
      const double h = m.h_m, v = m.v_m_s;
      const double t = h > 0.5 ? 1.0 : std::nan("");
      const auto e = runout_maps_test::make_envelope(
          runout_maps_test::range(0.0, 160.0, 2.0),
          {[](double s) { return ground(0.0, kY0 - 20.0 - s); }, [h](double) { return h; },
           [v](double) { return v; }, [](double) { return 0.0; }, [t](double) { return t; },
           [](double) { return 0.0; }});
      std::ofstream f(d / "envelopes.csv");
      rm::write_envelopes(f, e);
    }
  std::string out, err;
  ASSERT_EQ(run_map(out, err), 0) << err;
  EXPECT_NE(out.find("ensemble.json: 3 members"), std::string::npos) << out;

  auto read = [&](const char* file) {
    GDALDatasetUniquePtr ds(GDALDataset::Open((path("out") / file).c_str(),
                                              GDAL_OF_RASTER | GDAL_OF_READONLY));
    EXPECT_TRUE(ds) << file;
    std::vector<float> v(static_cast<std::size_t>(kN) * kN);
    if (ds) {
      EXPECT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, kN, kN, v.data(), kN, kN,
                                               GDT_Float32, 0, 0, nullptr),
                CE_None);
    }
    return v;
  };
  const std::vector<float> support = read("support.tif");
  const std::vector<float> medium = read("exceedance_medium.tif");
  const std::vector<float> strong = read("exceedance_strong.tif");
  std::size_t assessed = 0;
  for (std::size_t i = 0; i < support.size(); ++i) {
    if (support[i] == static_cast<float>(rm::kNodata)) {
      ASSERT_EQ(medium[i], static_cast<float>(rm::kNodata)) << i;
      ASSERT_EQ(strong[i], static_cast<float>(rm::kNodata)) << i;
      continue;
    }
    ++assessed;
    // Float32 of 2/3 and 1/3: the raster stores single precision.
    ASSERT_EQ(medium[i], static_cast<float>(2.0 / 3.0)) << i;
    ASSERT_EQ(strong[i], static_cast<float>(1.0 / 3.0)) << i;
  }
  EXPECT_GT(assessed, 1000u);  // the band between the lines and 40 m beside them
  GDALDatasetUniquePtr ds(GDALDataset::Open((path("out") / "exceedance_strong.tif").c_str(),
                                            GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  EXPECT_STREQ(ds->GetMetadataItem("ENSEMBLE_MEMBERS"), "3");
  EXPECT_STREQ(ds->GetMetadataItem("CLASS"), "strong");
  const std::string js = slurp(path("out") / "ensemble.json");
  EXPECT_NE(js.find("\"fric=0.4\""), std::string::npos) << js;
}

TEST_F(MapCommand, EnsembleMemberWithoutEnvelopesIsNamed) {
  std::ofstream(path("s.toml"), std::ios::app)
      << "\n[ensemble]\nvary = [\"materials.soil.fric=0.2\"]\n";
  std::string out, err;
  EXPECT_NE(run_map(out, err), 0);
  EXPECT_NE(err.find("ensemble/fric-0.2/west/envelopes.csv"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(path("out") / "ensemble.json"));
}

TEST_F(MapCommand, EnsembleCannotVaryTheTransects) {
  std::ofstream(path("s.toml"), std::ios::app)
      << "\n[ensemble]\nvary = [\"transects[0].spacing_m=1,2\"]\n";
  std::string out, err;
  EXPECT_EQ(run_map(out, err), 2);
  EXPECT_NE(err.find("ensemble.vary[0]"), std::string::npos) << err;
  EXPECT_NE(err.find("every member is mapped on the same transects"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(path("out") / "deposit_depth.tif"));
}
