#pragma once
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "state/particle_fields.hpp"

namespace hopper {

template <class T>
using HostArray = std::vector<T>;

/// Particles as structure of arrays, ordered by id (insertion order; removal keeps the order):
/// one array per field of the field list (state/particle_fields.hpp), `width` values per
/// particle, particle-major. The fields of FieldUse::kRotation (spins, torques, wall
/// histories) are empty when the scene has no friction. `active` is 0 once a particle is
/// removed below the outlet (dropped at the next rebuild), kFixedParticle for a glued one;
/// `exited` is 1 once it is counted out of the orifice.
struct ParticleStore : ParticleFields<HostArray> {
    std::vector<int64_t> id;
    bool rotation = true;

    std::size_t size() const { return id.size(); }
    void reserve(std::size_t n);
    /// Appends a particle at rest in all wall contacts; force starts as its weight; fields
    /// not named here start as zeros.
    void append(int64_t pid, Vec3 x, Vec3 v, Vec3 w, Real r, Real m, Vec3 gravity);
    /// Appends particle i of `from` (a store of the same rotation), every field.
    void append_from(const ParticleStore& from, std::size_t i);
    /// Keeps the particles with keep[i] != 0, in order; returns new -> old index map.
    std::vector<int32_t> compact(const std::vector<uint8_t>& keep);
};

/// Per-particle contact rows (CSR): partners within the cutoff, sorted by partner id, with the
/// pair's tangential history in canonical orientation (lower id first), only with friction.
struct ContactRows {
    std::vector<int64_t> row_start{0};  ///< size N + 1
    std::vector<int32_t> partner;       ///< partner index in the store
    std::vector<int64_t> partner_id;    ///< partner id (the history key across rebuilds)
    std::vector<Vec3> history;          ///< tangential displacement xi [m], only with friction

    std::size_t rows() const { return row_start.size() - 1; }
    void clear() {
        row_start.assign(1, 0);
        partner.clear();
        partner_id.clear();
        history.clear();
    }
};

}  // namespace hopper
