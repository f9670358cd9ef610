#pragma once
// Domain decomposition over MPI ranks: ownership by coarse cells, migration of spheres with their
// contact histories and bonds, ghost images (periodic ones included), forward and reverse halo
// updates, and load balancing by the measured work per cell.
//
// Communication phases (Cabana's vocabulary):
//   exchange  (at neighbour rebuilds) migrate owned spheres, then build the ghost plan;
//   update    (every step)  owned -> ghost copies of position, velocity, angular velocity;
//   reverse   (every step)  ghost force and torque -> added to the owner, in rank order.

#include "decomposition/byte_buffer.hpp"
#include "decomposition/mpi_reducer.hpp"
#include "decomposition/partition.hpp"
#include "engine/core/id_map.hpp"
#include "engine/core/particles.hpp"

#include <mpi.h>

#include <array>
#include <cstdint>
#include <vector>

namespace ballast::mpi {

/// Settings of the decomposition.
struct DecompositionSettings {
  PartitionMethod method = PartitionMethod::bisection;
  double rebalance_threshold = 1.1;  ///< repartition when max/mean rank work exceeds this
  int rebalance_every = 10;          ///< check the balance every this many exchanges (0 = never)
  std::array<bool, 3> cut_axes = {true, true, true};  ///< axes bisection may cut (x, y, z)
  /// Partition cells per ghost cutoff: cells are cutoff / this wide and ghosts come from this
  /// many cells around, so the balance can be struck in finer slabs and the ghost layer is
  /// thinner than whole cutoff-wide cells (1 is the classic 27-cell stencil).
  int cells_per_cutoff = 2;
};

/// Communication counters for the performance summary and the weak-scaling check.
struct HaloStats {
  std::int64_t exchanges = 0;
  std::int64_t repartitions = 0;
  std::int64_t migrated = 0;        ///< spheres received by migration
  std::int64_t ghost_bytes = 0;     ///< bytes sent by update + reverse, cumulative
  std::int64_t exchange_bytes = 0;  ///< bytes sent by exchanges, cumulative
  double imbalance = 1.0;           ///< last measured max/mean work
};

/// The MPI halo. Correct at any rank count, including 1 (then it only makes periodic images).
class MpiHalo final : public Halo {
 public:
  explicit MpiHalo(MPI_Comm comm = MPI_COMM_WORLD, DecompositionSettings settings = {});

  void exchange(Particles& p, const Domain& domain, double ghost_cutoff, OwnedState& owned) override;
  void update_ghosts(Particles& p) override;
  void reverse_forces(Particles& p) override;
  void reverse_sum(std::span<double> values, std::size_t width) override;
  [[nodiscard]] const Reducer& reducer() const override { return reducer_; }

  [[nodiscard]] const HaloStats& stats() const { return stats_; }
  [[nodiscard]] const CellPartition& partition() const { return partition_; }
  /// Forces a balance check (and repartition if needed) at the next exchange.
  void request_rebalance() { rebalance_due_ = true; }

 private:
  struct Ghost {
    std::uint32_t source;  ///< owned index on the sending rank
    Vec3 shift;            ///< periodic image shift
  };
  /// Ghosts this rank sends to one rank (rank == self for periodic self-images).
  struct SendPlan {
    int rank;
    std::vector<Ghost> ghosts;
  };
  /// A rank (with the periodic shift of the images it gets) that must see the spheres of a cell.
  struct GhostTarget {
    int rank;
    Vec3 shift;
  };
  /// Ghosts this rank holds from one rank: entries [first, first + count).
  struct RecvPlan {
    int rank;
    std::size_t first;
    std::size_t count;
  };

  void setup_partition(const Particles& p, const Domain& domain, double cutoff, std::span<const double> work,
                       bool first);
  void keep_own(Particles& p, OwnedState& owned);
  void migrate(Particles& p, OwnedState& owned);
  void build_ghosts(Particles& p, const Domain& domain);
  /// The ghost targets of the cell at (clamped or wrapped) coordinates c, appended to
  /// cell_targets_: every other rank, or periodic image, owning a cell within the stencil.
  void find_cell_targets(const std::array<int, 3>& c, const Domain& domain);
  /// Sends send_[r] to every rank r and receives recv_[r]: counts by all-to-all, then
  /// point-to-point messages for the non-empty ones. Returns bytes sent.
  std::int64_t all_to_all(int tag);
  /// Sends send_[r] / receives into recv_[r] for ranks whose sizes are already known.
  std::int64_t neighbour_exchange(const std::vector<int>& to, const std::vector<int>& from, int tag);
  std::vector<double> cell_work(const Particles& p, std::span<const double> work) const;

  MpiReducer reducer_;
  MPI_Comm comm_;
  int rank_ = 0;
  int size_ = 1;
  DecompositionSettings settings_;
  CellPartition partition_;
  double grid_cutoff_ = 0.0;
  // Ghost targets per cell, found once per exchange for the cells that hold owned spheres:
  // cell_slot_[cell] indexes cell_target_range_ (-1: not yet found).
  std::vector<std::int32_t> cell_slot_;
  std::vector<std::uint32_t> cell_target_range_;
  std::vector<GhostTarget> cell_targets_;
  std::vector<std::size_t> touched_cells_;
  Domain grid_domain_;
  bool distributed_ = false;
  bool rebalance_due_ = false;
  HaloStats stats_;

  std::vector<SendPlan> sends_;  ///< by rank, ascending
  std::vector<RecvPlan> recvs_;  ///< by rank, ascending
  std::vector<int> send_ranks_, recv_ranks_;  ///< remote ranks of the plans
  std::vector<ByteBuffer> send_, recv_;       ///< one per rank
  std::vector<MPI_Request> requests_;
  // Scratch of exchange(), kept so rebuilds stop allocating once grown.
  std::vector<int> dest_of_, to_, from_;
  std::vector<std::int64_t> counts_, out_sizes_, in_sizes_;
  std::vector<std::uint8_t> stays_, keep_;
  IdMap leaving_;
  std::vector<std::vector<Ghost>> by_rank_;
};

}  // namespace ballast::mpi
