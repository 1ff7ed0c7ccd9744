#pragma once
#include <string>

#include "core/vec3.hpp"
#include "sim/observation.hpp"

namespace hopper {

/// The limit a run's totals break, if any (the watchdog, docs/model.md §7): a contact deeper
/// than kMaxOverlapRatio of a radius, or a runaway (a NaN or infinite value, a particle outside
/// the funnel wall, or one faster than the speed limit). The CPU's ReplicaRun and the GPU's
/// replica pool judge their totals with this one rule.
enum class Breach { kNone, kOverlap, kRunaway };

Breach breached_limit(const Observation& totals, Real speed_limit);

/// What broke and what to do, one sentence for an error that names where and when before it.
std::string breach_message(Breach breach, const Observation& totals, Real speed_limit);

}  // namespace hopper
