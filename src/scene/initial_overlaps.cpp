#include "scene/initial_overlaps.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "core/error.hpp"
#include "physics/walls.hpp"
#include "scene/funnel_shape.hpp"
#include "scene/rough_floor.hpp"

namespace hopper {

namespace {

/// The given particle's name in messages: its id in the file, or its index in the list.
std::string name_of(const SceneDesc& s, std::size_t k) {
    const GivenParticle& p = s.given[k];
    return p.source_id >= 0 ? fmt::format("id {}", p.source_id) : fmt::format("particle {} (line {})", k, p.line);
}

std::string at(Vec3 x) { return fmt::format("({:.6g}, {:.6g}, {:.6g}) m", x.x, x.y, x.z); }

/// The deepest wall overlap of a sphere whose centre is inside the funnel, baffle closed.
Real wall_overlap(const SceneDesc& s, const FunnelGeometry& g, Vec3 x, Real r) {
    const WallContact walls[] = {
        cylinder_contact(g, x, r),
        s.has_cone() ? bottom_contact<true>(g, x, r, true) : bottom_contact<false>(g, x, r, true),
        s.has_cone() ? baffle_contact<true>(g, x, r, true) : baffle_contact<false>(g, x, r, true)};
    Real deepest = 0;
    for (const WallContact& c : walls)
        if (c.touching) deepest = std::max(deepest, r - c.distance);
    return deepest;
}

/// Cells of a uniform grid, keyed by packed integer coordinates.
struct Grid {
    Real cell;
    std::unordered_map<int64_t, std::vector<int64_t>> cells;  // index >= 0: given; < 0: floor site

    static int64_t key(int64_t i, int64_t j, int64_t k) {
        return ((i + (1 << 20)) << 42) | ((j + (1 << 20)) << 21) | (k + (1 << 20));
    }
    int64_t coord(Real v) const { return static_cast<int64_t>(std::floor(v / cell)); }
    void add(Vec3 x, int64_t index) { cells[key(coord(x.x), coord(x.y), coord(x.z))].push_back(index); }
    template <class Fn>
    void near(Vec3 x, Fn&& fn) const {
        const int64_t i = coord(x.x), j = coord(x.y), k = coord(x.z);
        for (int64_t a = i - 1; a <= i + 1; ++a)
            for (int64_t b = j - 1; b <= j + 1; ++b)
                for (int64_t c = k - 1; c <= k + 1; ++c)
                    if (const auto it = cells.find(key(a, b, c)); it != cells.end())
                        for (const int64_t q : it->second) fn(q);
    }
};

}  // namespace

std::string InitialOverlaps::describe(const SceneDesc& s) const {
    const Real d = s.diameter;
    return fmt::format("{} particle contacts overlap by up to {:.3g} d, {} wall contacts by up to {:.3g} d "
                       "(accepted as initial contacts up to pour.overlap_tolerance = {:.3g} d)",
                       pairs, deepest_pair / d, walls, deepest_wall / d, s.overlap_tolerance / d);
}

InitialOverlaps check_initial_overlaps(const SceneDesc& s, int line) {
    const FunnelShape shape = funnel_shape(s);
    const FunnelGeometry g = funnel_geometry(s);
    const std::vector<Vec3> floor = rough_floor_sites(s);
    const Real tol = s.overlap_tolerance;
    InitialOverlaps out;
    std::vector<std::string> refused, outside;
    int first_line = line;  // a given list's offending line, or the line naming the file
    auto note = [&](std::vector<std::string>& list, std::size_t k, const std::string& what) {
        if (refused.empty() && outside.empty() && s.given[k].source_id < 0) first_line = s.given[k].line;
        if (list.size() < 5) list.push_back(what);
        else if (list.size() == 5) list.push_back("...");
    };
    auto refuse = [&](std::size_t k, const std::string& what) { note(refused, k, what); };
    Real largest = s.radius();
    for (std::size_t k = 0; k < s.given.size(); ++k) largest = std::max(largest, s.given_radius(k));
    Grid grid{2 * largest + tol, {}};
    for (std::size_t k = 0; k < s.given.size(); ++k) grid.add(s.given[k].position, static_cast<int64_t>(k));
    for (std::size_t f = 0; f < floor.size(); ++f) grid.add(floor[f], -1 - static_cast<int64_t>(f));

    for (std::size_t k = 0; k < s.given.size(); ++k) {  // each pair found by its later particle
        const Vec3 x = s.given[k].position;
        const Real r = s.given_radius(k);
        if (!shape.contains(x, 0)) {
            note(outside, k, fmt::format("{} at {}", name_of(s, k), at(x)));
            continue;
        }
        const Real wall = wall_overlap(s, g, x, r);
        if (wall > 0) {
            ++out.walls;
            out.deepest_wall = std::max(out.deepest_wall, wall);
            if (wall > tol)
                refuse(k, fmt::format("{} at {} overlaps a wall by {:.3g} d", name_of(s, k), at(x), wall / s.diameter));
        }
        grid.near(x, [&](int64_t q) {
            if (q >= static_cast<int64_t>(k)) return;  // each pair once
            const Vec3 y = q >= 0 ? s.given[q].position : floor[-1 - q];
            const Real rq = q >= 0 ? s.given_radius(q) : s.radius();
            const Real dn = r + rq - norm(x - y);
            if (dn <= 0) return;
            if (q >= 0) {
                ++out.pairs;
                out.deepest_pair = std::max(out.deepest_pair, dn);
            } else {
                ++out.walls;
                out.deepest_wall = std::max(out.deepest_wall, dn);
            }
            if (dn > tol)
                refuse(k, fmt::format("{} at {} overlaps {} at {} by {:.3g} d", name_of(s, k), at(x),
                                      q >= 0 ? name_of(s, q) : "a sphere of the rough floor", at(y), dn / s.diameter));
        });
    }
    if (!outside.empty()) {  // no tolerance helps: the file's frame or units are not the funnel's
        std::string list;
        for (const std::string& o : outside) list += "\n  " + o;
        throw SceneError(s.path, first_line,
                         fmt::format("particles whose centres lie outside the funnel:{}\nthe funnel's frame "
                                     "has its axis along z and the orifice plane at z = 0; {}", list,
                                     s.pour_file.empty() ? "move the particles"
                                                         : "check the file's units (pour.units) and shift it "
                                                           "with pour.offset"));
    }
    if (!refused.empty()) {
        std::string list;
        for (const std::string& r : refused) list += "\n  " + r;
        throw SceneError(s.path, first_line,
                         fmt::format("the initial particles overlap more than pour.overlap_tolerance = {:.3g} d "
                                     "allows:{}\nraise the tolerance if these are a settled pack's contacts, "
                                     "or move the particles", tol / s.diameter, list));
    }
    return out;
}

}  // namespace hopper
