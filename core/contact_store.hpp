#pragma once
// Persistent contact store: a half Verlet list of particle pairs (row i holds j > i) and a
// list of wall features per particle, each with its contact history. Rebuilt when the
// largest displacement since the last build exceeds half the skin; history is carried over.
#include <cstdint>
#include <vector>

namespace runout::core {

struct PairList {
  std::vector<std::uint32_t> row_start;  ///< N+1: pairs of particle i are [row_start[i], row_start[i+1])
  std::vector<std::uint32_t> i;          ///< P: the owner of the row (the SIMD pair loop needs it per pair)
  std::vector<std::uint32_t> j;          ///< P: the partner, j > i
  std::vector<double> hist_t;            ///< P: tangential history (Linear: shear force [N]; Hooke: shear displacement [m])
  std::vector<double> hist_r;            ///< P: rolling moment on i [N m]; empty without rolling resistance
  std::vector<double> out_fx, out_fy;    ///< P: force on i from this pair at the last evaluation [N]
  std::vector<double> out_mi;            ///< P: moment on i from this pair [N m]
  std::vector<double> out_mj;            ///< P: moment on j from this pair [N m]
  std::vector<std::uint32_t> col_start;  ///< N+1: pairs in which particle k is j ...
  std::vector<std::uint32_t> col_pair;   ///< ... are col_pair[col_start[k] .. col_start[k+1])
  [[nodiscard]] std::size_t size() const { return j.size(); }
};

struct WallList {
  std::vector<std::uint32_t> start;      ///< N+1: wall candidates of particle i
  std::vector<std::int32_t> feature;     ///< W: wall feature code (see walls.hpp)
  std::vector<double> hist_t;            ///< W: tangential history
  std::vector<double> hist_r;            ///< W: rolling moment; empty without rolling resistance
  std::vector<std::uint8_t> touching;    ///< W: in contact at the last evaluation
  [[nodiscard]] std::size_t size() const { return feature.size(); }
};

}  // namespace runout::core
