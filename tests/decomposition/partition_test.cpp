#include "decomposition/partition.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace ballast::mpi {
namespace {

Domain box(bool periodic) {
  Domain d;
  d.lo = Vec3(0, 0, 0);
  d.hi = Vec3(4, 2, 2);
  d.periodic = {periodic, false, false};
  return d;
}

TEST(CellPartition, BisectionBalancesUniformWork) {
  CellPartition p;
  p.set_grid(box(false), 0.25, 4);
  EXPECT_EQ(p.dims(), (std::array<int, 3>{16, 8, 8}));
  const std::vector<double> w(p.cell_count(), 1.0);
  p.assign(w, PartitionMethod::bisection);
  EXPECT_NEAR(p.imbalance(w), 1.0, 1e-12);
  const auto per_rank = p.rank_work(w);
  for (double r : per_rank) EXPECT_DOUBLE_EQ(r, static_cast<double>(p.cell_count()) / 4.0);
}

TEST(CellPartition, BisectionFollowsWorkPiledAtTheBottom) {
  CellPartition p;
  p.set_grid(box(false), 0.25, 2);
  // All the work in the lowest two layers of cells (a settled packing): the cut must not be
  // the geometric middle of the box.
  std::vector<double> w(p.cell_count(), 0.0);
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < p.dims()[1]; ++y)
      for (int x = 0; x < p.dims()[0]; ++x) w[p.index(x, y, z)] = 1.0;
  p.assign(w, PartitionMethod::bisection);
  EXPECT_NEAR(p.imbalance(w), 1.0, 1e-12);
}

TEST(CellPartition, BisectionCutsAShallowPileAcrossItsWidth) {
  // A domain tallest in z (2 x 2 x 4 m) with a pile in its lowest three cell layers, denser at
  // the bottom (work 5 / 2 / 1 per cell): no cut between whole layers comes within 12 % of half
  // the work, while a cut across x halves it exactly. The chamber scenarios are of this shape.
  Domain d;
  d.lo = Vec3(0, 0, 0);
  d.hi = Vec3(2, 2, 4);
  CellPartition p;
  p.set_grid(d, 0.25, 2);
  ASSERT_EQ(p.dims(), (std::array<int, 3>{8, 8, 16}));
  std::vector<double> w(p.cell_count(), 0.0);
  const double layer_work[3] = {5.0, 2.0, 1.0};
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) w[p.index(x, y, z)] = layer_work[z];
  p.assign(w, PartitionMethod::bisection);
  EXPECT_NEAR(p.imbalance(w), 1.0, 1e-12);
  EXPECT_NE(p.owner(p.index(0, 0, 0)), p.owner(p.index(7, 0, 0)));
  EXPECT_EQ(p.owner(p.index(0, 0, 0)), p.owner(p.index(0, 0, 15)));
}

TEST(CellPartition, BisectionCutsOnlyTheAllowedAxes) {
  // Uniform work in a box longest in x: free, the cut is across x; pinned to z, it is across z
  // and still balanced (LAMMPS' `processors 1 1 *`).
  CellPartition p;
  p.set_grid(box(false), 0.25, 2);
  const std::vector<double> w(p.cell_count(), 1.0);
  p.assign(w, PartitionMethod::bisection);
  EXPECT_NE(p.owner(p.index(0, 0, 0)), p.owner(p.index(15, 0, 0)));
  p.assign(w, PartitionMethod::bisection, {false, false, true});
  EXPECT_NEAR(p.imbalance(w), 1.0, 1e-12);
  EXPECT_EQ(p.owner(p.index(0, 0, 0)), p.owner(p.index(15, 7, 0)));
  EXPECT_NE(p.owner(p.index(0, 0, 0)), p.owner(p.index(0, 0, 7)));
  EXPECT_THROW(p.assign(w, PartitionMethod::bisection, {false, false, false}), std::invalid_argument);
}

TEST(CellPartition, MetisBalancesAndCoversEveryCell) {
  CellPartition p;
  p.set_grid(box(true), 0.25, 3);
  std::vector<double> w(p.cell_count(), 0.0);
  for (std::size_t c = 0; c < w.size(); ++c) w[c] = 1.0 + static_cast<double>(c % 7);
  p.assign(w, PartitionMethod::metis);
  EXPECT_LT(p.imbalance(w), 1.1);
  std::vector<int> cells(3, 0);
  for (std::size_t c = 0; c < p.cell_count(); ++c) {
    ASSERT_GE(p.owner(c), 0);
    ASSERT_LT(p.owner(c), 3);
    ++cells[static_cast<std::size_t>(p.owner(c))];
  }
  for (int n : cells) EXPECT_GT(n, 0);
}

TEST(CellPartition, PositionsWrapOnPeriodicAxesAndClampOnOthers) {
  CellPartition p;
  p.set_grid(box(true), 0.5, 1);
  EXPECT_EQ(p.cell_of(Vec3(-0.25, 0.1, 0.1)), p.cell_of(Vec3(3.75, 0.1, 0.1)));
  EXPECT_EQ(p.cell_of(Vec3(1.0, -5.0, 0.1)), p.cell_of(Vec3(1.0, 0.1, 0.1)));
  EXPECT_EQ(p.cell_of(Vec3(1.0, 0.1, 9.0)), p.cell_of(Vec3(1.0, 0.1, 1.9)));
}

}  // namespace
}  // namespace ballast::mpi
