#pragma once
#include <vector>

#include "state/particle_store.hpp"

namespace hopper {

/// Builds the contact rows of all active particles with a uniform cell list (cell size =
/// 2 r_max + skin): partners j != i with |x_i - x_j| < r_i + r_j + skin, sorted by partner id.
/// The history of each pair is carried over from old_rows by partner id (a new pair starts
/// from zero); old_of_new maps a particle's index to its index in old_rows (-1: new particle).
void build_contact_rows(const ParticleStore& particles, Real skin, Real max_radius,
                        const ContactRows& old_rows, const std::vector<int32_t>& old_of_new,
                        bool with_history, ContactRows& rows);

}  // namespace hopper
