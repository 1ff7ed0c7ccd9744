#pragma once
#include <cuda_runtime_api.h>

#include <cstdint>
#include <exception>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cuda/device_buffer.hpp"
#include "cuda/engine_buffers.hpp"
#include "cuda/device_layout.hpp"
#include "model/sim_params.hpp"
#include "physics/particle_step.hpp"
#include "sim/backend.hpp"
#include "sim/pour.hpp"
#include "state/particle_fields.hpp"
#include "state/particle_record.hpp"
#include "state/particle_store.hpp"

namespace hopper::cuda {

struct DeviceView;  ///< the kernels' plain-pointer view of an engine (cuda/device_view.hpp)

/// Particles of R replica slots on one GPU, advanced together with the shared physics headers
/// (docs/architecture.md "Backend and replica pool interfaces"). Slot s holds the particles of one replica at indices
/// [s * capacity, (s + 1) * capacity); each rebuild sorts them by cell within that range (an id
/// array says who is where); cell keys carry the slot, so neighbour search never crosses
/// replicas, and each slot has its own funnel, stage rules and stage
/// state. The steps between host interactions are captured once as a CUDA graph; the
/// neighbour rebuild sits in it as a conditional node decided on the device (largest
/// displacement against skin/2), so nothing in the step loop waits for the host.
///
/// Two ways to drive it: host-driven slots (load/store/observe, the stage machine on the host:
/// the Backend interface) and device-driven slots (start_replica: the pour plan, the stage
/// machine and the clog detection on the device; the host reads a status block now and then).
template <class FS>
class DeviceEngine {
public:
    /// `shared`: what all slots have in common (time step, materials, particles per replica,
    /// cell grid extent). `check_every`: steps between device-side stage checks.
    DeviceEngine(const SimParams& shared, int slots, int64_t check_every);
    ~DeviceEngine();
    DeviceEngine(const DeviceEngine&) = delete;
    DeviceEngine& operator=(const DeviceEngine&) = delete;

    int slots() const { return m_slots; }
    int64_t capacity() const { return m_n; }

    void set_config(int slot, const SlotConfig& config);

    /// Host-driven slot: replaces its particles and rows (history kept by partner id), with
    /// forces as stored; `rebuild` = rebuild the rows now (loading many slots: only the last).
    /// With `owned` (a decomposition), particles with owned[i] == 0 become ghosts.
    void load_slot(int slot, const ParticleStore& p, const ContactRows& rows,
                   const StepCounters& counters, bool baffle_closed, bool rebuild = true,
                   const std::vector<uint8_t>* owned = nullptr);
    /// The slot's particles still in the simulation (kActive), in id order, with their rows;
    /// with `keep_ghost_partners`, entries whose partner is a ghost stay (partner index -1,
    /// known by id).
    void store_slot(int slot, ParticleStore& p, ContactRows& rows, bool keep_ghost_partners = false);
    /// Opening drops the slot's baffle histories.
    void set_baffle(int slot, bool closed);
    StepCounters counters(int slot);
    void set_counters(int slot, const StepCounters& counters);
    /// Totals over the slot's particles now (also runs the check reduction for every slot).
    Observation observe(int slot);

    /// Device-driven slot: the replica's whole pour plan enters the slot (the first batch
    /// active, the others pending) and its stage machine starts.
    void start_replica(int slot, const PourPlan& plan);
    /// Device-driven slot from a stored replica: its particles and rows (as load_slot) and
    /// its stage state, the pour complete (all `layers` batches in): a shared pack's opening.
    void continue_replica(int slot, const SimState& state, const StageState& stage, int64_t layers);
    /// Copies every slot's status block to `out` (waits for the device).
    void read_status(std::vector<SlotStatus>& out);

    /// Takes `steps` steps on every running slot. With device-driven slots `steps` is a
    /// multiple of check_every and every check_every steps the stage kernel runs.
    void advance(int64_t steps, bool device_checks);
    void synchronize();
    /// The stream all the engine's work goes to.
    cudaStream_t stream() const { return m_stream; }

