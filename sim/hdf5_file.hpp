#pragma once
// Thin RAII layer over the HDF5 C API for the engine's own files (checkpoints, result.h5),
// and the atomic write rule: write a temporary in the same directory, fsync, rename.

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace jamflow::sim::h5 {

/// An owned HDF5 handle (file or group), closed on destruction.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();
  hid_t id() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

Handle create_file(const std::filesystem::path& p);
Handle open_file(const std::filesystem::path& p);  ///< read-only; throws std::runtime_error
Handle create_group(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name);
bool has_link(hid_t loc, const std::string& name);

void write(hid_t loc, const std::string& name, std::span<const double> v);
void write(hid_t loc, const std::string& name, std::span<const std::int32_t> v);
void write(hid_t loc, const std::string& name, std::span<const std::uint8_t> v);
std::vector<double> read_doubles(hid_t loc, const std::string& name);
std::vector<std::int32_t> read_ints(hid_t loc, const std::string& name);
std::vector<std::uint8_t> read_bytes(hid_t loc, const std::string& name);

void attr(hid_t loc, const std::string& name, double v);
void attr(hid_t loc, const std::string& name, long long v);
void attr(hid_t loc, const std::string& name, const std::string& v);
double attr_double(hid_t loc, const std::string& name);
bool has_attr(hid_t loc, const std::string& name);
long long attr_int(hid_t loc, const std::string& name);
std::string attr_string(hid_t loc, const std::string& name);

/// Writes `target` atomically: fill() writes a temporary file in the same directory, which is
/// fsynced and renamed over the target. A kill leaves the old or the new file, never half.
void write_atomically(const std::filesystem::path& target, const std::function<void(hid_t file)>& fill);

/// Silences HDF5's automatic error stack printing (errors become exceptions here).
void quiet();

}  // namespace jamflow::sim::h5
