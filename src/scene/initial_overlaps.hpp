#pragma once
#include <cstdint>
#include <string>

#include "scene/scene.hpp"

namespace hopper {

/// How the given particles of a scene (pour.mode given or file) overlap each other, the walls
/// with the baffle closed, and a rough floor's glued spheres. A pack settled by any DEM code
/// has contacts overlapping by nanometres: overlaps up to the scene's
/// pour.overlap_tolerance are accepted as initial contacts (with zero tangential history) and
/// summarised here; check_initial_overlaps refuses anything deeper.
struct InitialOverlaps {
    int64_t pairs = 0;        ///< particle pairs that overlap
    Real deepest_pair = 0;    ///< their largest overlap [m]
    int64_t walls = 0;        ///< particle-wall (or glued sphere) contacts that overlap
    Real deepest_wall = 0;    ///< [m]

    /// "N contacts overlap by up to x d, M wall contacts by up to y d (accepted: at most z d)".
    std::string describe(const SceneDesc& s) const;
};

/// Checks every given particle in O(N) (a cell grid): SceneError at `line` (the scene line
/// that gave them) naming up to five offenders with their ids and positions when a centre lies
/// outside the funnel or an overlap exceeds pour.overlap_tolerance.
InitialOverlaps check_initial_overlaps(const SceneDesc& s, int line);

}  // namespace hopper
