#include "core/particles.hpp"

#include <omp.h>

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

void Particles::size_reorder_scratch(std::size_t n, std::vector<double>& scratch,
                                     std::vector<std::uint32_t>& scratch32) {
  if (scratch.size() < 2 * n) scratch.resize(2 * n);
  if (scratch32.size() < n) scratch32.resize(n);
}

void Particles::reorder(const std::vector<std::uint32_t>& order) {
  std::vector<double> tmp;
  std::vector<std::uint32_t> tmp32;
  reorder(order, tmp, tmp32, false);
}

void Particles::reorder(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                        std::vector<std::uint32_t>& scratch32, bool forces_zero) {
  const std::size_t n = order.size();
  std::vector<std::uint16_t> tmp16(n);
  size_reorder_scratch(n, scratch, scratch32);
#pragma omp parallel if (n >= 4096)
  {
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t k0 = n * t / nt;
    reorder_part(order, scratch.data() + k0, scratch.data() + n + k0, scratch32.data() + k0, tmp16.data() + k0,
                 forces_zero, k0, n * (t + 1) / nt, [] {
#pragma omp barrier
                 });
  }
}

}  // namespace runout::core
