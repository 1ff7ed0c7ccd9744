#pragma once
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace hopper {

/// One stage of a replica as the cost model expects it.
struct StageCost {
    std::string stage;
    double seconds = 0;         ///< simulated time
    double steps = 0;
    double mean_particles = 0;  ///< in the simulation, on average over the stage
    std::string basis;          ///< where the time comes from
};

/// What one replica of a scene costs on this CPU, before it runs (hopper info, hopper study
/// --plan; docs/accuracy.md "The study's cost per replica"): the expected simulated time of
/// each stage times the cost of a step measured here.
///  - The pour: the layers' own kinematics. Each layer enters on the first stage check after
///    the slowest grain of the previous one (initial speed pour.speed - pour.speed_spread) has
///    fallen clear of the plane; exact unless grains bounce back up that high.
///  - The settle: the last layer's fall to the pile top (the funnel filled to a solid fraction
///    of kSettledFraction), then kRelaxSeconds for the pile to come to rest, bounded by
///    settle.max_time; or settle.open_at. The relaxation is a measured fact, not a law: the
///    settle stage of input/flat_D3.yaml took 0.12 s after the last layer at E x 1, 0.01 and
///    0.001 alike (bench/results/flat_orifice_200.h5, softening_ladder_D3.h5), 0.03 s of it the
///    fall.
///  - The discharge, two cases: a start-up clog (kStartupClogSeconds of flow, then the clog
///    window, or the early rule's rest window where it ends runs), and a sustained flow to the
///    time limit. The flow share decides the mean; it is what a study measures.
///  - A step: timed here on `threads` threads over a face-centred cubic lattice of the scene's
///    grains just in contact (12 each; a settled pile has about 5 contacts among 14 listed
///    partners, a simple cubic lattice 6 among 6, which times 45 % lower). Every stage is
///    counted at this cost, the pour too: its falling layers rebuild the neighbour rows every
///    ten or so steps, which costs what its missing grains save. Checked against measured
///    replicas of input/flat_D3.yaml at E x 0.001 on 2 threads (docs/accuracy.md).
struct ReplicaCost {
    std::vector<StageCost> stages;  ///< pour, settle, discharge to a start-up clog
    StageCost flow;                 ///< the discharge of a sustained flow, to the time limit
    int threads = 1;
    double step_seconds = 0;        ///< measured, all the scene's grains in
    int64_t particles = 0;

    double wall_seconds(const StageCost& s) const;
    double clog_wall_seconds() const;   ///< a replica ending in a start-up clog
    double flow_wall_seconds() const;   ///< one flowing until the time limit
    double particle_steps(bool flow) const;
};

constexpr double kSettledFraction = 0.6;
constexpr double kMovingSpeed = 0.3;  ///< m/s: grains leaving a 3 d orifice, sqrt(2 g 5 d)
constexpr double kRelaxSeconds = 0.09;
constexpr double kStartupClogSeconds = 0.1;

/// The model's stage times (no measurement).
std::vector<StageCost> expected_stages(const SceneDesc& scene, StageCost& flow);
/// The model's stages priced at `step_seconds` a step on `threads` threads.
ReplicaCost replica_cost(const SceneDesc& scene, int threads, double step_seconds);
/// A step of all the scene's grains on this CPU at `threads` threads, timed (about a second).
double measure_step_seconds(const SceneDesc& scene, int threads);
/// Measures a step on this CPU and prices the model's stages with it (0 threads: OpenMP's).
ReplicaCost estimate_replica_cost(const SceneDesc& scene, int threads);

/// A line saying that other work loads this CPU (the 1-minute load average above its free
/// cores for `threads` threads), or nothing: a step timed then is slower than on free cores.
std::string shared_cpu_note(int threads);

/// A card whose replica-pool rate was measured (bench/results/cuda.md).
struct KnownCardRate {
    const char* card;
    double particle_steps_per_second;  ///< the pool at R = 1024, the study's settled pile, double
};
const std::vector<KnownCardRate>& known_card_rates();

/// The cost as printed by hopper info: a table of the stages, then the replica on this CPU
/// and on each known card.
std::string describe_replica_cost(const ReplicaCost& cost);

}  // namespace hopper
