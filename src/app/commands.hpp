#pragma once
#include <string>
#include <vector>

namespace hopper {

struct RunOptions {
    std::string scene;
    std::string out;               ///< results file; default: <scene stem>.h5 in the working dir
    int threads = 0;               ///< 0 = OpenMP default
    int64_t checkpoint_every = 0;  ///< steps; 0 = no checkpoints
    std::string restart;           ///< checkpoint to continue from
    bool quiet = false;
    bool overwrite = false;        ///< replace an existing results file
    std::string backend = "cpu";   ///< cpu | cuda
    int replicas = 1;              ///< replicas first .. first+replicas-1 of the scene's seed
    int first_replica = 0;
    int pool_size = 0;             ///< replicas advanced at once (0: all of them, at most 1024)
    bool stage_snapshots = false;  ///< also a snapshot at each stage's end and of the final state
    bool final_snapshot = true;    ///< a snapshot of the final state (the arch of a clog)
};
int run_command(const RunOptions& options);

int info_command(const std::string& scene_path, int threads);

struct BenchOptions {
    std::string scene = "input/flat_D3.yaml";
    std::vector<int> threads = {1, 2};
    int64_t warmup_steps = 2000;
    int64_t steps = 3000;
    int64_t discharge_lead_steps = 20000;  ///< steps after opening before discharge is timed
    bool settling_only = false;            ///< CPU: the friction variant settling, nothing else (peer benchmarks)
    std::string pile;  ///< cached settled pile; default <scene stem>.pile.h5
    std::string backend = "cpu";
    std::vector<int> replicas = {1, 8, 64, 256, 1024};  ///< pool sizes (CUDA)
    std::vector<std::string> large_scenes;  ///< single large scenes to time (CUDA)
    bool decomposition = false;  ///< time the domain decomposition over the MPI ranks
    bool accuracy = false;       ///< the accuracy-versus-cost table (accuracy_bench.cpp)
    std::vector<double> dt_fractions = {0.1, 0.25, 0.5, 1.0};  ///< of the Rayleigh time
    std::vector<double> stiffness_scales = {1, 0.1, 0.01};     ///< young_modulus_scale
    std::vector<std::string> precisions;  ///< precision modes to compare (none: accuracy double, speed the scene's)
    double reference_dt_fraction = 0.05;
    std::string csv;             ///< the accuracy table also as CSV
    bool accuracy_discharge = false;  ///< the D = 6 d discharge-rate probe (slow: a GPU job)
    bool accuracy_pile = true;   ///< the settled-pile probe (and with it the cost column)
    bool replica = false;        ///< whole replicas with their per-stage profile (CPU)
};
int bench_command(const BenchOptions& options);
int bench_accuracy(const BenchOptions& options);

struct StudyOptions {
    std::string study;
    std::string out;              ///< results file; default: <study stem>.h5
    std::string backend = "cpu";  ///< cpu | cuda
    int pool_size = 0;            ///< replicas advanced at once on the GPU (0: up to 1024)
    int threads = 0;
    double progress_every = 30;   ///< seconds between progress reports
    double wall_time = 0;         ///< seconds this run may take (0: no limit); see WallTimeBudget
    bool quiet = false;
    bool accept_build = false;    ///< continue a results file written by another build
    bool plan = false;            ///< print what the study will cost, run nothing
    int shard = 0;                ///< run only the replica indices r with r mod shards == shard
    int shards = 1;
};
int study_command(const StudyOptions& options);

struct MergeOptions {
    std::string out;
    std::vector<std::string> inputs;
    bool accept_build = false;  ///< inputs written by different builds
    bool overwrite = false;
};
int merge_command(const MergeOptions& options);

/// Sets the OpenMP thread count (0 keeps the default).
void set_threads(int threads);

}  // namespace hopper
