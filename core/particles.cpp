#include "core/particles.hpp"

#include <algorithm>
#include <cstdint>
#include <numbers>
#include <vector>

namespace runout::core {

double disk_mass(double rho, double r) { return rho * std::numbers::pi * r * r; }
double disk_inertia(double mass, double r) { return 0.5 * mass * r * r; }

void Particles::reserve(std::size_t n) {
  // With the spare room of pad_arrays(), which then has nothing to move.
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &moment, &radius, &mass, &inv_mass,
                  &inv_inertia})
    v->reserve(n + kPadBytes / sizeof(double));
  material.reserve(n + kPadBytes / sizeof(std::uint16_t));
  id.reserve(n + kPadBytes / sizeof(std::uint32_t));
}

std::uint32_t Particles::add(double px, double py, double r, double rho, std::uint16_t mat) {
  const double m = disk_mass(rho, r);
  const auto new_id = static_cast<std::uint32_t>(x.size());
  x.push_back(px);
  y.push_back(py);
  vx.push_back(0.0);
  vy.push_back(0.0);
  omega.push_back(0.0);
  fx.push_back(0.0);
  fy.push_back(0.0);
  moment.push_back(0.0);
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(m > 0.0 ? 1.0 / m : 0.0);
  const double inertia = disk_inertia(m, r);
  inv_inertia.push_back(inertia > 0.0 ? 1.0 / inertia : 0.0);
  material.push_back(mat);
  id.push_back(new_id);
  return new_id;
}

namespace {
// Gives v the spare room of pad_arrays() if it has not got it (an empty array, fx_ext and
// fy_ext unused, stays as it is). One array at a time: a page past each array's end keeps
// its data off every page of another's, wherever the allocator puts it.
template <class T>
void pad(std::vector<T>& v) {
  const std::size_t room = v.size() + Particles::kPadBytes / sizeof(T);
  if (v.empty() || v.capacity() >= room) return;
  std::vector<T> c;
  c.reserve(room);
  c.assign(v.begin(), v.end());
  v.swap(c);
}
}  // namespace

// Measured (5k hooke, 2 threads, vCPUs ~370 ns apart; the arrays had been allocated one
// after another, 16 B apart): 1.029-1.034x as many particle-steps per second with 4 kB,
// 1.007 with 64 B, 1.012 with 512 B, and no more with 16 kB (10 paired rounds each;
// bench/RESULTS.md, 2026-12-22).
void Particles::pad_arrays() {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &moment, &radius, &mass, &inv_mass,
                  &inv_inertia, &fx_ext, &fy_ext})
    pad(*v);
  pad(material);
  pad(id);
}

void Particles::fix(std::size_t i) {
  inv_mass[i] = 0.0;
  inv_inertia[i] = 0.0;
}

namespace {
// Applies the permutation to the arrays a and b through the scratch arrays ta and tb (each
// of length >= n): copied back, not swapped, so that the arrays keep their capacity and the
// scratch arrays theirs. Called by every thread of a team (an orphaned loop): the gather, a
// barrier (a and b are read everywhere), then each thread copies back the indices it
// gathered, so that each part ends in the cache of the thread that the next passes give it
// (the same static split of [0, n)), not all in the one that would copy alone. No barrier
// after the copy: the next gather into the scratch writes, on each thread, only the indices
// this thread has just copied. Two arrays a barrier: with one, the barriers of the 14
// arrays were much of a re-ordering at 5k disks on two vCPUs far apart (paired A/B, with the
// forces left out when zero: list builds 1.14x faster; bench/RESULTS.md, 2026-12-15).
template <class A, class B>
void permute2(std::vector<A>& a, A* __restrict ta, std::vector<B>& b, B* __restrict tb,
              const std::vector<std::uint32_t>& order) {
  const std::int64_t n = static_cast<std::int64_t>(order.size());
  A* __restrict da = a.data();
  B* __restrict db = b.data();
  const std::uint32_t* __restrict o = order.data();
#pragma omp for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) {
    ta[k] = da[o[k]];
    tb[k] = db[o[k]];
  }
#pragma omp for schedule(static) nowait
  for (std::int64_t k = 0; k < n; ++k) {
    da[k] = ta[k];
    db[k] = tb[k];
  }
}
// The same for one array.
template <class A>
void permute1(std::vector<A>& a, A* __restrict ta, const std::vector<std::uint32_t>& order) {
  const std::int64_t n = static_cast<std::int64_t>(order.size());
  A* __restrict da = a.data();
  const std::uint32_t* __restrict o = order.data();
#pragma omp for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) ta[k] = da[o[k]];
#pragma omp for schedule(static) nowait
  for (std::int64_t k = 0; k < n; ++k) da[k] = ta[k];
}
}  // namespace

void Particles::reorder(const std::vector<std::uint32_t>& order) {
  std::vector<double> tmp;
  std::vector<std::uint32_t> tmp32;
  reorder(order, tmp, tmp32, false);
}

void Particles::reorder(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                        std::vector<std::uint32_t>& scratch32, bool forces_zero) {
  const std::size_t n = order.size();
  // Room for two arrays in the scratch; the caller's (the pair list's spare, ~2.3 n long in
  // dense packings) usually has it.
  if (scratch.size() < 2 * n) scratch.resize(2 * n);
  if (scratch32.size() < n) scratch32.resize(n);
  std::vector<std::uint16_t> tmp16(n);  // 2 bytes per particle
  double* t0 = scratch.data();
  double* t1 = scratch.data() + n;
  // Forces that are zero everywhere stay so under any permutation.
  std::vector<std::vector<double>*> arrays = {&x, &y, &vx, &vy, &omega, &radius, &mass, &inv_mass, &inv_inertia};
  if (!forces_zero) arrays.insert(arrays.end(), {&fx, &fy, &moment});
  if (!fx_ext.empty()) arrays.insert(arrays.end(), {&fx_ext, &fy_ext});
  const std::size_t na = arrays.size();
#pragma omp parallel if (n >= 4096)
  {
    for (std::size_t a = 0; a + 1 < na; a += 2) permute2(*arrays[a], t0, *arrays[a + 1], t1, order);
    if (na % 2 == 1) {
      permute2(*arrays[na - 1], t0, material, tmp16.data(), order);
      permute1(id, scratch32.data(), order);
    } else {
      permute2(material, tmp16.data(), id, scratch32.data(), order);
    }
  }
}

}  // namespace runout::core
