#pragma once
#include <hdf5.h>

#include <string>

#include "io/discharge_curve.hpp"
#include "scene/scene.hpp"
#include "sim/backend.hpp"
#include "sim/pool_image.hpp"
#include "sim/replica_run.hpp"

namespace hopper {

/// A checkpoint holds everything needed to continue a replica bit for bit: every particle
/// field (forces and torques included, since the next half kick uses them), the contact rows
/// with their tangential histories keyed by partner id, the wall histories, the stage state
/// and counters, and the scene text (the seed, the RNG key, is part of it). It is written to
/// a temporary file and renamed, so a crash never leaves a half-written checkpoint behind.
/// A single run's discharge curve so far goes with it (read_checkpoint gets it back).
void write_checkpoint(const std::string& path, const SceneDesc& scene, const StageState& stage,
                      const SimState& state, const DischargeCurve* curve = nullptr);

using Checkpoint = ReplicaSnapshot;

/// Reads a checkpoint written for this scene; refuses one written for another scene. With
/// `curve`, also the discharge curve it holds (empty for an older checkpoint without one).
Checkpoint read_checkpoint(const std::string& path, const SceneDesc& scene,
                           DischargeCurve* curve = nullptr);

/// A replica's stage state and particles under an HDF5 file or group (a checkpoint's body; a
/// suspended CPU pool keeps its replica this way too). `where` names it in errors.
void write_replica_snapshot(hid_t group, const ReplicaSnapshot& snapshot);
ReplicaSnapshot read_replica_snapshot(hid_t group, const std::string& where);

}  // namespace hopper
