// Wall distances, normals and the orifice rim (physics/walls.hpp, docs/model.md §5).
#include <gtest/gtest.h>

#include <cmath>

#include "physics/walls.hpp"

using namespace hopper;

namespace {
FunnelGeometry funnel(Real theta_deg) {
    FunnelGeometry g;
    g.orifice_radius = 1.5e-3;
    g.cylinder_radius = 7.5e-3;
    const Real t = theta_deg * M_PI / 180;
    g.cone_sin = std::sin(t);
    g.cone_cos = std::cos(t);
    g.cone_length = (g.cylinder_radius - g.orifice_radius) / g.cone_cos;
    g.cone_top_z = (g.cylinder_radius - g.orifice_radius) * std::tan(t);
    return g;
}
constexpr Real R = 5e-4;
void expect_unit(Vec3 n) { EXPECT_NEAR(norm(n), 1, 1e-14); }
}  // namespace

TEST(Walls, CylinderDistanceAndInwardNormal) {
    const FunnelGeometry g = funnel(0);
    const WallContact c = cylinder_contact(g, {7.2e-3 * std::cos(0.3), 7.2e-3 * std::sin(0.3), 5e-3}, R);
    ASSERT_TRUE(c.touching);
    EXPECT_NEAR(c.distance, 0.3e-3, 1e-15);
    EXPECT_NEAR(c.normal.x, -std::cos(0.3), 1e-14);
    EXPECT_NEAR(c.normal.y, -std::sin(0.3), 1e-14);
    EXPECT_EQ(c.normal.z, 0);
    EXPECT_FALSE(cylinder_contact(g, {6.9e-3, 0, 5e-3}, R).touching);  // 0.6 mm from the wall
}

TEST(Walls, FlatBottomOnlyOutsideTheOrifice) {
    const FunnelGeometry g = funnel(0);
    const WallContact c = flat_bottom_contact(g, {3e-3, 1e-3, 4e-4}, R);
    ASSERT_TRUE(c.touching);
    EXPECT_NEAR(c.distance, 4e-4, 1e-16);
    EXPECT_EQ(c.normal.z, 1);
    EXPECT_FALSE(flat_bottom_contact(g, {1e-3, 0, 4e-4}, R).touching);  // above the hole
}

TEST(Walls, ConeDistanceNormalAndExtent) {
    const Real theta = 30;
    const FunnelGeometry g = funnel(theta);
    // a point at distance 0.4 mm along the inward normal from the face point at s = 2 mm
    const Real t = theta * M_PI / 180, s = 2e-3, h = 4e-4;
    const Real rho = g.orifice_radius + s * std::cos(t) - h * std::sin(t);
    const Real z = s * std::sin(t) + h * std::cos(t);
    const WallContact c = cone_contact(g, {0, rho, z}, R);
    ASSERT_TRUE(c.touching);
    EXPECT_NEAR(c.distance, h, 1e-15);
    expect_unit(c.normal);
    EXPECT_NEAR(c.normal.y, -std::sin(t), 1e-14);
    EXPECT_NEAR(c.normal.z, std::cos(t), 1e-14);
    // beyond the junction the cylinder takes over; below the rim the rim edge does
    const Real s_top = g.cone_length + 1e-4;
    EXPECT_FALSE(cone_contact(g, {g.orifice_radius + s_top * std::cos(t) - h * std::sin(t), 0,
                                  s_top * std::sin(t) + h * std::cos(t)}, R).touching);
    EXPECT_FALSE(cone_contact(g, {g.orifice_radius - 2e-4, 0, 1e-4}, R).touching);
}

TEST(Walls, ZeroAngleConeIsTheFlatBottom) {
    const FunnelGeometry g = funnel(0);
    for (Real x : {1.6e-3, 3e-3, 7e-3}) {
        const WallContact a = cone_contact(g, {x, 0, 3e-4}, R), b = flat_bottom_contact(g, {x, 0, 3e-4}, R);
        ASSERT_EQ(a.touching, b.touching);
        EXPECT_NEAR(a.distance, b.distance, 1e-18);
        EXPECT_NEAR(a.normal.z, b.normal.z, 1e-15);
    }
}

TEST(Walls, RimEdgeDistanceAndNormalPointToTheCentre) {
    const FunnelGeometry g = funnel(0);
    const Vec3 p{g.orifice_radius - 3e-4, 0, 2e-4};  // over the hole, near the edge
    const WallContact c = rim_contact(g, p, R);
    ASSERT_TRUE(c.touching);
    EXPECT_NEAR(c.distance, std::hypot(3e-4, 2e-4), 1e-16);
    expect_unit(c.normal);
    EXPECT_NEAR(c.normal.x, -3e-4 / c.distance, 1e-14);
    EXPECT_NEAR(c.normal.z, 2e-4 / c.distance, 1e-14);
    EXPECT_FALSE(rim_contact(g, {g.orifice_radius + 3e-4, 0, 2e-4}, R).touching);  // face side
}

