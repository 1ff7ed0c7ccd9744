#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// The complete dynamic state of one replica's particles.
struct SimState {
    ParticleStore particles;
    ContactRows rows;
};

/// Counters a backend updates while stepping (integers only: exact whatever the thread count).
struct StepCounters {
    int64_t step = 0;             ///< steps taken since t = 0
    int64_t exits = 0;            ///< particles counted out of the orifice so far
    int64_t last_exit_step = -1;  ///< step of the latest exit
    int64_t rebuilds = 0;         ///< neighbour rebuilds (diagnostic; never changes results)
};

/// Quantities the stage machine decides on, reduced in an order-independent way.
struct Observation {
    int64_t active = 0;              ///< particles not yet removed
    int64_t in_funnel = 0;           ///< active and not yet counted out
    int64_t kinetic_energy = 0;      ///< total kinetic energy in units of SimParams::energy_unit
    Real max_speed_near_orifice = 0; ///< largest speed within observe_radius of the orifice
    Real max_height = -1e300;        ///< highest centre
    Real max_speed = 0;              ///< largest speed anywhere
    int64_t nonfinite = 0;           ///< particles with a NaN or infinite position or velocity
    int64_t escaped = 0;             ///< particles outside the cylinder wall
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
};

/// The CPU backend compiled for the scene's feature set (OpenMP over particles).
std::unique_ptr<Backend> make_cpu_backend(const Features& features, const SimParams& params);

}  // namespace hopper
