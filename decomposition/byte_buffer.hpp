#pragma once
// A growable byte buffer for packing values into MPI messages. Clearing keeps the capacity, so
// steady-state communication does not allocate.

#include "engine/core/types.hpp"

#include <cstring>
#include <type_traits>
#include <vector>

namespace ballast::mpi {

/// Bytes written in order and read back in the same order.
class ByteBuffer {
 public:
  void clear() {
    data_.clear();
    read_ = 0;
  }
  /// Eigen vectors are not trivially copyable by the standard's rule: pack their components.
  void put(const Vec3& v) {
    put(v[0]);
    put(v[1]);
    put(v[2]);
  }
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = data_.size();
    data_.resize(at + sizeof(T));
    std::memcpy(data_.data() + at, &value, sizeof(T));
  }
  template <class T>
  T get() {
    if constexpr (std::is_same_v<T, Vec3>) {
      const double x = get<double>();
      const double y = get<double>();
      const double z = get<double>();
      return Vec3(x, y, z);
    } else {
      static_assert(std::is_trivially_copyable_v<T>);
      T value;
      std::memcpy(&value, data_.data() + read_, sizeof(T));
      read_ += sizeof(T);
      return value;
    }
  }
  [[nodiscard]] bool exhausted() const { return read_ >= data_.size(); }
  [[nodiscard]] std::size_t size() const { return data_.size(); }
  /// Sizes the buffer for an incoming message and rewinds reading.
  void resize(std::size_t n) {
    data_.resize(n);
    read_ = 0;
  }
  char* data() { return data_.data(); }
  [[nodiscard]] const char* data() const { return data_.data(); }

 private:
  std::vector<char> data_;
  std::size_t read_ = 0;
};

}  // namespace ballast::mpi
