#pragma once
#include <cstdint>
#include <vector>

#include "state/particle_store.hpp"

namespace hopper {

/// The CPU backend's half list over a set of contact rows, derived from them at each rebuild:
/// the friction force loops (cpu/force_loops.hpp) compute each pair once with it and write its
/// history to both rows. mirror[k]: the pair's entry in the partner's row; pair_slot[k]: the
/// pair's slot in the list of pairs, numbered in row order of their body a (the lower index);
/// first_pair[i]: the slot of row i's first own pair (those are its last entries, in slot
/// order), size N + 1. Empty where the rows are not symmetric: every row then computes its
/// own entries.
struct HalfList {
    std::vector<int64_t> mirror;
    std::vector<int32_t> pair_slot;
    std::vector<int64_t> first_pair;
    int64_t pairs = 0;  ///< slots in use

    /// Whether every entry of `rows` has its mirror and its slot here.
    bool links(const ContactRows& rows) const {
        return first_pair.size() == rows.row_start.size() && pair_slot.size() == rows.partner.size();
    }
    /// The first of row i's own pairs (the entries whose partner is above i).
    int64_t own_begin(const ContactRows& rows, int64_t i) const {
        return rows.row_start[i + 1] - (first_pair[i + 1] - first_pair[i]);
    }
    void clear() {
        mirror.clear();
        pair_slot.clear();
        first_pair.clear();
        pairs = 0;
    }
};

/// The half list of `rows` (rows sorted by partner index, as build_contact_rows makes them),
/// into `half`; left empty where a pair is found in one row only or the entries exceed 32-bit
/// slots.
void link_half_list(const ContactRows& rows, HalfList& half);

}  // namespace hopper
