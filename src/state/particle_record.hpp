#pragma once
#include <cstdint>
#include <cstring>

#include "core/host_device.hpp"
#include "state/particle_fields.hpp"
#include "state/particle_store.hpp"

namespace hopper {

/// Everything an owned particle carries when it changes rank or is gathered to rank 0: its id,
/// every field of the list (those of FieldUse::kRotation are zeros without rotation) and the
/// length of its contact row, whose entries travel apart.
struct ParticleRecord {
    int64_t id;
#define HOPPER_RECORD_MEMBER(T, name, width, use, halo, role) T name[width];
    HOPPER_PARTICLE_FIELDS(HOPPER_RECORD_MEMBER)
#undef HOPPER_RECORD_MEMBER
    int32_t row_length;
};

/// One entry of a particle's contact row: the partner and the pair's history.
struct RowEntry {
    int64_t partner_id;
    Vec3 history;
};

/// Particle i of a store as a record (row_length 0).
inline ParticleRecord pack_particle(const ParticleStore& p, std::size_t i) {
    ParticleRecord r{};
    r.id = p.id[i];
#define HOPPER_RECORD_PACK(T, name, width, use, halo, role) \
    if (field_present(FieldUse::use, p.rotation))           \
        for (int s = 0; s < width; ++s) r.name[s] = p.name[i * width + s];
    HOPPER_PARTICLE_FIELDS(HOPPER_RECORD_PACK)
#undef HOPPER_RECORD_PACK
    return r;
}

/// Appends a record to a store (the inverse of pack_particle).
inline void append_particle(ParticleStore& p, const ParticleRecord& r) {
    p.id.push_back(r.id);
#define HOPPER_RECORD_APPEND(T, name, width, use, halo, role) \
    if (field_present(FieldUse::use, p.rotation)) p.name.insert(p.name.end(), r.name, r.name + width);
    HOPPER_PARTICLE_FIELDS(HOPPER_RECORD_APPEND)
#undef HOPPER_RECORD_APPEND
}

// ---- what a ghost receives: the fields of FieldHalo kRebuild and kEveryStep -----------------

/// Bytes of the fields a ghost receives with halo >= `least` (present with `rotation`).
HOPPER_HD constexpr std::size_t halo_bytes(bool rotation, FieldHalo least) {
    std::size_t b = 0;
#define HOPPER_HALO_SUM(T, name, width, use, halo, role) \
    if (field_present(FieldUse::use, rotation) && FieldHalo::halo >= least) b += sizeof(T) * width;
    HOPPER_PARTICLE_FIELDS(HOPPER_HALO_SUM)
#undef HOPPER_HALO_SUM
    return b;
}

/// Those fields of one particle, packed in the list's order: HaloRecord<r, kEveryStep> is the
/// refresh a ghost takes every step (GhostUpdate), HaloRecord<r, kRebuild> what it is made of
/// at a rebuild (GhostRecord).
template <bool kRotation, FieldHalo kLeast>
struct HaloRecord {
    uint8_t bytes[halo_bytes(kRotation, kLeast)];
};

/// Value s of particle i of a field: particle-major (a ParticleStore: plane_stride 0) or in
/// planes of plane_stride values (the GPU's buffers).
HOPPER_HD inline std::size_t field_index(std::size_t i, int s, int width, std::size_t plane_stride) {
    return plane_stride ? s * plane_stride + i : i * width + s;
}

// Called with host-only containers (a ParticleStore) from host code as well: nvcc is told not
// to check such an instantiation for device use.
#if defined(__CUDACC__)
#define HOPPER_HD_TEMPLATE _Pragma("nv_exec_check_disable")
#else
#define HOPPER_HD_TEMPLATE
#endif

/// Copies particle i's fields of a HaloRecord out of `f` (any ParticleFields whose members
/// index like arrays) into `out`.
HOPPER_HD_TEMPLATE
template <bool kRotation, FieldHalo kLeast, class Fields>
HOPPER_HD void pack_halo(const Fields& f, std::size_t i, std::size_t plane_stride,
                         HaloRecord<kRotation, kLeast>& out) {
    uint8_t* at = out.bytes;
#define HOPPER_HALO_PACK(T, name, width, use, halo, role)                                 \
    if (field_present(FieldUse::use, kRotation) && FieldHalo::halo >= kLeast)             \
        for (int s = 0; s < width; ++s, at += sizeof(T))                                  \
            ::memcpy(at, &f.name[field_index(i, s, width, plane_stride)], sizeof(T));
    HOPPER_PARTICLE_FIELDS(HOPPER_HALO_PACK)
#undef HOPPER_HALO_PACK
}

/// The inverse of pack_halo: the record's fields into particle i of `f`.
HOPPER_HD_TEMPLATE
template <bool kRotation, FieldHalo kLeast, class Fields>
HOPPER_HD void unpack_halo(const HaloRecord<kRotation, kLeast>& in, Fields& f, std::size_t i,
                           std::size_t plane_stride) {
    const uint8_t* at = in.bytes;
#define HOPPER_HALO_UNPACK(T, name, width, use, halo, role)                               \
    if (field_present(FieldUse::use, kRotation) && FieldHalo::halo >= kLeast)             \
        for (int s = 0; s < width; ++s, at += sizeof(T))                                  \
            ::memcpy(&f.name[field_index(i, s, width, plane_stride)], at, sizeof(T));
    HOPPER_PARTICLE_FIELDS(HOPPER_HALO_UNPACK)
#undef HOPPER_HALO_UNPACK
}

/// The per-step refresh of a ghost (the rest does not change between rebuilds).
template <bool kRotation>
using GhostUpdate = HaloRecord<kRotation, FieldHalo::kEveryStep>;

/// A ghost as sent at a rebuild: its id and what the force loop reads of it.
template <bool kRotation>
struct GhostRecord {
    int64_t id;
    HaloRecord<kRotation, FieldHalo::kRebuild> fields;
};

}  // namespace hopper
