#include "sim/pour.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "model/features.hpp"
#include "physics/particle_forces.hpp"
#include "scene/rough_floor.hpp"

namespace hopper {

namespace {
constexpr Real kGapDiameters = 0.02;  // clearance between inserted particles and walls
}

Pourer::Pourer(const SceneDesc& scene, uint32_t replica)
    : m_scene(scene), m_shape(funnel_shape(scene)), m_replica(replica),
      m_mass(scene.particle_mass()), m_floor(rough_floor_sites(scene)) {}

Vec3 Pourer::random_velocity(uint32_t grain) const {
    const Uniform4 u = random_uniform4(m_scene.seed, m_replica, grain, RngPurpose::InsertVelocity, 0);
    const Real s = m_scene.pour_speed_spread;
    return {s * (2 * u.u[0] - 1), s * (2 * u.u[1] - 1), -m_scene.pour_speed + s * (2 * u.u[2] - 1)};
}

void Pourer::append(ParticleStore& store, Vec3 x, Vec3 v, Vec3 w, Real radius, Real mass) {
    store.append(m_inserted, x, v, w, radius, mass, {0, 0, -m_scene.gravity});
    ++m_inserted;
}

Real Pourer::clear_height() const {
    if (m_scene.pour_mode != PourMode::Layers) return 1e300;  // one batch: nothing waits
    return m_scene.pour_height - m_scene.diameter * (1 + 2 * kGapDiameters);
}

int64_t Pourer::insert(ParticleStore& store, Real highest) {
    if (done()) return 0;
    if (m_inserted > 0 || m_floor.empty()) return insert_grains(store, highest);
    for (const Vec3& x : m_floor) {  // the floor, glued, with the first batch
        append(store, x, {}, {}, m_scene.radius(), m_mass);
        store.active.back() = kFixedParticle;
    }
    return floor_count() + insert_grains(store, highest);
}

int64_t Pourer::insert_grains(ParticleStore& store, Real highest) {
    switch (m_scene.pour_mode) {
        case PourMode::Given: return insert_given(store);
        case PourMode::Lattice: return insert_lattice(store);
        case PourMode::Layers: break;
    }
    if (highest > clear_height()) return 0;  // previous layer still in the way
    return insert_layer(store);
}

PourPlan Pourer::plan() const {
    Pourer fresh(m_scene, m_replica);
    PourPlan plan;
    plan.particles.rotation = derive_features(m_scene).friction;
    plan.particles.reserve(floor_count() + m_scene.count);
    while (!fresh.done()) {
        if (fresh.insert(plan.particles, -1e300) == 0)
            throw RunError("the pour could not place a single particle on the insertion plane");
        plan.layer_end.push_back(fresh.inserted());
    }
    plan.clear_height = clear_height();
    return plan;
}

int64_t PourPlan::layers_in(int64_t inserted) const {
    int64_t k = 0;
    while (k < layers() && layer_end[k] <= inserted) ++k;
    return k;
}

void PourPlan::append_layer(int64_t k, ParticleStore& store) const {
    const ParticleStore& p = particles;
    for (int64_t i = k > 0 ? layer_end[k - 1] : 0; i < layer_end[k]; ++i) {
        store.append(p.id[i], p.position[i], p.velocity[i], p.rotation ? p.omega[i] : Vec3{},
                     p.radius[i], p.mass[i], Vec3{});
        store.force.back() = p.force[i];
        store.active.back() = p.active[i];  // glued floor spheres stay glued
    }
}

int64_t Pourer::insert_layer(ParticleStore& store) {
    const Real r = m_scene.radius();
    const Real gap = kGapDiameters * m_scene.diameter;
    const Real disc = m_shape.cylinder_radius - r - gap;
    const Real min_dist2 = (2 * r + gap) * (2 * r + gap);
    std::vector<Vec3> placed;
    const int64_t first = m_inserted;
    while (!done()) {
        bool found = false;
        Vec3 x{};
        for (int attempt = 0; attempt < kMaxAttempts && !found; ++attempt) {
            const Uniform4 u = random_uniform4(m_scene.seed, m_replica, grain(),
                                               RngPurpose::InsertPosition, attempt);
            const Real rho = disc * std::sqrt(u.u[0]), phi = 2 * M_PI * u.u[1];
            x = {rho * std::cos(phi), rho * std::sin(phi), m_scene.pour_height};
            found = true;
            for (const Vec3& q : placed)
                if (norm2(q - x) < min_dist2) {
                    found = false;
                    break;
                }
        }
        if (!found) break;  // layer full: this particle leads the next layer
        placed.push_back(x);
        append(store, x, random_velocity(grain()), {}, m_scene.radius(), m_mass);
    }
    return m_inserted - first;
}

int64_t Pourer::insert_lattice(ParticleStore& store) {
    const Real r = m_scene.radius();
    const Real a = kLatticeSpacing * m_scene.diameter;
    const Real jitter = 0.2 * (a - m_scene.diameter);
    const Real margin = r * (1 + kGapDiameters) + jitter;
    const Real bottom = floor_top(m_scene) + margin;  // lowest centre
    const int half = static_cast<int>(std::ceil(m_shape.cylinder_radius / a));
    const int64_t first = m_inserted;
    for (Real z = bottom; !done(); z += a) {
        if (z > m_scene.pour_height)
            throw RunError("the lattice fill ran out of room below pour.height; raise it");
        for (int iy = -half; iy <= half && !done(); ++iy)
            for (int ix = -half; ix <= half && !done(); ++ix) {
                const Vec3 site{ix * a, iy * a, z};
                if (!m_shape.contains(site, margin)) continue;  // z >= bottom by the loop
                const Uniform4 u = random_uniform4(m_scene.seed, m_replica, grain(),
                                                   RngPurpose::InsertPosition, 0);
                const Vec3 x = site + Vec3{jitter * (2 * u.u[0] - 1), jitter * (2 * u.u[1] - 1),
                                           jitter * (2 * u.u[2] - 1)};
                Vec3 v = random_velocity(grain());
                v.z += m_scene.pour_speed;  // a lattice starts in place: random part only
                append(store, x, v, {}, m_scene.radius(), m_mass);
            }
    }
    return m_inserted - first;
}

int64_t Pourer::insert_given(ParticleStore& store) {
    const int64_t first = m_inserted;
    for (std::size_t k = 0; k < m_scene.given.size(); ++k) {
        const GivenParticle& p = m_scene.given[k];
        append(store, p.position, p.velocity, p.angular_velocity, m_scene.given_radius(k), m_scene.given_mass(k));
    }
    return m_inserted - first;
}

}  // namespace hopper
