#include <omp.h>

#include <algorithm>
#include <cmath>

#include "cpu/contact_rows_builder.hpp"
#include "cpu/force_loops.hpp"
#include "physics/integration.hpp"
#include "sim/backend.hpp"

namespace hopper {

namespace {

/// The CPU backend for one compiled feature set.
template <class FS>
class CpuBackend final : public Backend {
public:
    explicit CpuBackend(const SimParams& params) : m_params(params) {}

    std::string name() const override { return "cpu"; }

    void load(const SimState& state) override {
        m_state = state;
        std::vector<int32_t> identity(m_state.particles.size());
        for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = static_cast<int32_t>(i);
        rebuild(state.rows, identity);
    }

    void store(SimState& state) const override { state = m_state; }

    void set_baffle(bool closed) override {
        if (m_baffle_closed && !closed && FS::kFriction) {
            auto& h = m_state.particles.wall_history;
            for (std::size_t i = 0; i < m_state.particles.size(); ++i)
                h[i * kWallSlots + kWallBaffle] = Vec3{};
        }
        m_baffle_closed = closed;
    }

    void advance(int64_t steps, StepCounters& c) override {
        for (int64_t s = 0; s < steps; ++s) step(c);
    }

    Observation observe() const override {
        const ParticleStore& p = m_state.particles;
        const int64_t n = static_cast<int64_t>(p.size());
        int64_t active = 0, in_funnel = 0, energy = 0, nonfinite = 0, escaped = 0;
        Real near = 0, top = -1e300, fastest = 0;
        const Real unit = m_params.energy_unit, r_obs = m_params.observe_radius;
#pragma omp parallel for reduction(+ : active, in_funnel, energy, nonfinite, escaped) \
    reduction(max : near, top, fastest) schedule(static)
        for (int64_t i = 0; i < n; ++i) {
            if (!p.active[i]) continue;
            ++active;
            if (!p.exited[i]) ++in_funnel;
            const Vec3 w = FS::kFriction ? p.omega[i] : Vec3{};
            const ParticleObservation po = observe_particle(
                m_params.funnel, p.position[i], p.velocity[i], w, p.radius[i], p.mass[i], unit, r_obs);
            if (po.nonfinite) {
                ++nonfinite;
                continue;
            }
            energy += po.kinetic_energy;
            escaped += po.escaped;
            fastest = std::max(fastest, po.speed);
            near = std::max(near, po.speed_near_orifice);
            top = std::max(top, po.height);
        }
        Observation o;
        o.active = active;
        o.in_funnel = in_funnel;
        o.kinetic_energy = energy;
        o.max_speed_near_orifice = near;
        o.max_height = top;
        o.max_speed = fastest;
        o.nonfinite = nonfinite;
        o.escaped = escaped;
        return o;
    }

private:
    void step(StepCounters& c) {
        ParticleStore& p = m_state.particles;
        const SimParams& prm = m_params;
        const FirstHalfStep first = kick_drift<FS>(prm, p, m_reference);
        const int64_t exits = first.exits;
        const Real max_disp2 = first.max_disp2;
        ++c.step;
        if (exits > 0) {
            c.exits += exits;
            c.last_exit_step = c.step;
        }
        const Real half_skin = prm.skin / 2;
        if (max_disp2 > half_skin * half_skin) {
            const ContactRows old_rows = m_state.rows;
            const std::vector<int32_t> old_of_new = p.compact(p.active);
            rebuild(old_rows, old_of_new);
            ++c.rebuilds;
        }
        compute_forces<FS>(prm, m_baffle_closed, p, m_state.rows);
        second_kick<FS>(prm, p);
    }

    void rebuild(const ContactRows& old_rows, const std::vector<int32_t>& old_of_new) {
        ContactRows fresh;
        build_contact_rows(m_state.particles, m_params.skin, m_params.max_radius, old_rows,
                           old_of_new, FS::kFriction, fresh);
        m_state.rows = std::move(fresh);
        m_reference = m_state.particles.position;
    }

    SimParams m_params;
    SimState m_state;
    std::vector<Vec3> m_reference;  ///< positions at the last rebuild
    bool m_baffle_closed = true;
};

}  // namespace

std::unique_ptr<Backend> make_cpu_backend(const Features& features, const SimParams& params) {
    return dispatch_features(features, [&](auto fs) -> std::unique_ptr<Backend> {
        return std::make_unique<CpuBackend<decltype(fs)>>(params);
    });
}

}  // namespace hopper
