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
// back, not swapped, so that v keeps its own capacity and the scratch its own.
template <class T>
void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
  if (tmp.size() < v.size()) tmp.resize(v.size());
  const std::int64_t n = static_cast<std::int64_t>(order.size());
  T* __restrict t = tmp.data();
  T* __restrict d = v.data();
#pragma omp parallel for schedule(static) if (n >= 4096)
  for (std::int64_t k = 0; k < n; ++k) t[k] = d[order[k]];
  std::copy(t, t + n, d);
}
}  // namespace

void Particles::reorder(const std::vector<std::uint32_t>& order) {
  std::vector<double> tmp;
  std::vector<std::uint32_t> tmp32;
  reorder(order, tmp, tmp32);
}

void Particles::reorder(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                        std::vector<std::uint32_t>& scratch32) {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &moment, &radius, &mass, &inv_mass,
                  &inv_inertia})
    permute(*v, order, scratch);
  if (!fx_ext.empty()) {
    permute(fx_ext, order, scratch);
    permute(fy_ext, order, scratch);
  }
  std::vector<std::uint16_t> tmp16;  // 2 bytes per particle
  permute(material, order, tmp16);
  permute(id, order, scratch32);
}

}  // namespace runout::core
