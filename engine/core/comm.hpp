#pragma once
// The engine's view of its parallel environment: global reductions and the halo.
// The engine itself is serial; decomposition/ supplies an MPI implementation.

#include "engine/core/types.hpp"

#include <cstdint>
#include <span>
#include <vector>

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
  /// Sums in place over ranks; the same inputs at the same rank count give the same bits.
  virtual void sum(std::span<double> /*values*/) const {}
  virtual void sum(std::span<std::int64_t> /*values*/) const {}
  virtual void max(std::span<double> /*values*/) const {}
  virtual void min(std::span<double> /*values*/) const {}
  /// Logical OR of a flag over ranks.
  [[nodiscard]] virtual bool any(bool flag) const { return flag; }
  /// Concatenation of every rank's bytes in rank order, on rank 0 (empty elsewhere).
  [[nodiscard]] virtual std::vector<char> gather_to_root(std::span<const char> local) const {
    return {local.begin(), local.end()};
  }
  /// Rank 0's bytes on every rank.
  virtual void broadcast(std::vector<char>& /*bytes*/) const {}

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

/// What travels with an owned sphere besides its fields: the contact histories and bonds it owns
/// (a sphere pair's history and bond belong to the sphere with the lower ID; a wall contact's to
/// its sphere), and its share of the work, for load balancing.
struct OwnedState {
  ContactHistory& pair_history;
  ContactHistory& wall_history;
  BondStore& bonds;
  std::span<const double> work;  ///< per owned sphere (may be empty)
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
  virtual void exchange(Particles& p, const Domain& domain, double ghost_cutoff, OwnedState& owned) = 0;
  /// Refreshes position, velocity and angular velocity of the ghosts (every step).
  virtual void update_ghosts(Particles& p) = 0;
  /// Adds the force and torque accumulated on ghosts back to their owners, then zeroes them.
  virtual void reverse_forces(Particles& p) = 0;
  /// Adds the ghost entries of `values` (`width` doubles per sphere, indexed like the particle
  /// arrays) to their owners, as reverse_forces() does for forces, then zeroes them. Collective.
  virtual void reverse_sum(std::span<double> values, std::size_t width) = 0;
  /// The reductions that go with this halo's ranks.
  [[nodiscard]] virtual const Reducer& reducer() const = 0;
};

}  // namespace ballast
