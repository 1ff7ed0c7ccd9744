#pragma once
// What the field-table tests give every particle in the extra field (tagged_field.hpp) and
// check that it still holds: a function of the id that no step changes.
#include <gtest/gtest.h>

#include "state/particle_store.hpp"

namespace hopper::test {

inline Real tag_value(int64_t id, int s) { return s == 0 ? 0.5 + id : -3.25 * id; }

inline void tag_particles(ParticleStore& p) {
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int s = 0; s < 2; ++s) p.tag[2 * i + s] = tag_value(p.id[i], s);
}

/// Every particle of `p` holds its tag; `what` names the path it travelled.
inline void expect_tagged(const ParticleStore& p, const char* what) {
    ASSERT_EQ(p.tag.size(), 2 * p.size()) << what;
    int wrong = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int s = 0; s < 2; ++s) wrong += p.tag[2 * i + s] != tag_value(p.id[i], s);
    EXPECT_EQ(wrong, 0) << what << ": particles whose tag did not travel with them";
}

}  // namespace hopper::test
