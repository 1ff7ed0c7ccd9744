#pragma once
#include <cstdint>

#include "core/host_device.hpp"
#include "core/vec3.hpp"

namespace hopper {

/// Tangential-history slots of a particle's wall contacts, one per WallSlot (physics/walls.hpp).
constexpr int kWallSlots = 3;

/// Who needs a field: every scene, or only one with friction (spins, torques, wall histories).
enum class FieldUse : uint8_t { kAlways, kRotation };

/// What a field is to another rank's copy of the particle (a ghost): not sent, sent at each
/// rebuild, or sent at each rebuild and refreshed every step.
enum class FieldHalo : uint8_t { kNone, kRebuild, kEveryStep };

/// What a field is to the step: state (advanced by it), derived (recomputed from the state
/// each step, but kept: velocity Verlet's first half kick reads the last step's force) or
/// history (a contact memory, dropped when its contact opens).
enum class FieldRole : uint8_t { kState, kDerived, kHistory };

/// Every per-particle field, declared once: X(type, name, width, use, halo, role), the last
/// three naming a FieldUse, FieldHalo and FieldRole value; `width` values per particle (a wall
/// history has one per wall slot). The store (ParticleStore), the records a particle travels
/// in between ranks (state/particle_record.hpp), the checkpoint, and on the GPU every buffer,
/// its reorder into cell order, the slot transfers and the pool image are made from this
/// list: a new per-particle quantity is one line here. The id, the key of every record, is
/// not in the list.
#define HOPPER_PARTICLE_FIELDS(X)                                  \
    X(Vec3, position, 1, kAlways, kEveryStep, kState)              \
    X(Vec3, velocity, 1, kAlways, kEveryStep, kState)              \
    X(Vec3, force, 1, kAlways, kNone, kDerived)                    \
    X(Vec3, omega, 1, kRotation, kEveryStep, kState)               \
    X(Vec3, torque, 1, kRotation, kNone, kDerived)                 \
    X(Real, radius, 1, kAlways, kRebuild, kState)                  \
    X(Real, mass, 1, kAlways, kRebuild, kState)                    \
    X(uint8_t, active, 1, kAlways, kEveryStep, kState)             \
    X(uint8_t, exited, 1, kAlways, kNone, kState)                  \
    X(Vec3, wall_history, kWallSlots, kRotation, kNone, kHistory)  \
    HOPPER_EXTRA_PARTICLE_FIELDS(X)

/// A test build adds fields here (tests/CMakeLists.txt, test_field_table) to show that a
/// field declared once travels everywhere.
#ifndef HOPPER_EXTRA_PARTICLE_FIELDS
#define HOPPER_EXTRA_PARTICLE_FIELDS(X)
#endif

/// Present in a store with (or without) rotation.
HOPPER_HD constexpr bool field_present(FieldUse use, bool rotation) {
    return rotation || use == FieldUse::kAlways;
}

/// What the list says of one field, for code that handles every field alike.
struct FieldInfo {
    const char* name;
    int width;
    FieldUse use;
    FieldHalo halo;
    FieldRole role;
    bool present(bool rotation) const { return field_present(use, rotation); }
};

/// One member per field, each a Holder<T> (std::vector<T> in the store, T* in the GPU's
/// view, a device buffer in the GPU engine), named as in the list.
template <template <class> class Holder>
struct ParticleFields {
#define HOPPER_FIELD_MEMBER(T, name, width, use, halo, role) Holder<T> name;
    HOPPER_PARTICLE_FIELDS(HOPPER_FIELD_MEMBER)
#undef HOPPER_FIELD_MEMBER
};

/// fn(info, a.name, b.name, ...) for every field of one or more ParticleFields (of any
/// holders), in the list's order.
template <class Fn, class... Fields>
void for_each_field(Fn&& fn, Fields&... fields) {
#define HOPPER_FIELD_VISIT(T, name, width, use, halo, role) \
    fn(FieldInfo{#name, width, FieldUse::use, FieldHalo::halo, FieldRole::role}, fields.name...);
    HOPPER_PARTICLE_FIELDS(HOPPER_FIELD_VISIT)
#undef HOPPER_FIELD_VISIT
}

}  // namespace hopper
