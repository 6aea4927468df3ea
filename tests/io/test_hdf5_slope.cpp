// slope.h5: the packed slope written and read back exactly, with units on every dataset,
// and readable errors for files that are not slope files.
#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <fstream>

#include "app/io/error.hpp"
#include "app/io/hdf5_slope.hpp"
#include "io_fixture.hpp"

namespace io = runout::io;
using runout_io_test::IoTest;

namespace {

std::string error_of(const std::filesystem::path& p) {
  try {
    io::read_slope_h5(p);
  } catch (const io::IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no IoError for " << p;
  return {};
}

std::string string_attr(const H5::H5Object& obj, const char* name) {
  H5::Attribute a = obj.openAttribute(name);
  std::string s;
  a.read(a.getStrType(), s);
  return s;
}

}  // namespace

using Hdf5Slope = IoTest;

TEST_F(Hdf5Slope, RoundTripIsExact) {
  const io::SlopeData a = runout_io_test::small_slope();
  ASSERT_GT(a.particle_count(), 50u);
  ASSERT_EQ(a.polyline_count(), 3);
  io::write_slope_h5(path("slope.h5"), a);
  EXPECT_EQ(files(), std::vector<std::string>{"slope.h5"}) << "a temporary was left behind";

  const io::SlopeData b = io::read_slope_h5(path("slope.h5"));
  // Exact equality, element by element (vector ==), for every array.
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.x, a.x);
  EXPECT_EQ(b.y, a.y);
  EXPECT_EQ(b.radius, a.radius);
  EXPECT_EQ(b.zone, a.zone);
  EXPECT_EQ(b.grid_column, a.grid_column);
  EXPECT_EQ(b.grid_row, a.grid_row);
  EXPECT_EQ(b.wall_x, a.wall_x);
  EXPECT_EQ(b.wall_y, a.wall_y);
  EXPECT_EQ(b.first_vertex, a.first_vertex);
  EXPECT_EQ(b.wall_kind, a.wall_kind);
  ASSERT_GE(a.ground_x.size(), 3u);
  EXPECT_EQ(b.ground_x, a.ground_x);
  EXPECT_EQ(b.ground_y, a.ground_y);
  const io::SlopeProvenance &p = a.provenance, &r = b.provenance;
  EXPECT_EQ(r.profile, p.profile);
  EXPECT_EQ(r.profile_notes, p.profile_notes);
  EXPECT_EQ(r.created_by, p.created_by);
  EXPECT_EQ(r.x_begin_m, p.x_begin_m);
  EXPECT_EQ(r.x_end_m, p.x_end_m);
  EXPECT_EQ(r.soil_thickness_m, p.soil_thickness_m);
  EXPECT_EQ(r.r_min_m, p.r_min_m);
  EXPECT_EQ(r.r_max_m, p.r_max_m);
  EXPECT_EQ(r.target_porosity, p.target_porosity);
  EXPECT_EQ(r.porosity, p.porosity);
  EXPECT_EQ(r.seed, p.seed);
  EXPECT_EQ(r.density_kg_m3, p.density_kg_m3);
  EXPECT_EQ(r.settled, p.settled);
  EXPECT_EQ(r.zone_breaks_deg, p.zone_breaks_deg);
  EXPECT_EQ(r.grid_column_m, p.grid_column_m);
  EXPECT_EQ(r.grid_row_m, p.grid_row_m);
}

TEST_F(Hdf5Slope, DatasetsCarryUnitsAndTheRootItsProvenance) {
  const io::SlopeData a = runout_io_test::small_slope();
  io::write_slope_h5(path("slope.h5"), a);
  H5::H5File f(path("slope.h5").string(), H5F_ACC_RDONLY);
  for (const char* name : {"/particles/x", "/particles/y", "/particles/radius", "/walls/x",
                           "/walls/y", "/ground/x", "/ground/y"}) {
    H5::DataSet ds = f.openDataSet(name);
    EXPECT_EQ(string_attr(ds, "unit"), "m") << name;
    EXPECT_FALSE(string_attr(ds, "description").empty()) << name;
  }
  for (const char* name : {"/particles/id", "/particles/zone", "/particles/grid_column",
                           "/particles/grid_row", "/walls/first_vertex"})
    EXPECT_EQ(string_attr(f.openDataSet(name), "unit"), "1") << name;
  // Stored as IEEE 64-bit little endian and 32-bit integers, whatever the machine.
  EXPECT_EQ(f.openDataSet("/particles/x").getDataType(), H5::PredType::IEEE_F64LE);
  EXPECT_EQ(f.openDataSet("/particles/id").getDataType(), H5::PredType::STD_U32LE);
  EXPECT_EQ(string_attr(f, "format"), io::kSlopeFormat);
  EXPECT_EQ(string_attr(f, "profile"), "synthetic.csv");
  EXPECT_NE(string_attr(f, "units").find("lengths in m"), std::string::npos);
  EXPECT_NE(string_attr(f, "coordinates").find("not map coordinates"), std::string::npos);
  EXPECT_EQ(string_attr(f.openGroup("/walls"), "kinds"), "terrain,left_end,right_end");
}

TEST_F(Hdf5Slope, BadFilesAreErrorsNamingTheFileAndDataset) {
  EXPECT_NE(error_of(path("none.h5")).find("none.h5: no such file"), std::string::npos);
  {
    std::ofstream(path("text.h5")) << "not hdf5\n";
  }
  EXPECT_NE(error_of(path("text.h5")).find("text.h5: not an HDF5 file"), std::string::npos);

  io::write_slope_h5(path("cut.h5"), runout_io_test::small_slope());
  {
    H5::H5File f(path("cut.h5").string(), H5F_ACC_RDWR);
    f.unlink("/particles/radius");
  }
  const std::string m = error_of(path("cut.h5"));
  EXPECT_NE(m.find("cut.h5"), std::string::npos) << m;
  EXPECT_NE(m.find("/particles/radius is missing"), std::string::npos) << m;

  {
    H5::H5File f(path("other.h5").string(), H5F_ACC_TRUNC);
  }
  const std::string o = error_of(path("other.h5"));
  EXPECT_NE(o.find("other.h5: root attribute 'format' is missing"), std::string::npos) << o;
}

TEST_F(Hdf5Slope, InconsistentArraysAreRefusedBeforeWriting) {
  io::SlopeData a = runout_io_test::small_slope();
  a.radius.pop_back();
  try {
    io::write_slope_h5(path("slope.h5"), a);
    FAIL() << "no IoError";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("particles/radius"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(files().empty());
}