TEST(Walls, FaceAndRimJoinContinuously) {
    // moving a particle across s = 0 (the rim) changes the contact from face to edge with no
    // jump in distance or normal, for the flat bottom and for a cone
    for (const Real theta : {0.0, 30.0, 60.0}) {
        const FunnelGeometry g = funnel(theta);
        const Real t = theta * M_PI / 180, h = 3e-4;
        auto at = [&](Real s) {  // centre at height h along the face normal from the foot s
            return Vec3{g.orifice_radius + s * std::cos(t) - h * std::sin(t), 0, s * std::sin(t) + h * std::cos(t)};
        };
        const Real eps = 1e-12;
        const WallContact edge = rim_contact(g, at(-eps), R);
        const WallContact face = theta == 0 ? flat_bottom_contact(g, at(eps), R) : cone_contact(g, at(eps), R);
        ASSERT_TRUE(edge.touching);
        ASSERT_TRUE(face.touching);
        EXPECT_NEAR(edge.distance, face.distance, 1e-11);
        EXPECT_NEAR(edge.normal.x, face.normal.x, 1e-8);
        EXPECT_NEAR(edge.normal.z, face.normal.z, 1e-8);
        // and never both at once
        EXPECT_FALSE(rim_contact(g, at(eps), R).touching);
    }
}

TEST(Walls, ClosedBaffleMakesTheFlatBottomOnePlane) {
    const FunnelGeometry g = funnel(0);
    // over the orifice, on the rim circle and over the floor: one plane contact, at the
    // centre's height, and no rim edge (it is covered)
    for (const Real x : {0.0, g.orifice_radius - 3e-4, g.orifice_radius, 3e-3}) {
        const WallContact c = bottom_contact<false>(g, Vec3{x, 0, 4.5e-4}, R, true);
        ASSERT_TRUE(c.touching) << x;
        EXPECT_EQ(c.distance, 4.5e-4);
        EXPECT_EQ(c.normal.z, 1);
        EXPECT_FALSE(baffle_contact<false>(g, Vec3{x, 0, 4.5e-4}, R, true).touching) << x;
    }
    // open: the floor ends at the rim circle and the rim edge takes over
    const Vec3 near_rim{g.orifice_radius - 3e-4, 0, 2e-4};
    const WallContact open = bottom_contact<false>(g, near_rim, R, false);
    ASSERT_TRUE(open.touching);
    EXPECT_NEAR(open.distance, std::hypot(3e-4, 2e-4), 1e-16);
    EXPECT_FALSE(bottom_contact<false>(g, Vec3{0, 0, 4.5e-4}, R, false).touching);
    EXPECT_FALSE(bottom_contact<false>(g, Vec3{0, 0, 6e-4}, R, true).touching);
}

TEST(Walls, ClosedBaffleOnAConeIsTheOrificeDisc) {
    const Real theta = 30, t = theta * M_PI / 180;
    const FunnelGeometry g = funnel(theta);
    // inside the orifice: the disc, at the centre's height
    const WallContact disc = baffle_contact<true>(g, Vec3{1e-3, 0, 4e-4}, R, true);
    ASSERT_TRUE(disc.touching);
    EXPECT_EQ(disc.distance, 4e-4);
    EXPECT_EQ(disc.normal.z, 1);
    EXPECT_FALSE(baffle_contact<true>(g, Vec3{1e-3, 0, 4e-4}, R, false).touching);  // opened
    // on the face just outside the rim circle: the face only, although the centre is less
    // than R above the orifice plane (the disc ends at the rim)
    const Vec3 on_face{g.orifice_radius + 3e-4 * std::cos(t) - 4e-4 * std::sin(t), 0,
                       3e-4 * std::sin(t) + 4e-4 * std::cos(t)};
    ASSERT_GT(std::hypot(on_face.x, on_face.y), g.orifice_radius);
    ASSERT_LT(on_face.z, R);
    EXPECT_TRUE(bottom_contact<true>(g, on_face, R, true).touching);
    EXPECT_FALSE(baffle_contact<true>(g, on_face, R, true).touching);
    // the corner: a centre R from both the disc and the face touches both; the rim is covered
    const Real rho = g.orifice_radius - 0.9 * R * std::tan(t / 2);
    const Vec3 corner{rho, 0, 0.9 * R};
    EXPECT_TRUE(baffle_contact<true>(g, corner, R, true).touching);
    EXPECT_TRUE(cone_contact(g, corner, R).touching);
    const Vec3 below_face{g.orifice_radius - 3e-4, 0, 2e-4};  // foot off the face: rim side
    EXPECT_FALSE(bottom_contact<true>(g, below_face, R, true).touching);
    EXPECT_TRUE(bottom_contact<true>(g, below_face, R, false).touching);
}

TEST(Walls, OpeningClearsOnlyTheBafflesHistorySlot) {
    const FunnelGeometry g = funnel(0);
    EXPECT_EQ(baffle_history_slot<false>(g, Vec3{1e-3, 0, 4e-4}), kWallBottom);  // over the orifice
    EXPECT_EQ(baffle_history_slot<false>(g, Vec3{g.orifice_radius, 0, 4e-4}), -1);  // on the floor
    EXPECT_EQ(baffle_history_slot<false>(g, Vec3{3e-3, 0, 4e-4}), -1);
    EXPECT_EQ(baffle_history_slot<true>(funnel(30), Vec3{3e-3, 0, 4e-4}), kWallBaffle);
}
