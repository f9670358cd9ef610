#include "engine/system/serial_halo.hpp"

namespace ballast {

void SerialHalo::exchange(Particles& p, const Domain& domain, double ghost_cutoff, OwnedState& /*owned*/) {
  p.drop_ghosts();
  source_.clear();
  shift_.clear();
  if (!domain.any_periodic()) return;

  const Vec3 len = domain.length();
  const std::size_t n = p.n_owned;
  for (std::size_t i = 0; i < n; ++i) domain.wrap(p.x[i]);

  // Images across each periodic face, then edges and corners: the shift along each axis is
  // -1, 0 or +1 box lengths, chosen for spheres within the ghost cutoff of that face.
  for (std::size_t i = 0; i < n; ++i) {
    int options[3][2];
    int count[3];
    for (int k = 0; k < 3; ++k) {
      count[k] = 1;
      options[k][0] = 0;
      if (!domain.periodic[k]) continue;
      if (p.x[i][k] < domain.lo[k] + ghost_cutoff) options[k][count[k]++] = +1;
      else if (p.x[i][k] >= domain.hi[k] - ghost_cutoff) options[k][count[k]++] = -1;
    }
    for (int a = 0; a < count[0]; ++a) {
      for (int b = 0; b < count[1]; ++b) {
        for (int c = 0; c < count[2]; ++c) {
          if (a == 0 && b == 0 && c == 0) continue;
          const Vec3 s(options[0][a] * len[0], options[1][b] * len[1], options[2][c] * len[2]);
          source_.push_back(i);
          shift_.push_back(s);
        }
      }
    }
  }
  const std::size_t ng = source_.size();
  p.resize(n + ng);
  p.n_ghost = ng;
  for (std::size_t g = 0; g < ng; ++g) {
    p.copy_entry(source_[g], n + g);
    p.x[n + g] += shift_[g];
  }
}

void SerialHalo::update_ghosts(Particles& p) {
  const std::size_t n = p.n_owned;
  for (std::size_t g = 0; g < source_.size(); ++g) {
    const std::size_t s = source_[g];
    p.x[n + g] = p.x[s] + shift_[g];
    p.v[n + g] = p.v[s];
    p.w[n + g] = p.w[s];
  }
}

void SerialHalo::reverse_forces(Particles& p) {
  const std::size_t n = p.n_owned;
  for (std::size_t g = 0; g < source_.size(); ++g) {
    const std::size_t s = source_[g];
    p.f[s] += p.f[n + g];
    p.t[s] += p.t[n + g];
    p.f[n + g].setZero();
    p.t[n + g].setZero();
  }
}

void SerialHalo::reverse_sum(std::span<double> values, std::size_t width) {
  const std::size_t n = values.size() / width - source_.size();
  for (std::size_t g = 0; g < source_.size(); ++g) {
    for (std::size_t c = 0; c < width; ++c) {
      values[source_[g] * width + c] += values[(n + g) * width + c];
      values[(n + g) * width + c] = 0.0;
    }
  }
}

}  // namespace ballast
