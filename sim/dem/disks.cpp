#include "sim/dem/disks.hpp"

#include <algorithm>
#include <numbers>

#include "sim/core/core.hpp"

namespace je::dem {

std::size_t Disks::add(double px, double py, double pr, double density, std::int32_t mat) {
  if (!(pr > 0)) throw DomainError("dem", "radius", "disk radius must be > 0");
  if (!(density > 0)) throw DomainError("dem", "density", "grain density must be > 0");
  const double m = density * std::numbers::pi * pr * pr;  // kg per metre of depth
  x.push_back(px);
  y.push_back(py);
  vx.push_back(0);
  vy.push_back(0);
  theta.push_back(0);
  omega.push_back(0);
  r.push_back(pr);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(2.0 / (m * pr * pr));  // disk: I = m R^2 / 2
  material.push_back(mat);
  fx_ext.push_back(0);
  fy_ext.push_back(0);
  tz_ext.push_back(0);
  return x.size() - 1;
}

void Disks::reserve(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &theta, &omega, &r, &inv_mass, &inv_inertia, &fx_ext, &fy_ext,
                  &tz_ext})
    v->reserve(n);
  material.reserve(n);
}

void Disks::clear() {
  for (auto* v : {&x, &y, &vx, &vy, &theta, &omega, &r, &inv_mass, &inv_inertia, &fx_ext, &fy_ext,
                  &tz_ext})
    v->clear();
  material.clear();
}

namespace {
template <class T>
void compact(std::vector<T>& v, const std::vector<bool>& drop) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!drop[i]) v[k++] = v[i];
  v.resize(k);
}
}  // namespace

void Disks::remove_if(const std::vector<bool>& drop) {
  ensure(drop.size() == size(), "Disks::remove_if: flag count != disk count");
  for (auto* v : {&x, &y, &vx, &vy, &theta, &omega, &r, &inv_mass, &inv_inertia, &fx_ext, &fy_ext,
                  &tz_ext})
    compact(*v, drop);
  compact(material, drop);
}

DiskView Disks::view() const {
  return DiskView{size(), x.data(), y.data(), vx.data(), vy.data(), omega.data(), r.data()};
}

DiskLoads Disks::loads() { return DiskLoads{size(), fx_ext.data(), fy_ext.data(), tz_ext.data()}; }

void Disks::clear_loads() {
  std::fill(fx_ext.begin(), fx_ext.end(), 0.0);
  std::fill(fy_ext.begin(), fy_ext.end(), 0.0);
  std::fill(tz_ext.begin(), tz_ext.end(), 0.0);
}

std::size_t Disks::bytes_allocated() const {
  std::size_t b = 0;
  for (const auto* v : {&x, &y, &vx, &vy, &theta, &omega, &r, &inv_mass, &inv_inertia, &fx_ext,
                        &fy_ext, &tz_ext})
    b += v->capacity() * sizeof(double);
  return b + material.capacity() * sizeof(std::int32_t);
}

}  // namespace je::dem
