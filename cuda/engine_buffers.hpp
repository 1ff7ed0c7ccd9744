#pragma once
// The DeviceEngine's buffers besides the particle fields, declared once.
#include <cstdint>
#include <type_traits>

#include "core/vec3.hpp"
#include "cuda/device_layout.hpp"

namespace hopper::cuda {

/// What a buffer is to the engine's saved image (DeviceEngine::save_image).
enum class BufferRole : uint8_t {
    kKept,     ///< kept whole
    kRows,     ///< the double-buffered contact rows: the current one's used entries are kept
    kRebuilt,  ///< written by every rebuild before it is read: not kept
    kScratch,  ///< working space within a step or a rebuild: not kept
};

/// X(type, name, copies, role): each a member m_<name> of the engine (an array of two for the
/// double-buffered rows) and a pointer <name> of the kernels' DeviceView; the image names it
/// by `name` (and the copy's index). The reorder's scratch holds one plane of the largest
/// particle field; the sort's is cub's.
#define HOPPER_ENGINE_BUFFERS(X)                                                        \
    X(Vec3, ref, 1, kKept)        /* positions at the last rebuild */                   \
    X(int32_t, partner, 2, kRows) /* the rows' partners, kMaxRow padded per particle */ \
    X(int32_t, count, 2, kRows)   /* each row's entries */                              \
    X(Vec3, history, 2, kRows)    /* the rows' tangential histories (friction) */       \
    X(uint32_t, key, 1, kRebuilt) /* cell key of each position */                       \
    X(int32_t, idx, 1, kRebuilt)  /* 0 .. P-1, sorted along with the keys */            \
    X(int32_t, cell_start, 1, kRebuilt)                                                 \
    X(int32_t, cell_end, 1, kRebuilt)                                                   \
    X(int64_t, id, 1, kKept) /* slot-local particle id at each position */              \
    X(SlotConfig, config, 1, kKept)                                                     \
    X(SlotStatus, status, 1, kKept)                                                     \
    X(SlotAccum, accum, 1, kKept)                                                       \
    X(Control, control, 1, kKept)                                                       \
    X(int64_t, layer_end, 1, kKept) /* per slot, the end of each pour batch */          \
    X(uint32_t, key_sorted, 1, kScratch)                                                \
    X(int32_t, idx_sorted, 1, kScratch)                                                 \
    X(int64_t, id_old, 1, kScratch) /* the ids before the reorder */                    \
    X(unsigned char, scratch, 1, kScratch)                                              \
    X(unsigned char, sort_temp, 1, kScratch)

/// A buffer of the list held `copies` times: one holder, or an array of them.
template <class Holder, int kCopies>
using Copies = std::conditional_t<kCopies == 1, Holder, Holder[kCopies]>;

}  // namespace hopper::cuda
