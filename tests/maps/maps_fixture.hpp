#pragma once
// Shared by the maps tests: a scratch folder per test, synthetic envelopes, and running the
// built `runout`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "maps/envelopes.hpp"
#include "tests/support/run_runout.hpp"
#include "tests/support/scratch_dir.hpp"

namespace runout_maps_test {

namespace fs = std::filesystem;

class MapStepTest : public runout::test::ScratchDirTest {
 protected:
  MapStepTest() : ScratchDirTest("maps") {}
};

/// An envelope at `stations` whose fields are functions of the station.
struct Fields {
  std::function<double(double)> ground, h, v, d, t, p;  // t returns NaN for never
};

inline runout::maps::Envelope make_envelope(const std::vector<double>& stations, const Fields& f,
                                            double threshold_m = 0.5) {
  runout::maps::Envelope e;
  e.arrival_threshold_m = threshold_m;
  e.provenance = {"synthetic envelope (tests/maps)"};
  for (double s : stations) {
    e.station_m.push_back(s);
    e.ground_z_m.push_back(f.ground(s));
    e.max_flow_height_m.push_back(f.h(s));
    e.max_velocity_m_s.push_back(f.v(s));
    e.deposit_depth_m.push_back(f.d(s));
    e.arrival_time_s.push_back(f.t(s));
    e.max_pressure_pa.push_back(f.p(s));
  }
  return e;
}

inline std::vector<double> range(double a, double b, double step) {
  std::vector<double> v;
  for (double s = a; s <= b + 1e-9; s += step) v.push_back(s);
  return v;
}

using runout::test::q;
using runout::test::run;
using runout::test::slurp;

}  // namespace runout_maps_test
