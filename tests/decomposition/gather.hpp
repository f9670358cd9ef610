#pragma once
// Gathers per-sphere data from every rank to every rank, sorted by ID, so a test can compare a
// decomposed run with a reference sphere by sphere whatever the rank count.

#include "engine/core/particles.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

namespace ballast::testing {

/// Concatenation of every rank's `local` in rank order, on every rank.
template <class T>
std::vector<T> allgather(std::span<const T> local, MPI_Comm comm) {
  static_assert(std::is_trivially_copyable_v<T>);
  int size = 1;
  MPI_Comm_size(comm, &size);
  const int my_bytes = static_cast<int>(local.size() * sizeof(T));
  std::vector<int> bytes(static_cast<std::size_t>(size), 0);
  MPI_Allgather(&my_bytes, 1, MPI_INT, bytes.data(), 1, MPI_INT, comm);
  std::vector<int> offsets(bytes.size(), 0);
  int total = 0;
  for (std::size_t r = 0; r < bytes.size(); ++r) {
    offsets[r] = total;
    total += bytes[r];
  }
  std::vector<T> all(static_cast<std::size_t>(total) / sizeof(T));
  // MPI wants a non-const send pointer in older bindings; the data is only read.
  MPI_Allgatherv(const_cast<T*>(local.data()), my_bytes, MPI_BYTE, all.data(), bytes.data(), offsets.data(),
                 MPI_BYTE, comm);
  return all;
}

/// What a test compares per sphere (plain doubles: Eigen types are not trivially copyable).
struct SphereSample {
  ParticleId id = 0;
  double x[3] = {0.0, 0.0, 0.0};
  double v[3] = {0.0, 0.0, 0.0};
  std::int32_t rank = 0;  ///< the rank that owns it
};

/// Every owned sphere of every rank, sorted by ID (duplicates kept, so a test can detect them).
inline std::vector<SphereSample> gather_owned(const Particles& p, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::vector<SphereSample> local(p.n_owned);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    SphereSample& s = local[i];
    s.id = p.id[i];
    for (int k = 0; k < 3; ++k) {
      s.x[k] = p.x[i][k];
      s.v[k] = p.v[i][k];
    }
    s.rank = rank;
  }
  std::vector<SphereSample> all = allgather(std::span<const SphereSample>(local), comm);
  std::stable_sort(all.begin(), all.end(), [](const SphereSample& a, const SphereSample& b) { return a.id < b.id; });
  return all;
}

/// Largest |a.x - b.x| component over spheres matched by position in two ID-sorted lists of equal
/// length (the caller checks that the IDs match).
inline double max_position_difference(const std::vector<SphereSample>& a, const std::vector<SphereSample>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a[i].x[k] - b[i].x[k]));
  return worst;
}

}  // namespace ballast::testing
