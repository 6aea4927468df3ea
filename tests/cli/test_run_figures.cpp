// `runout run` end to end on a tiny synthetic scenario (tests/cli/data/tiny_run.toml: about
// 200 disks, 2 s simulated): the four figures of app/run/run_figures.hpp exist, are PNGs of
// the documented 1600 x 900 px, carry drawn data (not only text and axes), are listed in
// transect.json, and no temporary file is left behind.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include <H5Cpp.h>
#include <nlohmann/json.hpp>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct PngStats {
  int width = 0, height = 0;
  std::size_t colours = 0;  ///< distinct RGB values
  std::size_t bluish = 0;   ///< pixels with blue - red > 0.25
  std::size_t reddish = 0;  ///< pixels with red - blue > 0.25
};

// Reads the PNG back with Cairo; width 0 when Cairo cannot read it.
PngStats stats_of(const fs::path& path) {
  PngStats s;
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> img(
      cairo_image_surface_create_from_png(path.c_str()), &cairo_surface_destroy);
  if (cairo_surface_status(img.get()) != CAIRO_STATUS_SUCCESS) return s;
  cairo_surface_flush(img.get());
  s.width = cairo_image_surface_get_width(img.get());
  s.height = cairo_image_surface_get_height(img.get());
  const int stride = cairo_image_surface_get_stride(img.get());
  const unsigned char* data = cairo_image_surface_get_data(img.get());
  std::set<std::uint32_t> seen;
  for (int y = 0; y < s.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < s.width; ++x) {
      const std::uint32_t px = row[x] & 0x00ffffffu;  // ARGB32 or RGB24, native endian
      seen.insert(px);
      const int r = static_cast<int>((px >> 16) & 0xff), b = static_cast<int>(px & 0xff);
      if (b - r > 64) ++s.bluish;
      if (r - b > 64) ++s.reddish;
    }
  }
  s.colours = seen.size();
  return s;
}

TEST(RunFigures, TinyRunWritesTheFourFigures) {
  const fs::path out = fs::path(::testing::TempDir()) / "runout_run_figures";
  fs::remove_all(out);
  const std::string cmd = std::string("\"") + RUNOUT_EXE + "\" run \"" + RUNOUT_TINY_RUN +
                          "\" --out \"" + out.string() + "\" --quiet --threads 1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const fs::path dir = out / "tiny";

  std::ifstream js(dir / "transect.json");
  ASSERT_TRUE(js) << "no transect.json in " << dir;
  const nlohmann::json j = nlohmann::json::parse(js);
  std::set<std::string> listed;
  for (const auto& f : j.at("files")) listed.insert(f.get<std::string>());

  // Bluish and reddish pixels: titles, ticks and axes are grey (neither), so these count
  // what the figures draw in colour. At least 200 px each where the figure must have both
  // (a line 2 px wide and 100 px long, or 10 disks of 4 px radius, the tiny run's disks
  // being 0.15-0.25 m at about 24 px/m).
  struct Expect {
    const char* name;
    bool bluish, reddish;  // required colour content
  };
  for (const Expect& e : {Expect{"fig4_deformation.png", true, true},  // blue and orange grid cells
                          Expect{"fig5_velocity.png", true, false},    // viridis: slow disks purple-blue
                          Expect{"fig6_kinetic_energy.png", true, true},  // blue and orange curves
                          Expect{"deposit_profile.png", false, true}}) {  // brown deposit, red field bar
    SCOPED_TRACE(e.name);
    EXPECT_TRUE(listed.count(e.name)) << "not listed in transect.json";
    const PngStats s = stats_of(dir / e.name);
    ASSERT_EQ(s.width, 1600) << "missing or unreadable PNG";
    EXPECT_EQ(s.height, 900);
    // A blank image has 1 colour; grey text and axes, however antialiased, at most 256
    // (the grey levels): more than 300 needs colour (the tiny run gives 750-6300).
    EXPECT_GT(s.colours, 300u);
    std::cout << e.name << ": " << s.colours << " colours, " << s.bluish << " bluish, "
              << s.reddish << " reddish px\n";
    if (e.bluish) {
      EXPECT_GT(s.bluish, 200u);
    }
    if (e.reddish) {
      EXPECT_GT(s.reddish, 200u);
    }
  }
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
        << "temporary file left: " << entry.path();
}

}  // namespace

namespace {
bool has_dataset(H5::Group& g, const char* name) { return H5Lexists(g.getId(), name, H5P_DEFAULT) > 0; }
std::vector<double> read_doubles(H5::Group& g, const char* name) {
  H5::DataSet ds = g.openDataSet(name);
  std::vector<double> v(static_cast<std::size_t>(ds.getSpace().getSimpleExtentNpoints()));
  ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}
}  // namespace

// output.fields selects the snapshot fields of run.h5 (position, radius and id always).
// With zone, kinetic_energy and depth: those are there, velocity and displacement are not;
// the per-particle kinetic energies of the snapshot at the trigger add up to the series'
// kinetic energy at t = 0 (the same state), and the depth change at the trigger is zero.
TEST(RunH5, SnapshotsHoldTheSelectedFields) {
  const fs::path out = fs::path(::testing::TempDir()) / "runout_run_fields";
  fs::remove_all(out);
  fs::create_directories(out);
  std::ifstream in(RUNOUT_TINY_RUN);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "[output]\n";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + key.size(), "fields = [\"zone\", \"kinetic_energy\", \"depth\"]\n");
  // The profile CSV is named relative to the scenario: point the copy at the original.
  const std::string csv = "csv = \"tiny_run_slope.csv\"";
  const auto c = text.find(csv);
  ASSERT_NE(c, std::string::npos);
  text.replace(c, csv.size(), "csv = \"" + (fs::path(RUNOUT_TINY_RUN).parent_path() / "tiny_run_slope.csv").string() + "\"");
  const fs::path scenario = out / "tiny_run_fields.toml";
  { std::ofstream(scenario) << text; }
  const std::string cmd = std::string("\"") + RUNOUT_EXE + "\" run \"" + scenario.string() +
                          "\" --out \"" + (out / "run").string() + "\" --quiet --threads 1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  H5::H5File f((out / "run" / "tiny" / "run.h5").string(), H5F_ACC_RDONLY);
  H5::Group s0 = f.openGroup("snapshots/0000");
  for (const char* name : {"position", "radius", "id", "zone", "layer", "kinetic_energy",
                           "station_m", "bulk_thickness_m", "depth_change_m"})
    EXPECT_TRUE(has_dataset(s0, name)) << name;
  for (const char* name : {"velocity", "speed", "spin", "displacement", "grid_column", "material"})
    EXPECT_FALSE(has_dataset(s0, name)) << name;
  double ke = 0.0;
  for (double e : read_doubles(s0, "kinetic_energy")) ke += e;
  H5::Group se = f.openGroup("series");
  const double ke0 = read_doubles(se, "ke_translational_J").at(0) + read_doubles(se, "ke_rotational_J").at(0);
  // Same state, summed in another order: round-off only.
  EXPECT_NEAR(ke, ke0, 1e-9 * ke0 + 1e-12);
  for (double d : read_doubles(s0, "depth_change_m")) EXPECT_NEAR(d, 0.0, 1e-12);
}
