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
  // With sleeping on (empty otherwise): the pair's force and moments at its last evaluation.
  std::vector<double> out_fx, out_fy;    ///< P: force on i from this pair [N]
  std::vector<double> out_mi;            ///< P: moment on i from this pair [N m]
  std::vector<double> out_mj;            ///< P: moment on j from this pair [N m]
  [[nodiscard]] std::size_t size() const { return j.size(); }
};

struct WallList {
  std::vector<std::uint32_t> start;      ///< N+1: wall candidates of particle i
  std::vector<std::int32_t> feature;     ///< W: wall feature code (see walls.hpp)
  std::vector<double> hist_t;            ///< W: tangential history
  std::vector<double> hist_r;            ///< W: rolling moment; empty without rolling resistance
  std::vector<std::uint8_t> touching;    ///< W: in contact at the last evaluation
  [[nodiscard]] std::size_t size() const { return feature.size(); }
  /// Empties the per-candidate arrays, keeping their capacity (start is the caller's).
  void clear_candidates() {
    feature.clear();
    hist_t.clear();
    hist_r.clear();
    touching.clear();
  }
};

/// Parallel bonds: persistent, independent of the neighbour list (a bond holds until it
/// breaks, however far its disks move). Indices are current; the kernel remaps them when it
/// re-orders particles.
struct BondList {
  std::vector<std::uint32_t> i, j;        ///< B: bonded particles
  std::vector<double> fn, fs, mb;         ///< B: bond state, see contact_bond.hpp [N, N, N m]
  std::vector<double> out_fx, out_fy;     ///< B: force on i at the last evaluation [N]
  std::vector<double> out_mi, out_mj;     ///< B: moments on i and j [N m]
  std::vector<double> strength;           ///< B: factor on pb_ten and pb_coh (1 at install) [-]
  std::vector<std::uint8_t> failed;       ///< B: 0, or the bond::Failure of the last step
  std::vector<std::uint32_t> start;       ///< N+1: bonds of particle k are index[start[k] .. start[k+1])
  std::vector<std::uint32_t> index;       ///< 2B
  [[nodiscard]] std::size_t size() const { return i.size(); }
};

/// A bond that broke: when, where (the bond's mid-point), which disks (ids), and how.
struct BondBreak {
  double time_s = 0.0;
  double x = 0.0, y = 0.0;     ///< [m]
  std::uint32_t id_i = 0, id_j = 0;
  std::uint8_t mode = 0;       ///< 1 tension, 2 shear (bond::Failure)
};

}  // namespace runout::core
