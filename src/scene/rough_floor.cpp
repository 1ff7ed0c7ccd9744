#include "scene/rough_floor.hpp"

#include <cmath>

namespace hopper {

namespace {
constexpr Real kWallGap = 1e-3;  // clearance from the cylinder, in diameters
}

std::vector<Vec3> rough_floor_sites(const SceneDesc& s) {
    std::vector<Vec3> sites;
    if (!s.rough_floor) return sites;
    const Real d = s.diameter, r = s.radius();
    const Real outer = s.funnel_diameter / 2 - r - kWallGap * d;  // largest centre radius
    const Real inner = s.orifice_diameter / 2 + r;                  // smallest: off the opening
    const Real row = d * std::sqrt(Real(3)) / 2;                    // hexagonal rows
    const int rows = static_cast<int>(std::ceil(outer / row));
    const int cols = static_cast<int>(std::ceil(outer / d)) + 1;  // the half-shift included
    for (int j = -rows; j <= rows; ++j) {
        const Real y = j * row, shift = (j % 2 != 0) ? d / 2 : 0;
        for (int i = -cols; i <= cols; ++i) {
            const Real x = i * d + shift;
            const Real rho = std::hypot(x, y);
            if (rho <= outer && rho >= inner) sites.push_back({x, y, r});
        }
    }
    return sites;
}

Real floor_top(const SceneDesc& s) { return s.rough_floor ? s.diameter : 0; }

}  // namespace hopper
