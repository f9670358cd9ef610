#include "io/hdf5_file.hpp"

#include <algorithm>

namespace ballast::io::h5 {
namespace fs = std::filesystem;

bool Handle::reset() {
  bool ok = true;
  if (id_ != H5I_INVALID_HID && closer_ != nullptr) ok = closer_(id_) >= 0;
  id_ = H5I_INVALID_HID;
  return ok;
}

void quiet_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

File File::create(const fs::path& path) {
  quiet_errors();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) throw Error(path.string() + ": cannot create HDF5 file (exists already or directory not writable)");
  return File(Handle(id, H5Fclose), path);
}

File File::open(const fs::path& path) {
  quiet_errors();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(path.string() + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Error(path.string() + ": not an HDF5 file (corrupt or not a snapshot)");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw Error(path.string() + ": cannot open HDF5 file (truncated or corrupt)");
  return File(Handle(id, H5Fclose), path);
}

Error File::error(const std::string& what) const { return Error(path_.string() + ": " + what); }

void File::close() {
  if (handle_.id() == H5I_INVALID_HID) return;
  const bool flushed = H5Fflush(handle_.id(), H5F_SCOPE_LOCAL) >= 0;
  if (!handle_.reset() || !flushed) throw error("writing the HDF5 file failed (disk full?)");
}

void File::create_group(const std::string& name) const {
  if (exists(name)) return;
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id(), 1);
  Handle g(H5Gcreate2(id(), name.c_str(), lcpl.id(), H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (g.id() < 0) throw error("cannot create group " + name);
}

bool File::exists(const std::string& name) const {
  // Walk the path so a missing parent is "absent", not an HDF5 error.
  std::size_t pos = 0;
  while (pos < name.size()) {
    const std::size_t next = name.find('/', pos + 1);
    const std::string prefix = name.substr(0, next);
    if (!prefix.empty() && prefix != "/" && H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) break;
    pos = next;
  }
  return true;
}

void File::write_raw(const std::string& name, hid_t type, const void* data, std::size_t count,
                     std::size_t cols) const {
  const std::size_t rows = cols == 0 ? count : count / cols;
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  Handle space(H5Screate_simple(cols == 0 ? 1 : 2, dims, nullptr), H5Sclose);
  Handle set(H5Dcreate2(id(), name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (set.id() < 0) throw error("cannot create dataset " + name);
  if (count > 0 && H5Dwrite(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw error("cannot write dataset " + name + " (disk full?)");
}

std::vector<std::uint64_t> File::shape(const std::string& name) const {
  if (!exists(name)) throw error("dataset " + name + " is missing");
  Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (set.id() < 0) throw error("cannot open dataset " + name + " (corrupt?)");
  Handle space(H5Dget_space(set.id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0 || rank > 8) throw error("dataset " + name + " has an unreadable shape (corrupt?)");
  hsize_t dims[8] = {};
  H5Sget_simple_extent_dims(space.id(), dims, nullptr);
  return {dims, dims + rank};
}

std::size_t File::checked_rows(const std::string& name, std::size_t cols, std::int64_t rows) const {
  const auto s = shape(name);
  const std::size_t want_rank = cols == 0 ? 1 : 2;
  if (s.size() != want_rank || (cols != 0 && s[1] != cols))
    throw error("dataset " + name + " has shape of rank " + std::to_string(s.size()) + " (" +
                (s.size() > 1 ? std::to_string(s[1]) : std::string("1")) + " columns), expected " +
                std::to_string(want_rank == 1 ? 1 : cols) + " column(s)");
  if (rows >= 0 && s[0] != static_cast<std::uint64_t>(rows))
    throw error("dataset " + name + " has " + std::to_string(s[0]) + " rows, expected " + std::to_string(rows));
  return static_cast<std::size_t>(s[0]);
}

void File::read_raw(const std::string& name, hid_t type, void* data, std::size_t count) const {
  Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (set.id() < 0) throw error("cannot open dataset " + name + " (corrupt?)");
  if (count > 0 && H5Dread(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw error("cannot read dataset " + name + " (truncated or corrupt)");
}

void File::write_strings(const std::string& name, const std::vector<std::string>& values) const {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  std::vector<char> buf(values.size() * width, '\0');
  for (std::size_t k = 0; k < values.size(); ++k) std::copy(values[k].begin(), values[k].end(), buf.begin() + static_cast<std::ptrdiff_t>(k * width));
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id(), width);
  H5Tset_strpad(type.id(), H5T_STR_NULLPAD);
  const hsize_t dims[1] = {values.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  Handle set(H5Dcreate2(id(), name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (set.id() < 0) throw error("cannot create dataset " + name);
  if (!values.empty() && H5Dwrite(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    throw error("cannot write dataset " + name);
}

std::vector<std::string> File::read_strings(const std::string& name) const {
  const auto s = shape(name);
  if (s.size() != 1) throw error("dataset " + name + " is not a list of strings");
  Handle set(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  Handle type(H5Dget_type(set.id()), H5Tclose);
  if (H5Tget_class(type.id()) != H5T_STRING || H5Tis_variable_str(type.id()) > 0)
    throw error("dataset " + name + " is not a fixed-length string list");
  const std::size_t width = H5Tget_size(type.id());
  std::vector<char> buf(static_cast<std::size_t>(s[0]) * width);
  if (!buf.empty() && H5Dread(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    throw error("cannot read dataset " + name + " (truncated or corrupt)");
  std::vector<std::string> out(static_cast<std::size_t>(s[0]));
  for (std::size_t k = 0; k < out.size(); ++k) {
    const char* p = buf.data() + k * width;
    out[k].assign(p, std::find(p, p + width, '\0'));
  }
  return out;
}

namespace {

void write_attribute(const File& f, const std::string& name, hid_t type, const void* value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(f.id(), name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (a.id() < 0 || H5Awrite(a.id(), type, value) < 0) throw f.error("cannot write attribute " + name);
}

}  // namespace

void File::attribute(const std::string& name, std::int64_t value) const {
  write_attribute(*this, name, H5T_NATIVE_INT64, &value);
}

void File::attribute(const std::string& name, double value) const {
  write_attribute(*this, name, H5T_NATIVE_DOUBLE, &value);
}

void File::attribute(const std::string& name, const std::string& value) const {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id(), std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type.id(), H5T_STR_NULLPAD);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  write_attribute(*this, name, type.id(), padded.data());
}

Handle File::open_attribute(const std::string& name, H5T_class_t expected) const {
  if (H5Aexists(id(), name.c_str()) <= 0) throw error("attribute " + name + " is missing");
  Handle a(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  if (a.id() < 0) throw error("cannot open attribute " + name + " (corrupt?)");
  Handle type(H5Aget_type(a.id()), H5Tclose);
  if (H5Tget_class(type.id()) != expected) throw error("attribute " + name + " has the wrong type");
  return a;
}

std::int64_t File::int_attribute(const std::string& name) const {
  const Handle a = open_attribute(name, H5T_INTEGER);
  std::int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) throw error("cannot read attribute " + name);
  return v;
}

double File::double_attribute(const std::string& name) const {
  const Handle a = open_attribute(name, H5T_FLOAT);
  double v = 0.0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) throw error("cannot read attribute " + name);
  return v;
}

std::string File::string_attribute(const std::string& name) const {
  const Handle a = open_attribute(name, H5T_STRING);
  Handle type(H5Aget_type(a.id()), H5Tclose);
  if (H5Tis_variable_str(type.id()) > 0) throw error("attribute " + name + " is a variable-length string");
  std::string v(H5Tget_size(type.id()), '\0');
  if (H5Aread(a.id(), type.id(), v.data()) < 0) throw error("cannot read attribute " + name);
  v.resize(std::min(v.size(), v.find('\0')));
  return v;
}

}  // namespace ballast::io::h5
