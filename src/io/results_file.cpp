#include "io/results_file.hpp"

#include "core/build_id.hpp"

#include <cstddef>
#include <filesystem>

#include "core/error.hpp"

namespace hopper {

namespace {

/// The on-disk row layout (fixed-width fields, read back by name).
struct ResultRecord {
    int32_t configuration;
    uint64_t seed;
    int64_t replica;
    int64_t avalanche_size;
    double clog_time;
    uint8_t censored;
    int32_t end_reason;
    double pour_time;
    double settle_time;
    double discharge_time;
    uint8_t settled;
    int64_t particles_remaining;
    int64_t steps;
    double wall_seconds;
    int64_t rest_avalanche_size;
    double rest_time;
};

H5Handle end_reason_type() {
    H5Handle t(H5Tenum_create(H5T_NATIVE_INT32));
    for (int r = 0; r <= static_cast<int>(EndReason::StagesDone); ++r)
        h5_check(H5Tenum_insert(t, end_reason_name(static_cast<EndReason>(r)), &r), "enum");
    return t;
}

H5Handle record_type() {
    H5Handle t(H5Tcreate(H5T_COMPOUND, sizeof(ResultRecord)));
    H5Handle reason = end_reason_type();
#define HOPPER_FIELD(name, type) \
    h5_check(H5Tinsert(t, #name, offsetof(ResultRecord, name), type), #name)
    HOPPER_FIELD(configuration, H5T_NATIVE_INT32);
    HOPPER_FIELD(seed, H5T_NATIVE_UINT64);
    HOPPER_FIELD(replica, H5T_NATIVE_INT64);
    HOPPER_FIELD(avalanche_size, H5T_NATIVE_INT64);
    HOPPER_FIELD(clog_time, H5T_NATIVE_DOUBLE);
    HOPPER_FIELD(censored, H5T_NATIVE_UINT8);
    HOPPER_FIELD(end_reason, reason.get());
    HOPPER_FIELD(pour_time, H5T_NATIVE_DOUBLE);
    HOPPER_FIELD(settle_time, H5T_NATIVE_DOUBLE);
    HOPPER_FIELD(discharge_time, H5T_NATIVE_DOUBLE);
    HOPPER_FIELD(settled, H5T_NATIVE_UINT8);
    HOPPER_FIELD(particles_remaining, H5T_NATIVE_INT64);
    HOPPER_FIELD(steps, H5T_NATIVE_INT64);
    HOPPER_FIELD(wall_seconds, H5T_NATIVE_DOUBLE);
    HOPPER_FIELD(rest_avalanche_size, H5T_NATIVE_INT64);
    HOPPER_FIELD(rest_time, H5T_NATIVE_DOUBLE);
#undef HOPPER_FIELD
    return t;
}

}  // namespace

void create_results_table(hid_t file) {
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = 64;
    H5Handle space(H5Screate_simple(1, &zero, &unlimited));
    H5Handle props(H5Pcreate(H5P_DATASET_CREATE));
    h5_check(H5Pset_chunk(props, 1, &chunk), "chunk");
    H5Handle type = record_type();
    H5Handle set(H5Dcreate2(file, "results", type, space, H5P_DEFAULT, props, H5P_DEFAULT), "results");
}

void append_results(hid_t file, const std::vector<ReplicaResult>& rows) {
    if (rows.empty()) return;
    std::vector<ResultRecord> recs;
    for (const ReplicaResult& r : rows)
        recs.push_back({r.configuration, r.seed, r.replica, r.avalanche_size, r.clog_time,
                        uint8_t(r.censored), int32_t(r.reason), r.pour_time, r.settle_time,
                        r.discharge_time, uint8_t(r.settled), r.particles_remaining, r.steps,
                        r.wall_seconds, r.rest_avalanche_size, r.rest_time});
    H5Handle set(H5Dopen2(file, "results", H5P_DEFAULT), "results");
    H5Handle old_space(H5Dget_space(set));
    hsize_t n = 0;
    H5Sget_simple_extent_dims(old_space, &n, nullptr);
    const hsize_t count = recs.size(), grown = n + count;
    h5_check(H5Dset_extent(set, &grown), "extend results");
    H5Handle space(H5Dget_space(set));
    h5_check(H5Sselect_hyperslab(space, H5S_SELECT_SET, &n, nullptr, &count, nullptr), "select");
    H5Handle mem(H5Screate_simple(1, &count, nullptr));
    H5Handle type = record_type();
    h5_check(H5Dwrite(set, type, mem, space, H5P_DEFAULT, recs.data()), "write result rows");
    h5_check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush");
}

std::vector<ReplicaResult> read_results(hid_t file) {
    H5Handle set(H5Dopen2(file, "results", H5P_DEFAULT), "results");
    H5Handle space(H5Dget_space(set));
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    // rows written before a field existed keep its default (HDF5 converts compound rows by
    // member name and leaves members the file lacks as they are)
    std::vector<ResultRecord> recs(n, ResultRecord{0, 0, 0, -1, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, -1, -1});
    H5Handle type = record_type();
    if (n > 0) h5_check(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, recs.data()), "read rows");
    std::vector<ReplicaResult> out;
    for (const auto& c : recs) {
        ReplicaResult r;
        r.configuration = c.configuration;
        r.seed = c.seed;
        r.replica = c.replica;
        r.avalanche_size = c.avalanche_size;
        r.clog_time = c.clog_time;
        r.censored = c.censored;
        r.reason = static_cast<EndReason>(c.end_reason);
        r.pour_time = c.pour_time;
        r.settle_time = c.settle_time;
        r.discharge_time = c.discharge_time;
        r.settled = c.settled;
        r.particles_remaining = c.particles_remaining;
        r.steps = c.steps;
        r.wall_seconds = c.wall_seconds;
        r.rest_avalanche_size = c.rest_avalanche_size;
        r.rest_time = c.rest_time;
        out.push_back(r);
    }
    return out;
}

void write_scene_attributes(hid_t obj, const SceneDesc& s) {
    const std::pair<const char*, double> values[] = {
        {"particle_diameter", s.diameter}, {"particle_density", s.density},
        {"funnel_diameter", s.funnel_diameter}, {"orifice_diameter", s.orifice_diameter},
        {"cone_angle", s.cone_angle_deg}, {"time_step", s.time_step},
        {"young_modulus", s.particle.young_modulus}, {"young_modulus_scale", s.young_modulus_scale},
        {"restitution", s.particle.restitution}, {"friction", s.particle.friction},
        {"gravity", s.gravity}, {"exit_depth", s.exit_depth}, {"clog_window", s.clog_window},
        {"time_limit", s.discharge_time_limit}, {"poisson_ratio", s.particle.poisson_ratio},
        {"wall_young_modulus", s.wall.young_modulus}, {"wall_poisson_ratio", s.wall.poisson_ratio},
        {"wall_restitution", s.wall.restitution}, {"wall_friction", s.wall.friction},
        {"neighbor_skin", s.neighbor_skin}, {"friction_cap_spring", s.cap_spring_only ? 1.0 : 0.0},
        {"clog_speed", s.clog_speed}, {"clog_region", s.clog_region}, {"removal_depth", s.removal_depth}};
    for (const auto& [name, value] : values) h5_write_attribute(obj, name, value);
    h5_write_attribute(obj, "particle_count", s.count);
    h5_write_attribute(obj, "rough_floor", static_cast<int64_t>(s.rough_floor));
}

ResultsFile::ResultsFile(const std::string& path, const SceneDesc& scene, const Features& features,
                         bool reopen)
    : m_path(path) {
    if (reopen && std::filesystem::exists(path)) {
        m_file = h5_open_file(path, true);
        std::string stored;
        try {
            stored = h5_read_string_attribute(m_file, "scene_text");
        } catch (const RunError&) {
            throw RunError(path + " is not a hopper results file; choose another --out");
        }
        if (stored != scene.text)
            throw RunError(path + " holds results of a different scene; choose another --out");
        return;
    }
    m_file = h5_create_file(path);
    h5_write_string_attribute(m_file, "scene_text", scene.text);
    h5_write_string_attribute(m_file, "scene_path", scene.path);
    h5_write_string_attribute(m_file, "features", features.describe());
    h5_write_string_attribute(m_file, "program", build_id());
    write_scene_attributes(m_file, scene);
    create_results_table(m_file);
    h5_check(H5Fflush(m_file, H5F_SCOPE_GLOBAL), "flush");
}

void ResultsFile::append(const ReplicaResult& r) { append_results(m_file, {r}); }

std::vector<ReplicaResult> ResultsFile::read_rows(const std::string& path) {
    H5Handle file = h5_open_file(path, false);
    return read_results(file);
}

}  // namespace hopper
