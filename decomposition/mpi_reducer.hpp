#pragma once
// Reductions over the ranks of an MPI communicator.

#include "engine/core/comm.hpp"

#include <mpi.h>

namespace ballast::mpi {

/// Reducer over an MPI communicator. Sums use MPI_Allreduce, whose reduction order in Open MPI
/// depends only on the rank count and message size: reruns at a fixed rank count are
/// bit-identical (the tests check it), though the MPI standard itself does not promise it.
class MpiReducer final : public Reducer {
 public:
  explicit MpiReducer(MPI_Comm comm = MPI_COMM_WORLD);
  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int size() const override { return size_; }
  void sum(std::span<double> values) const override;
  void sum(std::span<std::int64_t> values) const override;
  void max(std::span<double> values) const override;
  void min(std::span<double> values) const override;
  [[nodiscard]] bool any(bool flag) const override;
  [[nodiscard]] std::vector<char> gather_to_root(std::span<const char> local) const override;
  void broadcast(std::vector<char>& bytes) const override;
  using Reducer::max;
  using Reducer::min;
  using Reducer::sum;
  [[nodiscard]] MPI_Comm comm() const { return comm_; }

 private:
  MPI_Comm comm_;
  int rank_ = 0;
  int size_ = 1;
};

/// Initialises MPI for the lifetime of the object (finalises on destruction).
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

}  // namespace ballast::mpi
