#pragma once
#include <cstdint>
#include <vector>

#include "scene/funnel_shape.hpp"
#include "scene/scene.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// Every particle of one replica's pour, generated up front, in id order, split into the
/// batches that enter together (layers; one batch for lattice and given particles).
struct PourPlan {
    ParticleStore particles;          ///< at their insertion state, force = weight
    std::vector<int64_t> layer_end;   ///< particles [layer_end[k-1], layer_end[k]) form batch k
    Real clear_height = 0;            ///< batch k > 0 enters once every centre is below this

    int64_t layers() const { return static_cast<int64_t>(layer_end.size()); }
    /// Batches wholly inserted when `inserted` particles are in (a restart's count).
    int64_t layers_in(int64_t inserted) const;
    /// Appends batch k to `store`.
    void append_layer(int64_t k, ParticleStore& store) const;
};

/// Generates the particles of the pour stage. Every position and velocity is a pure function
/// of (seed, replica, particle id, attempt) through the counter-based RNG, so a replica's pile
/// depends only on its seed. Layers mode: random sequential addition on the insertion plane,
/// a disc inside the cylinder; a particle that finds no free spot in kMaxAttempts tries starts
/// the next layer, which enters once the previous one has fallen clear of the plane. A rough
/// floor's spheres enter with the first batch; the grains' random numbers are keyed by their
/// index among the grains, so a floor changes their ids but not their pour.
class Pourer {
public:
    Pourer(const SceneDesc& scene, uint32_t replica);

    int64_t inserted() const { return m_inserted; }
    bool done() const { return m_inserted >= floor_count() + m_scene.count; }
    /// The glued spheres of a rough floor come first (ids 0 .. floor_count() - 1), with the
    /// first batch; the poured grains follow.
    int64_t floor_count() const { return static_cast<int64_t>(m_floor.size()); }

    /// Appends the next batch (a layer, or everything for Lattice/Given) if there is room:
    /// `highest` is the highest active centre. Returns how many particles entered.
    int64_t insert(ParticleStore& store, Real highest);

    /// The whole pour of this replica (the same particles, in the same batches, as inserting
    /// batch by batch).
    PourPlan plan() const;
    /// Height below which every centre must be for the next layer to enter.
    Real clear_height() const;

    static constexpr int kMaxAttempts = 40;

private:
    Vec3 random_velocity(uint32_t grain) const;
    int64_t insert_layer(ParticleStore& store);
    int64_t insert_lattice(ParticleStore& store);
    int64_t insert_given(ParticleStore& store);
    int64_t insert_grains(ParticleStore& store, Real highest);
    void append(ParticleStore& store, Vec3 x, Vec3 v, Vec3 w, Real radius, Real mass);
    /// The index among the grains of the next particle (the key of its random numbers).
    uint32_t grain() const { return static_cast<uint32_t>(m_inserted - floor_count()); }

    const SceneDesc& m_scene;
    FunnelShape m_shape;
    uint32_t m_replica;
    int64_t m_inserted = 0;
    Real m_mass;
    std::vector<Vec3> m_floor;
};

}  // namespace hopper
