#pragma once
// Particle state as one contiguous array per property (structure of arrays).
// Disks of unit thickness, PFC2D convention: m = rho*pi*r^2, I = 0.5*m*r^2.
#include <cstdint>
#include <vector>

namespace runout::core {

struct Particles {
  std::vector<double> x, y;        ///< centre position [m]
  std::vector<double> vx, vy;      ///< velocity [m/s]
  std::vector<double> omega;       ///< angular velocity, counter-clockwise positive [rad/s]
  std::vector<double> fx, fy;      ///< resultant force at the last evaluation, gravity excluded [N]
  std::vector<double> moment;      ///< resultant moment at the last evaluation [N m]
  std::vector<double> radius;      ///< [m]
  std::vector<double> mass;        ///< per unit thickness [kg]
  std::vector<double> inv_mass;    ///< 1/mass, 0 for a fixed particle [1/kg]
  std::vector<double> inv_inertia; ///< 1/I, 0 for a fixed particle [1/(kg m^2)]
  std::vector<std::uint16_t> material;  ///< index into the material table
  std::vector<std::uint32_t> id;   ///< stable identifier; the kernel may reorder particles
  /// Optional external force (loads, pore-water forces): empty, or one per particle [N].
  std::vector<double> fx_ext, fy_ext;

  [[nodiscard]] std::size_t size() const { return x.size(); }

  /// Appends a disk of radius r [m] and density rho [kg/m^3] (mass per unit thickness
  /// rho*pi*r^2). Returns its id (the index it had when added).
  std::uint32_t add(double px, double py, double r, double rho, std::uint16_t mat = 0);

  /// Makes particle i immovable (infinite mass and inertia); its velocity is kept.
  void fix(std::size_t i);

  /// Applies a permutation: new index k holds what was at old index order[k].
  void reorder(const std::vector<std::uint32_t>& order);
  /// The same through caller-kept scratch arrays (of any length; they grow to 2n and n and
  /// keep their capacity, and so do the particle arrays): no allocation once sized.
  /// forces_zero: fx, fy and moment are zero everywhere, and are left as they are.
  void reorder(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
               std::vector<std::uint32_t>& scratch32, bool forces_zero);

  void reserve(std::size_t n);

  /// Gives every per-particle array kPadBytes of spare capacity past its end (moving it to
  /// a new allocation where it has less), so that no memory page holds data of two arrays:
  /// the threads split the disks by index, and where one array's end (the last thread's
  /// disks) shared a page with the next array's start (the first thread's), the first
  /// thread's passes over its first disks ran several times slower (likely the cores'
  /// prefetchers, which work within a page, taking each other's lines). Values and sizes
  /// are kept. reserve() leaves that room already.
  void pad_arrays();
  static constexpr std::size_t kPadBytes = 4096;
};

/// Disk mass per unit thickness [kg]: m = rho*pi*r^2 (PFC2D, t = 1 m).
double disk_mass(double rho, double r);
/// Disk moment of inertia per unit thickness [kg m^2]: I = 0.5*m*r^2.
double disk_inertia(double mass, double r);

}  // namespace runout::core
