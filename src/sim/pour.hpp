#pragma once
#include <cstdint>

#include "scene/funnel_shape.hpp"
#include "scene/scene.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// Generates the particles of the pour stage. Every position and velocity is a pure function
/// of (seed, replica, particle id, attempt) through the counter-based RNG, so a replica's pile
/// depends only on its seed. Layers mode: random sequential addition on the insertion plane,
/// a disc inside the cylinder; a particle that finds no free spot in kMaxAttempts tries starts
/// the next layer, which enters once the previous one has fallen clear of the plane.
class Pourer {
public:
    Pourer(const SceneDesc& scene, uint32_t replica);

    int64_t inserted() const { return m_inserted; }
    void set_inserted(int64_t n) { m_inserted = n; }  ///< restart
    bool done() const { return m_inserted >= m_scene.count; }

    /// Appends the next batch (a layer, or everything for Lattice/Given) if there is room:
    /// `highest` is the highest active centre. Returns how many particles entered.
    int64_t insert(ParticleStore& store, Real highest);

    static constexpr int kMaxAttempts = 40;

private:
    Vec3 random_velocity(int64_t pid) const;
    int64_t insert_layer(ParticleStore& store);
    int64_t insert_lattice(ParticleStore& store);
    int64_t insert_given(ParticleStore& store);
    void append(ParticleStore& store, Vec3 x, Vec3 v, Vec3 w);

    const SceneDesc& m_scene;
    FunnelShape m_shape;
    uint32_t m_replica;
    int64_t m_inserted = 0;
    Real m_mass;
};

}  // namespace hopper
