#include "io/hdf5_handle.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace hopper {

H5Handle::H5Handle(hid_t id, const char* what) : m_id(id) {
    if (id < 0) throw RunError(std::string("HDF5 failed: ") + what);
}

H5Handle& H5Handle::operator=(H5Handle&& o) noexcept {
    if (this != &o) {
        this->~H5Handle();
        m_id = o.m_id;
        o.m_id = -1;
    }
    return *this;
}

H5Handle::~H5Handle() {
    if (m_id < 0) return;
    switch (H5Iget_type(m_id)) {
        case H5I_FILE: H5Fclose(m_id); break;
        case H5I_GROUP: H5Gclose(m_id); break;
        case H5I_DATASET: H5Dclose(m_id); break;
        case H5I_DATASPACE: H5Sclose(m_id); break;
        case H5I_DATATYPE: H5Tclose(m_id); break;
        case H5I_ATTR: H5Aclose(m_id); break;
        case H5I_GENPROP_LST: H5Pclose(m_id); break;
        default: break;
    }
    m_id = -1;
}

void h5_check(herr_t status, const std::string& what) {
    if (status < 0) throw RunError("HDF5 failed: " + what);
}

H5Handle h5_create_file(const std::string& path) {
    return H5Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                    ("cannot create " + path).c_str());
}

H5Handle h5_open_file(const std::string& path, bool writable) {
    return H5Handle(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT),
                    ("cannot open " + path).c_str());
}

bool h5_exists(hid_t parent, const std::string& name) {
    return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0;
}

H5Handle h5_open_or_create_group(hid_t parent, const std::string& name) {
    if (h5_exists(parent, name)) return H5Handle(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), name.c_str());
    return H5Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    name.c_str());
}

void h5_write_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
    if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
    // variable-length UTF-8, so h5py reads it as str
    H5Handle type(H5Tcopy(H5T_C_S1));
    h5_check(H5Tset_size(type, H5T_VARIABLE), name);
    h5_check(H5Tset_cset(type, H5T_CSET_UTF8), name);
    H5Handle space(H5Screate(H5S_SCALAR));
    H5Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), name.c_str());
    const char* text = value.c_str();
    h5_check(H5Awrite(attr, type, &text), name);
}

std::string h5_read_string_attribute(hid_t obj, const std::string& name) {
    H5Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), name.c_str());
    H5Handle type(H5Aget_type(attr));
    if (H5Tis_variable_str(type) <= 0) throw RunError("attribute " + name + " is not a string");
    char* text = nullptr;
    h5_check(H5Aread(attr, type, &text), name);
    std::string out = text ? text : "";
    H5free_memory(text);
    return out;
}

bool h5_has_attribute(hid_t obj, const std::string& name) {
    const htri_t exists = H5Aexists(obj, name.c_str());
    h5_check(exists < 0 ? -1 : 0, name);
    return exists > 0;
}

namespace {
template <class T>
void write_scalar_attribute(hid_t obj, const std::string& name, hid_t type, T value) {
    if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
    H5Handle space(H5Screate(H5S_SCALAR));
    H5Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), name.c_str());
    h5_check(H5Awrite(attr, type, &value), name);
}
template <class T>
T read_scalar_attribute(hid_t obj, const std::string& name, hid_t type) {
    H5Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT), name.c_str());
    T value{};
    h5_check(H5Aread(attr, type, &value), name);
    return value;
}

template <class T>
void write_array(hid_t parent, const std::string& name, hid_t type, const T* data, hsize_t rows,
                 hsize_t cols) {
    if (h5_exists(parent, name)) H5Ldelete(parent, name.c_str(), H5P_DEFAULT);
    const hsize_t dims[2] = {rows, cols};
    H5Handle space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr));
    H5Handle set(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 name.c_str());
    if (rows > 0) h5_check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
}

template <class T>
std::vector<T> read_array(hid_t parent, const std::string& name, hid_t type, hsize_t cols) {
    H5Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), name.c_str());
    H5Handle space(H5Dget_space(set));
    const hssize_t count = H5Sget_simple_extent_npoints(space);
    std::vector<T> out(static_cast<std::size_t>(count));
    if (count > 0) h5_check(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), name);
    (void)cols;
    return out;
}
}  // namespace

