#include "io/checkpoint.hpp"

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/hdf5_handle.hpp"

namespace hopper {

namespace {
constexpr int64_t kCheckpointFormat = 1;

/// A particle field's dataset, by its element type.
void read_field(hid_t g, const char* name, std::vector<Vec3>& v) { v = h5_read_vec3(g, name); }
void read_field(hid_t g, const char* name, std::vector<double>& v) { v = h5_read_doubles(g, name); }
void read_field(hid_t g, const char* name, std::vector<uint8_t>& v) { v = h5_read_bytes(g, name); }
}  // namespace

void write_replica_snapshot(hid_t f, const ReplicaSnapshot& snapshot) {
    const StageState& s = snapshot.stage;
    h5_write_attribute(f, "stage", static_cast<int64_t>(s.stage));
    h5_write_attribute(f, "step", s.counters.step);
    h5_write_attribute(f, "exits", s.counters.exits);
    h5_write_attribute(f, "last_exit_step", s.counters.last_exit_step);
    h5_write_attribute(f, "rebuilds", s.counters.rebuilds);
    h5_write_attribute(f, "inserted", s.inserted);
    h5_write_attribute(f, "pour_end_step", s.pour_end_step);
    h5_write_attribute(f, "open_step", s.open_step);
    h5_write_attribute(f, "exits_at_open", s.exits_at_open);
    h5_write_attribute(f, "baffle_closed", static_cast<int64_t>(s.baffle_closed));
    h5_write_attribute(f, "settled", static_cast<int64_t>(s.settled));
    h5_write_attribute(f, "reason", static_cast<int64_t>(s.reason));
    h5_write_attribute(f, "rest_step", s.rest_step);
    h5_write_attribute(f, "rest_exits", s.rest_exits);
    const ParticleStore& p = snapshot.state.particles;
    h5_write_attribute(f, "rotation", static_cast<int64_t>(p.rotation));
    H5Handle g = h5_open_or_create_group(f, "particles");
    h5_write(g, "id", p.id);
    for_each_field([&](const FieldInfo& field, const auto& values) {
        if (field.present(p.rotation)) h5_write(g, field.name, values);
    }, p);
    H5Handle c = h5_open_or_create_group(f, "contacts");
    const ContactRows& rows = snapshot.state.rows;
    h5_write(c, "row_start", rows.row_start);
    h5_write(c, "partner_id", rows.partner_id);
    h5_write(c, "history", rows.history);
}

ReplicaSnapshot read_replica_snapshot(hid_t f, const std::string& where) {
    ReplicaSnapshot ck;
    StageState& s = ck.stage;
    s.stage = static_cast<Stage>(h5_read_int_attribute(f, "stage"));
    s.counters.step = h5_read_int_attribute(f, "step");
    s.counters.exits = h5_read_int_attribute(f, "exits");
    s.counters.last_exit_step = h5_read_int_attribute(f, "last_exit_step");
    s.counters.rebuilds = h5_read_int_attribute(f, "rebuilds");
    s.inserted = h5_read_int_attribute(f, "inserted");
    s.pour_end_step = h5_read_int_attribute(f, "pour_end_step");
    s.open_step = h5_read_int_attribute(f, "open_step");
    s.exits_at_open = h5_read_int_attribute(f, "exits_at_open");
    s.baffle_closed = h5_read_int_attribute(f, "baffle_closed") != 0;
    s.settled = h5_read_int_attribute(f, "settled") != 0;
    s.reason = static_cast<EndReason>(h5_read_int_attribute(f, "reason"));
    s.rest_step = h5_read_int_attribute(f, "rest_step");
    s.rest_exits = h5_read_int_attribute(f, "rest_exits");
    ParticleStore& p = ck.state.particles;
    p.rotation = h5_read_int_attribute(f, "rotation") != 0;
    H5Handle g(H5Gopen2(f, "particles", H5P_DEFAULT), "particles");
    p.id = h5_read_ints(g, "id");
    for_each_field([&](const FieldInfo& field, auto& values) {
        if (!field.present(p.rotation)) return;
        read_field(g, field.name, values);
        if (values.size() != p.size() * field.width)
            throw RunError(where + " is damaged: particle field '" + field.name + "' has " +
                           std::to_string(values.size()) + " values for " +
                           std::to_string(p.size()) + " particles");
    }, p);
    H5Handle c(H5Gopen2(f, "contacts", H5P_DEFAULT), "contacts");
    ck.state.rows.row_start = h5_read_ints(c, "row_start");
    ck.state.rows.partner_id = h5_read_ints(c, "partner_id");
    ck.state.rows.history = h5_read_vec3(c, "history");
    if (ck.state.rows.row_start.size() != p.size() + 1)
        throw RunError(where + " is damaged: contact rows do not match the particles");
    return ck;
}

void write_checkpoint(const std::string& path, const SceneDesc& scene, const StageState& s,
                      const SimState& state, const DischargeCurve* curve) {
    const std::string tmp = path + ".tmp";
    {
        H5Handle f = h5_create_file(tmp);
        h5_write_attribute(f, "format", kCheckpointFormat);
        h5_write_string_attribute(f, "scene_text", scene.text);
        write_replica_snapshot(f, ReplicaSnapshot{s, state});
        if (curve) curve->write(f);
    }
    std::filesystem::rename(tmp, path);
}

Checkpoint read_checkpoint(const std::string& path, const SceneDesc& scene, DischargeCurve* curve) {
    if (!std::filesystem::exists(path)) throw RunError("checkpoint " + path + " does not exist");
    H5Handle f = h5_open_file(path, false);
    if (h5_read_int_attribute(f, "format") != kCheckpointFormat)
        throw RunError(path + " was written by an incompatible version of hopper");
    if (h5_read_string_attribute(f, "scene_text") != scene.text)
        throw RunError(path + " is a checkpoint of a different scene (the scene text differs); "
                              "restart with the scene file it was written for");
    if (curve) *curve = DischargeCurve::read(f);
    return read_replica_snapshot(f, path);
}

}  // namespace hopper
