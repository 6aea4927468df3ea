// `runout prepare` writes walls.gpkg, slope.h5 and slope.png beside the CSVs, and slope.h5
// holds the same disks as particles.csv.
#include <gtest/gtest.h>

#include <fstream>

#include "app/io/hdf5_slope.hpp"
#include "io_fixture.hpp"

namespace io = runout::io;
using runout_io_test::IoTest;
using runout_io_test::q;
using runout_io_test::run;

using PrepareOutputs = IoTest;

TEST_F(PrepareOutputs, WritesGeoPackageHdf5AndPngBesideTheCsvs) {
  // The 10 deg village bench of the inferred Malin section, packed only (no settling):
  // about a hundred disks, well under a second.
  std::string out, err;
  const int rc = run("prepare --profile " + q(std::string(RUNOUT_DATA_DIR) +
                                               "/malin_profile_inferred.csv") +
                         " --from 220 --to 260 --no-settle --out " + q(path("out")),
                     dir_, out, err);
  ASSERT_EQ(rc, 0) << err;
  for (const char* f : {"walls.csv", "particles.csv", "prepare.json", "walls.gpkg", "slope.h5",
                        "slope.png"})
    EXPECT_TRUE(std::filesystem::exists(path("out") / f)) << f;

  const io::SlopeData s = io::read_slope_h5(path("out/slope.h5"));
  EXPECT_GT(s.particle_count(), 30u);
  EXPECT_EQ(s.polyline_count(), 3);
  EXPECT_FALSE(s.provenance.settled);
  EXPECT_EQ(s.provenance.x_begin_m, 220.0);
  EXPECT_EQ(s.provenance.x_end_m, 260.0);
  EXPECT_NE(s.provenance.profile.find("malin_profile_inferred.csv"), std::string::npos);
  // particles.csv has one row per disk, the same ids in the same order.
  std::ifstream csv(path("out/particles.csv"));
  std::string line;
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("id,", 0) == 0) continue;
    ASSERT_LT(rows, s.particle_count());
    EXPECT_EQ(std::stoul(line.substr(0, line.find(','))), s.id[rows]);
    ++rows;
  }
  EXPECT_EQ(rows, s.particle_count());
}
