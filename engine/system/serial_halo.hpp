#pragma once
// The halo of a single rank: wraps periodic positions and makes periodic images as ghosts.

#include "engine/core/comm.hpp"
#include "engine/core/domain.hpp"
#include "engine/core/particles.hpp"

#include <vector>

namespace ballast {

/// Single-rank halo. Ghost g is owned sphere source_[g] shifted by shift_[g].
class SerialHalo final : public Halo {
 public:
  void exchange(Particles& p, const Domain& domain, double ghost_cutoff, OwnedState& owned) override;
  void update_ghosts(Particles& p) override;
  void reverse_forces(Particles& p) override;
  void reverse_sum(std::span<double> values, std::size_t width) override;
  [[nodiscard]] const Reducer& reducer() const override { return reducer_; }

 private:
  Reducer reducer_;
  std::vector<std::size_t> source_;
  std::vector<Vec3> shift_;
};

}  // namespace ballast
