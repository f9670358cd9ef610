#pragma once
// Assertions reduced over ranks: the check fails on every rank if it fails on any, so a failure
// on a non-printing rank still fails the test where it is reported.

#include <gtest/gtest.h>
#include <mpi.h>

namespace ballast::testing {

/// This process's rank in MPI_COMM_WORLD.
inline int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

/// The number of ranks in MPI_COMM_WORLD.
inline int world_size() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

/// True on every rank iff `ok` holds on every rank.
inline bool all_ranks(bool ok) {
  int v = ok ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return v != 0;
}

}  // namespace ballast::testing

/// EXPECT_TRUE over all ranks.
#define EXPECT_ALL_RANKS(cond) EXPECT_TRUE(::ballast::testing::all_ranks(static_cast<bool>(cond))) << #cond
/// ASSERT_TRUE over all ranks (every rank returns together, so no rank is left in a collective).
#define ASSERT_ALL_RANKS(cond) ASSERT_TRUE(::ballast::testing::all_ranks(static_cast<bool>(cond))) << #cond