    // Decomposition (one host-driven slot loaded with ghosts and never rebuilt on the device:
    // indices stay ids; the host decides the rebuilds and refreshes the ghosts between them).
    /// First half kick and drift; waits, and returns the step's exits and largest displacement.
    FirstHalfStep first_half_step();
    /// Forces and the second half kick.
    void second_half_step();
    /// out[k] = the refresh of particle idx[k] (device arrays).
    using Update = GhostUpdate<FS::kFriction>;
    void pack_ghosts(const int32_t* idx, int64_t count, Update* out);
    /// Ghost idx[k] takes in[k] (device arrays).
    void unpack_ghosts(const int32_t* idx, int64_t count, const Update* in);
    /// Bytes of device memory held.
    std::size_t device_bytes() const;

    /// The whole engine as named bytes: every device buffer but the scratch space and the
    /// buffers a rebuild writes before reading (cell keys, cell bounds), the current contact
    /// rows with their used entries only, and the host's exit count (waits for the device). An
    /// engine of the same shape that loads it continues bit for bit: a suspended replica pool
    /// resumes this way.
    using Image = std::vector<std::pair<std::string, std::vector<uint8_t>>>;
    void save_image(Image& out);
    /// Throws RunError when the image is of an engine of another shape.
    void load_image(const Image& in);

private:
    /// fn(name, buffer, role) for every device buffer (the particle fields kKept); the scratch
    /// space only `with_scratch`.
    template <class Self, class Fn>
    static void visit_buffers(Self& self, bool with_scratch, Fn&& fn);
    DeviceView view();
    void launch_rebuild_kernels();
    void launch_forces(const DeviceView& d);
    /// Slot `slot`'s id array back to id order (particles are uploaded by id).
    void reset_ids(int slot);
    /// The slot's particle fields in id order (planes of capacity values), and back.
    ParticleFields<HostArray> download_fields(int slot);
    void upload_fields(int slot, const ParticleFields<HostArray>& host);
    void abandon_capture(const std::exception& e);
    void capture_rebuild();
    cudaGraphExec_t chunk_graph(int64_t steps, bool checks);
    void launch_check_kernels();
    void run_direct(int64_t steps, bool checks);
    void rebuild_now();
    void check_flags();
    template <class T>
    void patch_status(int slot, std::size_t offset, const T& value);

    SimParams m_shared;
    int m_slots;
    int64_t m_n;      ///< particles per slot
    int64_t m_total;  ///< m_slots * m_n
    int64_t m_check_every;
    CellGridSpec m_grid;
    bool m_use_graphs = true;
    int m_lanes = 1;  ///< lanes per particle in the force kernel
    unsigned long long m_exits_seen = 0;  ///< Control::exits_total at the last first_half_step
    cudaStream_t m_stream = nullptr;

    /// Every field of the list (state/particle_fields.hpp), `width` planes of m_total values;
    /// those of FieldUse::kRotation only with friction. `active` holds a ParticleState.
    ParticleFields<DeviceBuffer> m_p;
    /// The other buffers (engine_buffers.hpp).
#define HOPPER_ENGINE_MEMBER(T, name, copies, role) Copies<DeviceBuffer<T>, copies> m_##name;
    HOPPER_ENGINE_BUFFERS(HOPPER_ENGINE_MEMBER)
#undef HOPPER_ENGINE_MEMBER
    std::vector<int64_t> m_id_order;  ///< 0 .. capacity-1 on the host (for reset_ids)
    std::size_t m_sort_temp_bytes = 0;
    int m_key_bits = 32;

    cudaGraph_t m_rebuild_graph = nullptr;
    cudaGraphExec_t m_rebuild_exec = nullptr;
    std::map<std::pair<int64_t, bool>, cudaGraphExec_t> m_chunks;
};

}  // namespace hopper::cuda
