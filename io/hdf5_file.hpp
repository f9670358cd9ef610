#pragma once
// A thin layer over the HDF5 C API for the snapshot writer, reader and merger: owned handles,
// typed whole-dataset writes and reads, scalar attributes, and errors that name the file and
// the object instead of HDF5's error stack. Internal to io/ (no public header includes it).

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace ballast::io::h5 {

/// A problem with an HDF5 file; the message names the file and what is wrong.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An owned HDF5 identifier, closed with the matching H5?close on destruction.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      closer_ = o.closer_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  [[nodiscard]] hid_t id() const { return id_; }
  /// Closes now; returns false if HDF5 reported a failure (a write that did not reach the file).
  bool reset();

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  else if constexpr (std::is_same_v<T, std::uint32_t>) return H5T_NATIVE_UINT32;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
  else static_assert(sizeof(T) == 0, "no HDF5 type for this element type");
}

/// An open HDF5 file with the path it came from, for messages.
class File {
 public:
  /// Creates `path`, failing if it exists.
  static File create(const std::filesystem::path& path);
  /// Opens `path` read-only; a missing, truncated or non-HDF5 file is an Error naming it.
  static File open(const std::filesystem::path& path);

  [[nodiscard]] hid_t id() const { return handle_.id(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  /// Flushes and closes; throws if HDF5 could not complete the file.
  void close();

  /// Creates a group (and its parents).
  void create_group(const std::string& name) const;
  [[nodiscard]] bool exists(const std::string& name) const;

  /// Writes `data` as dataset `name` of shape {rows} (cols == 0) or {rows, cols}.
  template <class T>
  void write(const std::string& name, std::span<const T> data, std::size_t cols = 0) const {
    write_raw(name, native_type<T>(), data.data(), data.size(), cols);
  }
  /// Reads dataset `name`, checking it has `cols` columns (0 = one-dimensional) and, when
  /// `rows` >= 0, that many rows.
  template <class T>
  [[nodiscard]] std::vector<T> read(const std::string& name, std::size_t cols = 0, std::int64_t rows = -1) const {
    const std::size_t n = checked_rows(name, cols, rows);
    std::vector<T> out(n * (cols == 0 ? 1 : cols));
    read_raw(name, native_type<T>(), out.data(), out.size());
    return out;
  }
  /// Dimensions of dataset `name`.
  [[nodiscard]] std::vector<std::uint64_t> shape(const std::string& name) const;

  /// Writes a fixed-length string array (one-dimensional).
  void write_strings(const std::string& name, const std::vector<std::string>& values) const;
  [[nodiscard]] std::vector<std::string> read_strings(const std::string& name) const;

  void attribute(const std::string& name, std::int64_t value) const;
  void attribute(const std::string& name, double value) const;
  void attribute(const std::string& name, const std::string& value) const;
  [[nodiscard]] std::int64_t int_attribute(const std::string& name) const;
  [[nodiscard]] double double_attribute(const std::string& name) const;
  [[nodiscard]] std::string string_attribute(const std::string& name) const;

  /// An Error "PATH: what".
  [[nodiscard]] Error error(const std::string& what) const;

 private:
  File(Handle h, std::filesystem::path p) : handle_(std::move(h)), path_(std::move(p)) {}
  void write_raw(const std::string& name, hid_t type, const void* data, std::size_t count, std::size_t cols) const;
  void read_raw(const std::string& name, hid_t type, void* data, std::size_t count) const;
  std::size_t checked_rows(const std::string& name, std::size_t cols, std::int64_t rows) const;
  [[nodiscard]] Handle open_attribute(const std::string& name, H5T_class_t expected) const;

  Handle handle_;
  std::filesystem::path path_;
};

/// Turns off HDF5's printing of its error stack (our errors say what failed). Idempotent.
void quiet_errors();

}  // namespace ballast::io::h5
