#pragma once
#include <string>

#include "scene/scene.hpp"

namespace hopper {

/// Can the scene's precision mode resolve its overlaps? The overlap is computed from positions
/// held in the mode's state scalar, so it is known only to the spacing of representable
/// positions at the scene's size; compare it with the overlaps of docs/model.md §6.
struct PrecisionAnalysis {
    Precision mode = Precision::Double;
    Real extent = 0;               ///< largest coordinate magnitude in the funnel frame [m]
    Real position_resolution = 0;  ///< spacing of the state scalar's values at `extent` [m]
    Real static_overlap = 0;       ///< pp overlap of a contact carrying one particle's weight [m]
    Real slow_impact_overlap = 0;  ///< pp delta_max of a kSlowImpact impact [m]

    /// Hertz F ~ dn^(3/2): an overlap known to one resolution unit in 100 gives its force to
    /// 1.5 %; fewer units make that contact's force noise.
    static constexpr Real kResolvedUnits = 100;
    static constexpr Real kSlowImpact = 0.05;  ///< [m/s], the slowest impact of docs/model.md §6

    Real static_units() const { return static_overlap / position_resolution; }
    Real impact_units() const { return slow_impact_overlap / position_resolution; }
    bool resolved() const { return static_units() >= kResolvedUnits && impact_units() >= kResolvedUnits; }
};

PrecisionAnalysis analyse_precision(const SceneDesc& scene);

/// One line for `hopper info`: the resolution and the overlaps it must resolve.
std::string describe_precision(const PrecisionAnalysis& a);

/// The start-up warning of a mode that cannot resolve the overlaps (empty when it can).
std::string precision_warning(const SceneDesc& scene);

}  // namespace hopper
