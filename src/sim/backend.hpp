#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "sim/observation.hpp"
#include "sim/stage_machine.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// The complete dynamic state of one replica's particles.
struct SimState {
    ParticleStore particles;
    ContactRows rows;
};

/// A backend advances the particles of a replica with the shared physics headers. The CPU
/// backend lives in src/cpu; a CUDA backend plugs in behind the same interface.
class Backend {
public:
    virtual ~Backend() = default;
    virtual std::string name() const = 0;
    /// Replaces the state (after insertion or restart); rebuilds neighbour rows, carrying the
    /// given rows' history by partner id. Forces are taken as stored, not recomputed.
    virtual void load(const SimState& state) = 0;
    /// Copies the current state out.
    virtual void store(SimState& state) const = 0;
    /// Closes or opens the orifice baffle; opening drops the baffle's contact histories.
    virtual void set_baffle(bool closed) = 0;
    /// Takes `steps` velocity-Verlet steps.
    virtual void advance(int64_t steps, StepCounters& counters) = 0;
    virtual Observation observe() const = 0;
    /// Wall seconds spent rebuilding neighbour rows so far, where the backend times them
    /// (the CPU's; a profile, never a result); negative where it does not.
    virtual double rebuild_seconds() const { return -1; }
};

/// The CPU backend compiled for the scene's feature set (OpenMP over particles).
std::unique_ptr<Backend> make_cpu_backend(const Features& features, const SimParams& params);

}  // namespace hopper
