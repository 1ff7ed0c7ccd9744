#pragma once
#include <cstdint>
#include <vector>

#include "core/simd_real.hpp"
#include "physics/particle_forces.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// The share of one pair that both of its rows read, one cache line: the force on body a (b
/// feels the opposite) and the torques' factors (PairForce): body k's torque is
/// arm_k * (n x F_t), multiplied in the force scalar by the row that reads it.
struct alignas(64) PairShare {
    Vec3 force_on_a;
    Vec3 n_cross_ft;
    Real arm_a = 0, arm_b = 0;
};

/// A touching pair waiting for its lane: bodies a < b, the entry of b in a's row and the
/// pair's tangential history.
struct PendingPair {
    int32_t a, b;
    int64_t own;
    Vec3 history;  ///< the copy its computation starts from (a's, or b's where a gets no forces)
};

/// Where a pair's results go: its history copies (entry own in a's row, mirror[own] in b's),
/// its slot in `pairs` (a's own pairs are the last entries of its row, in slot order), and
/// which of its rows get forces here (a glued body or a ghost gets none; each copy a row uses
/// is written).
struct PairTargets {
    Vec3* history;
    const int64_t* mirror;
    const int64_t* row_start;
    const int64_t* first_pair;
    PairShare* pairs;
    const uint8_t* gets;  ///< per particle: 1 where it gets forces here (moving, not a ghost)
    bool all_get;         ///< every particle gets forces

    bool gets_forces(int64_t i) const { return gets[i] != 0; }
    int64_t slot(int64_t a, int64_t own) const { return own - row_start[a + 1] + first_pair[a + 1]; }
};

/// The pairs of rows [begin, end) (each in its body a's row, ContactRows::first_pair): every
/// pair gets the zeros of an open one, and the touching ones queue up, with the history they
/// start from, for their lanes to overwrite those. Queueing has no branch on touching (which
/// no predictor guesses); the queue is evaluated after each row while it holds a full set of
/// lanes, so a pair's data are still in cache when its lane runs.
/// The lane evaluation is compiled for AVX2 and for plain x86-64, the processor's choosing one at
/// load time; both give the same bits.
void pairs_in_lanes(const ForceParams& fp, const ParticleView& view, const ContactRows& rows,
                    const PairTargets& to, int64_t begin, int64_t end, std::vector<PendingPair>& queue);

}  // namespace hopper
