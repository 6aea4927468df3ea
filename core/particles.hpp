#pragma once
// Particle state as one contiguous array per property (structure of arrays).
// Disks of unit thickness, PFC2D convention: m = rho*pi*r^2, I = 0.5*m*r^2.
#include <algorithm>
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

  /// Sizes the scratch of a re-ordering of n disks: two arrays of doubles in scratch, one
  /// of 32 bits in scratch32 (each grown only when short; rebuild() passes arrays of the
  /// pair list, ~2.3 n long in dense packings). The 16-bit one is the caller's (n).
  static void size_reorder_scratch(std::size_t n, std::vector<double>& scratch,
                                   std::vector<std::uint32_t>& scratch32);
  /// Thread t's part of reorder(): the new indices [k0, k1), called by every thread of a
  /// team inside a parallel region, whose parts cover [0, n). sync() is a barrier of the
  /// whole team. Scratch of the part: t0 and t1 (doubles), t32 and t16, k1 - k0 each, for
  /// indices k0 on (so each thread's may lie where that thread wrote last).
  template <class Sync>
  void reorder_part(const std::vector<std::uint32_t>& order, double* t0, double* t1, std::uint32_t* t32,
                    std::uint16_t* t16, bool forces_zero, std::size_t k0, std::size_t k1, Sync&& sync);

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

namespace detail {
// Applies the permutation to [k0, k1) of a (and b, unless null) through the scratch ta (tb),
// indexed from k0:
// copied back, not swapped, so that the arrays keep their capacity and the scratch theirs.
// The gather, a barrier (a and b are read everywhere), then each thread copies back the
// indices it gathered, so that each part ends in the cache of the thread that the next
// passes give it, not all in the one that would copy alone. No barrier after the copy: the
// next gather into the scratch writes, on each thread, only the indices it has just copied.
template <class A, class B, class Sync>
void permute(A* __restrict a, A* __restrict ta, B* __restrict b, B* __restrict tb,
             const std::uint32_t* __restrict o, std::size_t k0, std::size_t k1, Sync& sync) {
  const std::size_t m = k1 - k0;
  const std::uint32_t* __restrict ok = o + k0;
  if (b != nullptr) {
    for (std::size_t k = 0; k < m; ++k) {
      ta[k] = a[ok[k]];
      tb[k] = b[ok[k]];
    }
  } else {
    for (std::size_t k = 0; k < m; ++k) ta[k] = a[ok[k]];
  }
  sync();
  std::copy(ta, ta + m, a + k0);
  if (b != nullptr) std::copy(tb, tb + m, b + k0);
}
}  // namespace detail

// Two arrays a barrier: with one, the barriers of the 14 arrays were much of a re-ordering
// at 5k disks on two vCPUs far apart (paired A/B, with the forces left out when zero: list
// builds 1.14x faster; bench/RESULTS.md, 2026-12-15). Forces that are zero everywhere stay
// so under any permutation.
template <class Sync>
void Particles::reorder_part(const std::vector<std::uint32_t>& order, double* t0, double* t1,
                             std::uint32_t* t32, std::uint16_t* t16, bool forces_zero, std::size_t k0,
                             std::size_t k1, Sync&& sync) {
  std::vector<double>* arrays[14] = {&x, &y, &vx, &vy, &omega, &radius, &mass, &inv_mass, &inv_inertia};
  std::size_t na = 9;
  if (!forces_zero)
    for (auto* v : {&fx, &fy, &moment}) arrays[na++] = v;
  if (!fx_ext.empty())
    for (auto* v : {&fx_ext, &fy_ext}) arrays[na++] = v;
  const std::uint32_t* o = order.data();
  for (std::size_t a = 0; a + 1 < na; a += 2)
    detail::permute(arrays[a]->data(), t0, arrays[a + 1]->data(), t1, o, k0, k1, sync);
  if (na % 2 == 1) {
    detail::permute(arrays[na - 1]->data(), t0, material.data(), t16, o, k0, k1, sync);
    detail::permute<std::uint32_t, std::uint32_t>(id.data(), t32, nullptr, nullptr, o, k0, k1, sync);
  } else {
    detail::permute(material.data(), t16, id.data(), t32, o, k0, k1, sync);
  }
}

/// Disk mass per unit thickness [kg]: m = rho*pi*r^2 (PFC2D, t = 1 m).
double disk_mass(double rho, double r);
/// Disk moment of inertia per unit thickness [kg m^2]: I = 0.5*m*r^2.
double disk_inertia(double mass, double r);

}  // namespace runout::core
