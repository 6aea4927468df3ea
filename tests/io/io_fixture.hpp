#pragma once
// Shared by the io tests: a scratch folder per test and a small packed slope (two zones).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/io/slope_data.hpp"
#include "profiles/slope.hpp"
#include "tests/support/run_runout.hpp"
#include "tests/support/scratch_dir.hpp"

namespace runout_io_test {

namespace fs = std::filesystem;

class IoTest : public runout::test::ScratchDirTest {
 protected:
  IoTest() : ScratchDirTest("io") {}

  // Files in the scratch folder (to check that no temporary is left behind).
  [[nodiscard]] std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

// A 60 m profile: 30 deg over x = 0-30 m, 10 deg over 30-60 m; 2 m of soil over 5-55 m,
// disks of radius 0.3-0.5 m (about 150): zones 3 and 1 with the default breaks.
inline runout::io::SlopeData small_slope() {
  namespace rp = runout::profiles;
  rp::Profile p;
  p.source = "synthetic.csv";
  p.comments = {"synthetic two-segment profile", "for the io tests"};
  p.x = {0.0, 30.0, 60.0};
  const double t30 = std::tan(30.0 * 3.14159265358979323846 / 180.0);
  const double t10 = std::tan(10.0 * 3.14159265358979323846 / 180.0);
  p.z = {100.0, 100.0 - 30.0 * t30, 100.0 - 30.0 * t30 - 30.0 * t10};
  rp::SlopeOptions o;
  o.x_begin_m = 5.0;
  o.x_end_m = 55.0;
  o.soil_thickness_m = 2.0;
  o.packing.r_min_m = 0.3;
  o.packing.r_max_m = 0.5;
  o.packing.seed = 7;
  const rp::PackedSlope s = rp::build_slope(p, o);
  runout::io::SlopeProvenance prov;
  prov.profile = p.source;
  prov.profile_notes = p.comments;
  prov.soil_thickness_m = o.soil_thickness_m;
  prov.r_min_m = o.packing.r_min_m;
  prov.r_max_m = o.packing.r_max_m;
  prov.seed = o.packing.seed;
  prov.density_kg_m3 = o.density;
  prov.settled = false;
  prov.zone_breaks_deg = o.zone_breaks_deg;
  prov.grid_column_m = o.grid_column_m;
  prov.grid_row_m = o.grid_row_m;
  return runout::io::slope_data(s, prov);
}

using runout::test::q;
using runout::test::run;

}  // namespace runout_io_test
