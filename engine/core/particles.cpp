#include "engine/core/particles.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <type_traits>

namespace ballast {

std::span<const FieldInfo> Particles::fields() {
  constexpr std::uint8_t all_static = use_ghost_build | use_migrate | use_restart;
  static constexpr std::array<FieldInfo, 15> table{{
      {"id", 1, all_static},
      {"position", 3, use_ghost | use_migrate | use_restart},
      {"velocity", 3, use_ghost | use_migrate | use_restart},
      {"angular_velocity", 3, use_ghost | use_migrate | use_restart},
      {"force", 3, use_reverse | use_restart},
      {"torque", 3, use_reverse | use_restart},
      {"radius", 1, all_static},
      {"mass", 1, all_static},
      {"inertia", 1, all_static},
      {"inv_mass", 1, all_static},
      {"inv_inertia", 1, all_static},
      {"material", 1, all_static},
      {"body", 1, all_static},
      {"fixity", 1, all_static},
      {"group", 1, all_static},
  }};
  return table;
}

std::size_t Particles::add(ParticleId pid, const Vec3& pos, double r, double m, MaterialIndex mat,
                           BodyId b) {
  assert(n_ghost == 0);
  const std::size_t k = n_owned;
  resize(k + 1);
  n_owned = k + 1;
  id[k] = pid;
  x[k] = pos;
  v[k].setZero();
  w[k].setZero();
  f[k].setZero();
  t[k].setZero();
  radius[k] = r;
  mass[k] = m;
  inertia[k] = sphere_inertia(m, r);
  inv_mass[k] = 1.0 / m;
  inv_inertia[k] = 1.0 / inertia[k];
  material[k] = mat;
  body[k] = b;
  fixity[k] = fix_none;
  group[k] = 0;
  return k;
}

void Particles::resize(std::size_t n) {
  for_each_field([n](const FieldInfo&, auto& vec) { vec.resize(n); });
}

void Particles::reserve(std::size_t n) {
  for_each_field([n](const FieldInfo&, auto& vec) { vec.reserve(n); });
}

void Particles::drop_ghosts() {
  n_ghost = 0;
  resize(n_owned);
}

void Particles::copy_entry(std::size_t from, std::size_t to) {
  for_each_field([from, to](const FieldInfo&, auto& vec) { vec[to] = vec[from]; });
}

void Particles::permute_owned(std::span<const std::size_t> order, Particles& scratch) {
  assert(order.size() == n_owned);
  const std::size_t n = n_owned;
  // Visit the fields of both objects in lock step: scratch receives the permuted copy.
  auto permute = [&](auto& src, auto& dst) {
    dst.resize(n);
    for (std::size_t k = 0; k < n; ++k) dst[k] = src[order[k]];
    for (std::size_t k = 0; k < n; ++k) src[k] = dst[k];
  };
  permute(id, scratch.id);
  permute(x, scratch.x);
  permute(v, scratch.v);
  permute(w, scratch.w);
  permute(f, scratch.f);
  permute(t, scratch.t);
  permute(radius, scratch.radius);
  permute(mass, scratch.mass);
  permute(inertia, scratch.inertia);
  permute(inv_mass, scratch.inv_mass);
  permute(inv_inertia, scratch.inv_inertia);
  permute(material, scratch.material);
  permute(body, scratch.body);
  permute(fixity, scratch.fixity);
  permute(group, scratch.group);
}

void Particles::reset_inertial_masses() {
  for (std::size_t i = 0; i < size(); ++i) {
    inv_mass[i] = 1.0 / mass[i];
    inv_inertia[i] = 1.0 / inertia[i];
  }
}

void Particles::append_owned(Particles& part) {
  const std::size_t at = n_owned;
  resize(at + part.n_owned);
  n_owned = at + part.n_owned;
  for_each_field([&](const FieldInfo& info, auto& dst) {
    using V = std::decay_t<decltype(dst)>;
    part.for_each_field([&](const FieldInfo& pinfo, auto& src) {
      if constexpr (std::is_same_v<std::decay_t<decltype(src)>, V>) {
        if (pinfo.name == info.name)
          std::copy(src.begin(), src.begin() + static_cast<std::ptrdiff_t>(part.n_owned),
                    dst.begin() + static_cast<std::ptrdiff_t>(at));
      }
    });
  });
}

}  // namespace ballast
