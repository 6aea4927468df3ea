#include "core/particles.hpp"

#include <algorithm>
#include <cstdint>
#include <numbers>

namespace runout::core {

double disk_mass(double rho, double r) { return rho * std::numbers::pi * r * r; }
double disk_inertia(double mass, double r) { return 0.5 * mass * r * r; }

void Particles::reserve(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &moment, &radius, &mass, &inv_mass,
                  &inv_inertia})
    v->reserve(n);
  material.reserve(n);
  id.reserve(n);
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

void Particles::fix(std::size_t i) {
  inv_mass[i] = 0.0;
  inv_inertia[i] = 0.0;
}

namespace {
// Applies the permutation to v through a scratch array that may be longer than v: copied
// back, not swapped, so that v keeps its own capacity and the scratch its own. Called by
// every thread of a team (an orphaned loop): the gather, a barrier (v is read everywhere),
// then each thread copies back the indices it gathered, so that each part of v ends in the
// cache of the thread that the next passes give it (the same static split of [0, n)), not
// all in the one that would copy alone. No barrier after the copy: the next gather into
// the scratch writes, on each thread, only the indices this thread has just copied.
template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, T* __restrict t) {
  const std::int64_t n = static_cast<std::int64_t>(order.size());
  T* __restrict d = v.data();
  const std::uint32_t* __restrict o = order.data();
#pragma omp for schedule(static)
  for (std::int64_t k = 0; k < n; ++k) t[k] = d[o[k]];
#pragma omp for schedule(static) nowait
  for (std::int64_t k = 0; k < n; ++k) d[k] = t[k];
}
}  // namespace

void Particles::reorder(const std::vector<std::uint32_t>& order) {
  std::vector<double> tmp;
  std::vector<std::uint32_t> tmp32;
  reorder(order, tmp, tmp32);
}

void Particles::reorder(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                        std::vector<std::uint32_t>& scratch32) {
  const std::size_t n = order.size();
  if (scratch.size() < n) scratch.resize(n);
  if (scratch32.size() < n) scratch32.resize(n);
  std::vector<std::uint16_t> tmp16(n);  // 2 bytes per particle
  double* t = scratch.data();
#pragma omp parallel if (n >= 4096)
  {
    for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &moment, &radius, &mass, &inv_mass,
                    &inv_inertia})
      permute(*v, order, t);
    if (!fx_ext.empty()) {
      permute(fx_ext, order, t);
      permute(fy_ext, order, t);
    }
    permute(material, order, tmp16.data());
    permute(id, order, scratch32.data());
  }
}

}  // namespace runout::core
