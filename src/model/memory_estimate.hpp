#pragma once
#include <cstdint>

#include "model/features.hpp"
#include "physics/walls.hpp"
#include "scene/scene.hpp"

namespace hopper {

/// Bytes the particle store and the contact rows take for a scene (docs: hopper info).
struct MemoryEstimate {
    int64_t bytes_per_particle = 0, bytes_per_partner = 0, partners_per_particle = 0;
    double particle_bytes = 0, contact_bytes = 0;
    double total() const { return particle_bytes + contact_bytes; }
};

inline MemoryEstimate estimate_memory(const SceneDesc& s, const Features& f) {
    MemoryEstimate m;
    constexpr int64_t vec = 3 * sizeof(double);
    // id, position, velocity, force, radius, mass, active, exited, reference position
    m.bytes_per_particle = 8 + 4 * vec + 2 * 8 + 2;
    if (f.friction) m.bytes_per_particle += 2 * vec + kWallSlots * vec;  // omega, torque, walls
    // a dense pile lists ~14 partners within d + skin; partner index + id (+ history)
    m.partners_per_particle = 14;
    m.bytes_per_partner = 4 + 8 + (f.friction ? vec : 0);
    m.particle_bytes = static_cast<double>(s.count) * m.bytes_per_particle;
    m.contact_bytes = static_cast<double>(s.count) * m.partners_per_particle * m.bytes_per_partner;
    return m;
}

}  // namespace hopper
