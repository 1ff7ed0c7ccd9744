#pragma once
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace hopper {

/// Owns one HDF5 identifier and closes it with H5Oclose/H5Fclose/... as fits its type.
class H5Handle {
public:
    H5Handle() = default;
    explicit H5Handle(hid_t id, const char* what = "HDF5 call");
    H5Handle(const H5Handle&) = delete;
    H5Handle& operator=(const H5Handle&) = delete;
    H5Handle(H5Handle&& o) noexcept : m_id(o.m_id) { o.m_id = -1; }
    H5Handle& operator=(H5Handle&& o) noexcept;
    ~H5Handle();
    hid_t get() const { return m_id; }
    operator hid_t() const { return m_id; }

private:
    hid_t m_id = -1;
};

/// Throws RunError naming `what` when an HDF5 call returned a negative status.
void h5_check(herr_t status, const std::string& what);

H5Handle h5_create_file(const std::string& path);
H5Handle h5_open_file(const std::string& path, bool writable);
H5Handle h5_open_or_create_group(hid_t parent, const std::string& name);
bool h5_exists(hid_t parent, const std::string& name);

void h5_write_string_attribute(hid_t obj, const std::string& name, const std::string& value);
std::string h5_read_string_attribute(hid_t obj, const std::string& name);
bool h5_has_attribute(hid_t obj, const std::string& name);
void h5_write_attribute(hid_t obj, const std::string& name, int64_t value);
void h5_write_attribute(hid_t obj, const std::string& name, double value);
int64_t h5_read_int_attribute(hid_t obj, const std::string& name);
double h5_read_double_attribute(hid_t obj, const std::string& name);

/// Contiguous datasets of rows x cols (cols = 1 for a vector).
void h5_write(hid_t parent, const std::string& name, const std::vector<double>& v);
void h5_write(hid_t parent, const std::string& name, const std::vector<int64_t>& v);
void h5_write(hid_t parent, const std::string& name, const std::vector<uint8_t>& v);
void h5_write(hid_t parent, const std::string& name, const std::vector<Vec3>& v);
std::vector<double> h5_read_doubles(hid_t parent, const std::string& name);
std::vector<int64_t> h5_read_ints(hid_t parent, const std::string& name);
std::vector<uint8_t> h5_read_bytes(hid_t parent, const std::string& name);
/// Raw bytes as a compressed dataset (deflate with byte shuffle over 8-, 4- or 1-byte words,
/// whichever divides the size), read back by h5_read_raw_bytes: for large binary images.
void h5_write_compressed_bytes(hid_t parent, const std::string& name, const std::vector<uint8_t>& v);
std::vector<uint8_t> h5_read_raw_bytes(hid_t parent, const std::string& name);
std::vector<Vec3> h5_read_vec3(hid_t parent, const std::string& name);

}  // namespace hopper
