#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cpu/force_loops.hpp"
#include "physics/integration.hpp"
#include "sim/backend.hpp"
#include "state/contact_rows_builder.hpp"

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
        if (m_baffle_closed && !closed) drop_baffle_histories<FS>(m_params, m_state.particles);
        m_baffle_closed = closed;
    }

    void advance(int64_t steps, StepCounters& c) override {
        for (int64_t s = 0; s < steps; ++s) step(c);
    }

    Observation observe() const override {
        return observe_particles<FS>(m_params, m_state.particles, m_state.rows, m_baffle_closed);
    }

    double rebuild_seconds() const override { return m_rebuild_seconds; }

private:
    void step(StepCounters& c) {
        ParticleStore& p = m_state.particles;
        const SimParams& prm = m_params;
        const FirstHalfStep first = kick_drift<FS>(prm, p, m_reference);
        c.end_step(first.exits);
        if (needs_rebuild(first.max_disp2, prm.skin)) {
            const auto t0 = std::chrono::steady_clock::now();
            const ContactRows old_rows = m_state.rows;
            const std::vector<int32_t> old_of_new = p.compact(p.active);
            rebuild(old_rows, old_of_new);
            ++c.rebuilds;
            m_rebuild_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        forces_and_second_kick<FS>(prm, m_baffle_closed, p, m_state.rows, m_half, m_pairs);
    }

    void rebuild(const ContactRows& old_rows, const std::vector<int32_t>& old_of_new) {
        ContactRows fresh;
        build_contact_rows(m_state.particles, m_params.skin, m_params.max_radius, old_rows,
                           old_of_new, FS::kFriction, fresh);
        m_state.rows = std::move(fresh);
        if constexpr (FS::kFriction) link_half_list(m_state.rows, m_half);  // the frictionless loop needs none
        m_reference = m_state.particles.position;
    }

    SimParams m_params;
    SimState m_state;
    std::vector<Vec3> m_reference;  ///< positions at the last rebuild
    HalfList m_half;                ///< the rows' pairs, each once (derived at each rebuild)
    PairScratch m_pairs;            ///< compute_forces' scratch
    bool m_baffle_closed = true;
    double m_rebuild_seconds = 0;  ///< a profile (rebuild_seconds), not state
};

}  // namespace

std::unique_ptr<Backend> make_cpu_backend(const Features& features, const SimParams& params) {
    return dispatch_features(features, [&](auto fs) -> std::unique_ptr<Backend> {
        return std::make_unique<CpuBackend<decltype(fs)>>(params);
    });
}

}  // namespace hopper
