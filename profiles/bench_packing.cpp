// Packing benchmark: 50,000 disks, radii uniform in [0.3, 0.5] m (the Malin field scale,
// d = 0.6-1.0 m, paper Table 3), target porosity 0.15, in a rectangle sized for them.
// Usage: runout_bench_packing [disks] [seed] [target porosity]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "profiles/packing.hpp"

int main(int argc, char** argv) {
  using namespace runout::profiles;
  const double n_disks = argc > 1 ? std::atof(argv[1]) : 50000.0;
  PackingOptions opt;
  opt.r_min_m = 0.3;
  opt.r_max_m = 0.5;
  opt.target_porosity = argc > 3 ? std::atof(argv[3]) : 0.15;
  opt.seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  // E[r^2] for r uniform in [a, b] is (a^2 + ab + b^2) / 3.
  const double a = opt.r_min_m, b = opt.r_max_m;
  const double mean_area = std::numbers::pi * (a * a + a * b + b * b) / 3.0;
  // 0.2 % more area than the mean needs, so that at least n_disks are drawn.
  const double area = 1.002 * n_disks * mean_area / (1.0 - opt.target_porosity);
  const double width = std::sqrt(3.0 * area), height = area / width;  // 3:1 rectangle
  const std::vector<double> px{0.0, width, width, 0.0}, py{0.0, 0.0, height, height};

  const auto t0 = std::chrono::steady_clock::now();
  const Packing p = pack_polygon(px, py, opt);
  const auto t1 = std::chrono::steady_clock::now();
  const double sec = std::chrono::duration<double>(t1 - t0).count();
  std::printf("rectangle %.1f x %.1f m, target porosity %.3f\n", width, height,
              opt.target_porosity);
  std::printf(
      "disks %zu (drawn %zu, dropped %zu, removed %zu, shrunk %zu), porosity %.4f, max overlap "
      "%.4f of r_min,"
      " boundary excess %.3g m, sweeps %d, largest radius reduction %.2f %%\n",
      p.size(), p.drawn, p.dropped, p.removed, p.shrunk, p.porosity, p.max_overlap_ratio,
      p.max_boundary_excess_m, p.sweeps, 100.0 * p.max_shrink_ratio);
  std::printf("time %.3f s%s%s\n", sec, p.note.empty() ? "" : "; note: ", p.note.c_str());
  return 0;
}
