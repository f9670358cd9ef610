#pragma once
// The engine's view of its parallel environment: global reductions and the halo.
// The engine itself is serial; decomposition/ supplies an MPI implementation.

#include "engine/core/types.hpp"

#include <cstdint>
#include <span>

namespace ballast {

class Particles;
struct Domain;
class ContactHistory;
class BondStore;

/// Reductions over all ranks. The serial implementation returns its input.
class Reducer {
 public:
  virtual ~Reducer() = default;
  [[nodiscard]] virtual int rank() const { return 0; }
  [[nodiscard]] virtual int size() const { return 1; }
  /// Sums in place over ranks, in rank order so the result is reproducible.
  virtual void sum(std::span<double> /*values*/) const {}
  virtual void sum(std::span<std::int64_t> /*values*/) const {}
  virtual void max(std::span<double> /*values*/) const {}
  virtual void min(std::span<double> /*values*/) const {}
  /// Logical OR of a flag over ranks.
  [[nodiscard]] virtual bool any(bool flag) const { return flag; }

  [[nodiscard]] double sum(double value) const {
    sum(std::span<double>(&value, 1));
    return value;
  }
  [[nodiscard]] std::int64_t sum(std::int64_t value) const {
    sum(std::span<std::int64_t>(&value, 1));
    return value;
  }
  [[nodiscard]] double max(double value) const {
    max(std::span<double>(&value, 1));
    return value;
  }
  [[nodiscard]] double min(double value) const {
    min(std::span<double>(&value, 1));
    return value;
  }
};

/// Moves spheres between ranks and maintains ghost images (the halo).
///
/// Pre-condition of `exchange`: owned spheres hold current state, ghosts are stale.
/// Post-condition: every rank owns the spheres inside its subdomain (periodic positions wrapped),
/// contact history and bonds have moved with them, and ghosts exist for every sphere within
/// `ghost_cutoff` of the subdomain, including periodic images, with their static fields.
class Halo {
 public:
  virtual ~Halo() = default;
  /// Migrates owned spheres, then rebuilds ghost images (called at neighbour rebuilds).
  virtual void exchange(Particles& p, const Domain& domain, double ghost_cutoff,
                        ContactHistory& history, BondStore& bonds) = 0;
  /// Refreshes position, velocity and angular velocity of the ghosts (every step).
  virtual void update_ghosts(Particles& p) = 0;
  /// Adds the force and torque accumulated on ghosts back to their owners, then zeroes them.
  virtual void reverse_forces(Particles& p) = 0;
  /// The reductions that go with this halo's ranks.
  [[nodiscard]] virtual const Reducer& reducer() const = 0;
};

}  // namespace ballast
