#pragma once
#include <cstdint>

#include "physics/walls.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// Everything an owned particle carries when it changes rank or is gathered to rank 0 (its
/// row entries travel apart, row_length of them).
struct MigrantRecord {
    int64_t id;
    Vec3 x, v, f, w, t;
    Vec3 wall[kWallSlots];
    Real radius, mass;
    uint8_t active, exited;
    int32_t row_length;
};

/// One entry of a particle's contact row: the partner and the pair's history.
struct RowEntry {
    int64_t partner_id;
    Vec3 history;
};

/// Particle i of a store as a record (row_length 0; spins, torques and wall histories only
/// with rotation).
inline MigrantRecord pack_particle(const ParticleStore& p, std::size_t i, bool rotation) {
    MigrantRecord r{};
    r.id = p.id[i];
    r.x = p.position[i];
    r.v = p.velocity[i];
    r.f = p.force[i];
    r.radius = p.radius[i];
    r.mass = p.mass[i];
    r.active = p.active[i];
    r.exited = p.exited[i];
    if (rotation) {
        r.w = p.omega[i];
        r.t = p.torque[i];
        for (int s = 0; s < kWallSlots; ++s) r.wall[s] = p.wall_history[i * kWallSlots + s];
    }
    return r;
}

/// Appends a record to a store (the inverse of pack_particle).
inline void append_particle(ParticleStore& p, const MigrantRecord& m) {
    p.append(m.id, m.x, m.v, m.w, m.radius, m.mass, Vec3{});
    p.force.back() = m.f;
    p.active.back() = m.active;
    p.exited.back() = m.exited;
    if (p.rotation) {
        p.torque.back() = m.t;
        for (int s = 0; s < kWallSlots; ++s) p.wall_history[(p.size() - 1) * kWallSlots + s] = m.wall[s];
    }
}

}  // namespace hopper
