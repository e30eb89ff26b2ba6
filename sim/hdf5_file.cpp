#include "sim/hdf5_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <stdexcept>

#include <fmt/format.h>

namespace jamflow::sim::h5 {
namespace {

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what);
}
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what);
  return id;
}

template <class T>
void write_vector(hid_t loc, const std::string& name, std::span<const T> v, hid_t type) {
  const hsize_t n = v.size();
  Handle space(checked(H5Screate_simple(1, &n, nullptr), "dataspace " + name), H5Sclose);
  Handle set(checked(H5Dcreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     "create dataset " + name),
             H5Dclose);
  if (n > 0) check(H5Dwrite(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "write " + name);
}

template <class T>
std::vector<T> read_vector(hid_t loc, const std::string& name, hid_t type) {
  Handle set(checked(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
  Handle space(checked(H5Dget_space(set.id()), "dataspace " + name), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.id());
  if (n < 0) throw std::runtime_error("HDF5: size of " + name);
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0) check(H5Dread(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  return v;
}

template <class T>
void write_attr(hid_t loc, const std::string& name, const T& v, hid_t type) {
  Handle space(checked(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle a(checked(H5Acreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT), "attribute " + name),
           H5Aclose);
  check(H5Awrite(a.id(), type, &v), "write attribute " + name);
}

template <class T>
T read_attr(hid_t loc, const std::string& name, hid_t type) {
  Handle a(checked(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
  T v{};
  check(H5Aread(a.id(), type, &v), "read attribute " + name);
  return v;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && close_) close_(id_);
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}
Handle::~Handle() {
  if (id_ >= 0 && close_) close_(id_);
}

void quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle create_file(const std::filesystem::path& p) {
  return {checked(H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create " + p.string()), H5Fclose};
}
Handle open_file(const std::filesystem::path& p) {
  quiet();
  return {checked(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open " + p.string()), H5Fclose};
}
Handle create_group(hid_t loc, const std::string& name) {
  return {checked(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group " + name), H5Gclose};
}
Handle open_group(hid_t loc, const std::string& name) {
  return {checked(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "open group " + name), H5Gclose};
}
bool has_link(hid_t loc, const std::string& name) { return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0; }

void write(hid_t loc, const std::string& name, std::span<const double> v) {
  write_vector(loc, name, v, H5T_NATIVE_DOUBLE);
}
void write(hid_t loc, const std::string& name, std::span<const std::int32_t> v) {
  write_vector(loc, name, v, H5T_NATIVE_INT32);
}
void write(hid_t loc, const std::string& name, std::span<const std::uint8_t> v) {
  write_vector(loc, name, v, H5T_NATIVE_UINT8);
}
std::vector<double> read_doubles(hid_t loc, const std::string& name) {
  return read_vector<double>(loc, name, H5T_NATIVE_DOUBLE);
}
std::vector<std::int32_t> read_ints(hid_t loc, const std::string& name) {
  return read_vector<std::int32_t>(loc, name, H5T_NATIVE_INT32);
}
std::vector<std::uint8_t> read_bytes(hid_t loc, const std::string& name) {
  return read_vector<std::uint8_t>(loc, name, H5T_NATIVE_UINT8);
}

void attr(hid_t loc, const std::string& name, double v) { write_attr(loc, name, v, H5T_NATIVE_DOUBLE); }
void attr(hid_t loc, const std::string& name, long long v) { write_attr(loc, name, v, H5T_NATIVE_LLONG); }
void attr(hid_t loc, const std::string& name, const std::string& v) {
  Handle type(checked(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(H5Tset_size(type.id(), v.empty() ? 1 : v.size()), "string size");
  Handle space(checked(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  Handle a(checked(H5Acreate2(loc, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                   "attribute " + name),
           H5Aclose);
  const std::string data = v.empty() ? std::string(1, '\0') : v;
  check(H5Awrite(a.id(), type.id(), data.data()), "write attribute " + name);
}
double attr_double(hid_t loc, const std::string& name) { return read_attr<double>(loc, name, H5T_NATIVE_DOUBLE); }
bool has_attr(hid_t loc, const std::string& name) { return checked(H5Aexists(loc, name.c_str()), "attribute " + name) > 0; }
long long attr_int(hid_t loc, const std::string& name) { return read_attr<long long>(loc, name, H5T_NATIVE_LLONG); }
std::string attr_string(hid_t loc, const std::string& name) {
  Handle a(checked(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
  Handle type(checked(H5Aget_type(a.id()), "attribute type"), H5Tclose);
  const std::size_t n = H5Tget_size(type.id());
  std::string s(n, '\0');
  Handle mem(checked(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(H5Tset_size(mem.id(), n), "string size");
  check(H5Aread(a.id(), mem.id(), s.data()), "read attribute " + name);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

void write_atomically(const std::filesystem::path& target, const std::function<void(hid_t file)>& fill) {
  quiet();
  const std::filesystem::path tmp =
      target.parent_path() / fmt::format(".{}.tmp.{}", target.filename().string(), static_cast<long>(getpid()));
  try {
    {
      Handle f = create_file(tmp);
      fill(f.id());
      check(H5Fflush(f.id(), H5F_SCOPE_GLOBAL), "flush " + tmp.string());
    }
    const int fd = ::open(tmp.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
      if (fd >= 0) ::close(fd);
      throw std::runtime_error("fsync " + tmp.string());
    }
    ::close(fd);
    std::filesystem::rename(tmp, target);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

}  // namespace jamflow::sim::h5