void h5_write_attribute(hid_t obj, const std::string& name, int64_t value) {
    write_scalar_attribute(obj, name, H5T_NATIVE_INT64, value);
}
void h5_write_attribute(hid_t obj, const std::string& name, double value) {
    write_scalar_attribute(obj, name, H5T_NATIVE_DOUBLE, value);
}
int64_t h5_read_int_attribute(hid_t obj, const std::string& name) {
    return read_scalar_attribute<int64_t>(obj, name, H5T_NATIVE_INT64);
}
double h5_read_double_attribute(hid_t obj, const std::string& name) {
    return read_scalar_attribute<double>(obj, name, H5T_NATIVE_DOUBLE);
}

void h5_write(hid_t parent, const std::string& name, const std::vector<double>& v) {
    write_array(parent, name, H5T_NATIVE_DOUBLE, v.data(), v.size(), 1);
}
void h5_write(hid_t parent, const std::string& name, const std::vector<int64_t>& v) {
    write_array(parent, name, H5T_NATIVE_INT64, v.data(), v.size(), 1);
}
void h5_write(hid_t parent, const std::string& name, const std::vector<uint8_t>& v) {
    write_array(parent, name, H5T_NATIVE_UINT8, v.data(), v.size(), 1);
}
void h5_write(hid_t parent, const std::string& name, const std::vector<Vec3>& v) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    write_array(parent, name, H5T_NATIVE_DOUBLE, reinterpret_cast<const double*>(v.data()), v.size(), 3);
}
std::vector<double> h5_read_doubles(hid_t parent, const std::string& name) {
    return read_array<double>(parent, name, H5T_NATIVE_DOUBLE, 1);
}
std::vector<int64_t> h5_read_ints(hid_t parent, const std::string& name) {
    return read_array<int64_t>(parent, name, H5T_NATIVE_INT64, 1);
}
std::vector<uint8_t> h5_read_bytes(hid_t parent, const std::string& name) {
    return read_array<uint8_t>(parent, name, H5T_NATIVE_UINT8, 1);
}
void h5_write_compressed_bytes(hid_t parent, const std::string& name, const std::vector<uint8_t>& v) {
    // as unsigned words, so the shuffle filter groups the bytes of equal significance (the
    // exponents of doubles, the high bytes of indices), which deflate then packs well
    const std::size_t word = v.size() % 8 == 0 ? 8 : v.size() % 4 == 0 ? 4 : 1;
    const hid_t type = word == 8 ? H5T_NATIVE_UINT64 : word == 4 ? H5T_NATIVE_UINT32 : H5T_NATIVE_UINT8;
    if (h5_exists(parent, name)) H5Ldelete(parent, name.c_str(), H5P_DEFAULT);
    const hsize_t count = v.size() / word;
    H5Handle space(H5Screate_simple(1, &count, nullptr));
    H5Handle props(H5Pcreate(H5P_DATASET_CREATE));
    if (count > 0) {
        const hsize_t chunk = std::min<hsize_t>(count, (hsize_t{1} << 20) / word);
        h5_check(H5Pset_chunk(props, 1, &chunk), name);
        h5_check(H5Pset_shuffle(props), name);
        h5_check(H5Pset_deflate(props, 3), name);
    }
    H5Handle set(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, props, H5P_DEFAULT),
                 name.c_str());
    if (count > 0) h5_check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name);
}
std::vector<uint8_t> h5_read_raw_bytes(hid_t parent, const std::string& name) {
    H5Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), name.c_str());
    H5Handle space(H5Dget_space(set));
    H5Handle stored(H5Dget_type(set));
    H5Handle type(H5Tget_native_type(stored, H5T_DIR_ASCEND));
    const hssize_t count = H5Sget_simple_extent_npoints(space);
    std::vector<uint8_t> out(static_cast<std::size_t>(count) * H5Tget_size(type));
    if (count > 0) h5_check(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), name);
    return out;
}
std::vector<Vec3> h5_read_vec3(hid_t parent, const std::string& name) {
    const std::vector<double> flat = read_array<double>(parent, name, H5T_NATIVE_DOUBLE, 3);
    std::vector<Vec3> out(flat.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
    return out;
}

}  // namespace hopper
