#pragma once
#include <cstdint>

#include "core/host_device.hpp"
#include "state/particle_fields.hpp"
#include "state/particle_store.hpp"

namespace hopper {

template <class T>
using ConstPointer = const T*;

/// Read-only particle fields as plain pointers, one per field of the list
/// (state/particle_fields.hpp), named as there: both backends' stores are SoA. A field the
/// scene does not hold (omega without friction) is null. `id` may be null where indices follow
/// particle id (then comparing indices compares ids); a store in another order (ghosts, cell
/// order) passes its ids.
struct ParticleView : ParticleFields<ConstPointer> {
    const int64_t* id = nullptr;

    /// Canonical orientation of a pair: the lower id is body a.
    HOPPER_HD bool first_of_pair(int64_t i, int64_t j) const { return id ? id[i] < id[j] : i < j; }
};

/// The view of a CPU store, with its ids or without (its indices follow id).
inline ParticleView view_of(const ParticleStore& p, bool with_ids) {
    ParticleView view;
    for_each_field([](const FieldInfo&, auto& to, const auto& from) { to = from.empty() ? nullptr : from.data(); },
                   view, p);
    view.id = with_ids ? p.id.data() : nullptr;
    return view;
}

}  // namespace hopper
