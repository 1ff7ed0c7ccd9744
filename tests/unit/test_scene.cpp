// Scene loading: lengths with units, defaults, and every kind of bad input with file:line.
#include <gtest/gtest.h>

#include "model/sim_params.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "physics/timestep.hpp"
#include "scene/scene.hpp"
#include "scene/timestep_analysis.hpp"

using namespace hopper;

namespace {
const std::string kBase = R"(particles:
  count: 300
  diameter: 1.0e-3
funnel:
  diameter: 10 d
  orifice_diameter: 3 d
pour:
  height: 25 d
)";

/// Expects parse_scene to fail at `line` with a message containing `what`.
void expect_error(const std::string& yaml, int line, const std::string& what) {
    try {
        parse_scene(yaml, "bad.yaml");
        FAIL() << "accepted a scene that should fail with '" << what << "'";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("bad.yaml:" + std::to_string(line)), std::string::npos);
    }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return s.replace(pos, from.size(), to);
}
}  // namespace

TEST(Scene, LengthsInMetresMillimetresAndDiameters) {
    const SceneDesc s = parse_scene(replace(kBase, "orifice_diameter: 3 d", "orifice_diameter: 3.5 mm"), "t");
    EXPECT_DOUBLE_EQ(s.funnel_diameter, 10e-3);
    EXPECT_DOUBLE_EQ(s.orifice_diameter, 3.5e-3);
    EXPECT_DOUBLE_EQ(s.pour_height, 25e-3);
    EXPECT_EQ(s.count, 300);
    EXPECT_DOUBLE_EQ(s.wall.young_modulus, s.particle.young_modulus);  // walls default to particles
}

TEST(Scene, StudyTimeStepRunsAndIsAboutOneRayleighTime) {
    const SceneDesc s = load_scene(HOPPER_SOURCE_DIR "/input/flat_D3.yaml");
    const TimestepAnalysis a = analyse_timestep(s);
    EXPECT_FALSE(a.unstable());
    EXPECT_TRUE(a.coarse());                             // 5-12 steps per collision
    EXPECT_NEAR(a.rayleigh_time, 5.116e-7, 0.001e-7);    // docs/model.md §6
    EXPECT_NEAR(s.time_step / a.rayleigh_time, 0.977, 0.001);
}

TEST(Scene, UnknownKeyNamesTheKeyAndTheAcceptedOnes) {
    expect_error(kBase + "gravty: 9.81\n", 9, "unknown key 'gravty'");
    expect_error(replace(kBase, "  diameter: 10 d", "  diameter: 10 d\n  diamter: 3"), 6, "unknown key 'funnel.diamter'");
}

TEST(Scene, AKeyGivenTwiceIsRefusedWithBothLines) {
    expect_error(kBase + "gravity: 9.81\ngravity: 1.0\n", 10, "'gravity' is given twice (lines 9 and 10)");
    expect_error(kBase + "discharge:\n  clog_window: 0.3\ndischarge:\n  time_limit: 2\n", 11,
                 "'discharge' is given twice (lines 9 and 11)");
    expect_error(replace(kBase, "  diameter: 10 d", "  diameter: 10 d\n  diameter: 12 d"), 6,
                 "'funnel.diameter' is given twice (lines 5 and 6)");
}

TEST(Scene, DecompositionMethodIsSlabsOrGraph) {
    expect_error(kBase + "decomposition:\n  method: metis\n", 10, "'metis' is not a decomposition");
    expect_error(kBase + "decomposition:\n  rebalance_every: -1\n", 10, "rebalance_every: must be >= 0");
    const SceneDesc s = parse_scene(kBase + "decomposition:\n  method: graph\n  rebalance_every: 0\n", "<t>");
    EXPECT_TRUE(s.decomposition_graph);
    EXPECT_EQ(s.rebalance_every, 0);
}

TEST(Scene, AChoiceKeyNamesItsChoicesWhenRefused) {
    // every choice key reads through YamlSection::choice: the refused name, then all the names
    expect_error(replace(kBase, "  height: 25 d\n", "  height: 25 d\n  mode: rain\n"), 9,
                 "pour.mode: 'rain' is not a pour mode: use layers, lattice, given or file");
    expect_error(kBase + "contact:\n  friction_cap: elastic\n", 10,
                 "use total (docs/model.md §4: the total force) or spring (the spring alone)");
    EXPECT_EQ(parse_scene(replace(kBase, "  height: 25 d\n", "  height: 25 d\n  mode: lattice\n"), "<t>").pour_mode,
              PourMode::Lattice);
}

TEST(Scene, FrictionCapIsTotalOrSpring) {
    expect_error(kBase + "contact:\n  friction_cap: elastic\n", 10, "'elastic' is not a friction cap");
    EXPECT_FALSE(parse_scene(kBase, "<t>").cap_spring_only) << "the total cap (docs/model.md §4, total cap) by default";
    const SceneDesc s = parse_scene(kBase + "contact:\n  friction_cap: spring\n", "<t>");
    EXPECT_TRUE(s.cap_spring_only);
    EXPECT_TRUE(make_sim_params(s).particle_particle.cap_spring_only);
    EXPECT_TRUE(make_sim_params(s).particle_wall.cap_spring_only);
}

TEST(Scene, AutoSkinFollowsTheStepWithinItsBounds) {
    const SceneDesc fixed = parse_scene(kBase, "<t>");
    const SceneDesc s = parse_scene(kBase + "neighbor_skin: auto\n", "<t>");
    EXPECT_DOUBLE_EQ(s.neighbor_skin, std::clamp(2 * kAutoSkinSteps * expected_impact_speed(s) * s.time_step,
                                                 0.1 * s.diameter, 0.5 * s.diameter));
    const SceneDesc soft = parse_scene(kBase + "neighbor_skin: auto\nyoung_modulus_scale: 0.0001\n", "<t>");
    EXPECT_DOUBLE_EQ(soft.neighbor_skin, 0.5 * soft.diameter) << "a long step: the widest skin";
    EXPECT_DOUBLE_EQ(fixed.neighbor_skin, 0.1 * fixed.diameter) << "the default stays 0.1 d";
    expect_error(kBase + "neighbor_skin: wide\n", 9, "is not a length");
}

TEST(Scene, FixedOpeningTimeIsNonNegative) {
    expect_error(kBase + "settle:\n  open_at: -1\n", 10, "settle.open_at: must be >= 0");
    EXPECT_EQ(parse_scene(kBase, "<t>").settle_open_at, 0) << "the kinetic-energy rule by default";
    EXPECT_EQ(parse_scene(kBase + "settle:\n  open_at: 1.0\n", "<t>").settle_open_at, 1.0);
}

TEST(Scene, CylinderWallSpeedIsSlowAndReachesTheGeometry) {
    expect_error(replace(kBase, "  orifice_diameter: 3 d", "  orifice_diameter: 3 d\n  cylinder_wall_speed: 2"), 7,
                 "funnel.cylinder_wall_speed: must be at most 1 m/s");
    const SceneDesc s = parse_scene(replace(kBase, "  orifice_diameter: 3 d", "  orifice_diameter: 3 d\n  cylinder_wall_speed: -1e-3"), "t");
    EXPECT_DOUBLE_EQ(make_sim_params(s).funnel.cylinder_wall_speed, -1e-3);
    EXPECT_DOUBLE_EQ(make_sim_params(parse_scene(kBase, "t")).funnel.cylinder_wall_speed, 0);
}

TEST(Scene, NegativeRadiusOrDiameter) {
    expect_error(replace(kBase, "diameter: 1.0e-3", "diameter: -1.0e-3"), 3, "particles.diameter: must be positive");
}

TEST(Scene, OrificeWiderThanTheFunnel) {
    expect_error(replace(kBase, "orifice_diameter: 3 d", "orifice_diameter: 12 d"), 6, "not narrower than the funnel");
}

TEST(Scene, OrificeNarrowerThanAParticle) {
    expect_error(replace(kBase, "orifice_diameter: 3 d", "orifice_diameter: 0.5 d"), 6, "nothing can flow out");
}

TEST(Scene, TooManyParticlesToFit) {
    expect_error(replace(kBase, "count: 300", "count: 300000"), 2, "cannot fit below the insertion plane");
}

TEST(Scene, TimeStepAboveTheStabilityLimitIsRefusedWithTheLimit) {
    expect_error(kBase + "time_step: 5.0e-6\n", 9, "cannot be stable");
    expect_error(kBase + "time_step: 5.0e-6\n", 9, "use at most");
}

TEST(Scene, OverlappingGivenParticles) {
    const std::string given = replace(kBase, "pour:\n  height: 25 d\n",
                                      "pour:\n  mode: given\n  particles:\n"
                                      "    - {position: [0, 0, 5 d]}\n"
                                      "    - {position: [0.3 d, 0, 5 d]}\n");
    expect_error(replace(given, "  count: 300\n", ""), 10, "overlaps particle 0");
    const std::string same = replace(given, "[0.3 d, 0, 5 d]", "[0, 0, 5 d]");
    expect_error(replace(same, "  count: 300\n", ""), 10, "overlaps particle 0");
}

TEST(Scene, GivenParticlesOfTheirOwnSize) {
    const std::string given = replace(replace(kBase, "pour:\n  height: 25 d\n",
                                              "pour:\n  mode: given\n  particles:\n"
                                              "    - {position: [0, 0, 5 d]}\n"
                                              "    - {position: [2.2 d, 0, 5 d], diameter: 3 d, density: 5000}\n"),
                                      "  count: 300\n", "");
    const SceneDesc s = parse_scene(given, "<t>");
    EXPECT_DOUBLE_EQ(s.given_radius(0), s.radius());
    EXPECT_DOUBLE_EQ(s.given_radius(1), 1.5 * s.diameter);
    EXPECT_NEAR(s.given_mass(1), 27 * 2 * s.particle_mass(), 1e-12 * s.given_mass(1));
    EXPECT_DOUBLE_EQ(s.max_radius(), 1.5 * s.diameter);
    EXPECT_DOUBLE_EQ(make_sim_params(s).max_radius, 1.5 * s.diameter) << "the neighbour cells fit it";
    // centres 1.9 d apart: clear for two unit spheres, an overlap with the big one (2 d)
    expect_error(replace(given, "[2.2 d, 0, 5 d]", "[1.9 d, 0, 5 d]"), 10, "overlaps particle 0");
    expect_error(replace(given, ", diameter: 3 d", ", diameter: -3 d"), 10, "diameter: must be positive");
}

TEST(Scene, GivenParticleOutsideTheFunnel) {
    const std::string given = replace(kBase, "pour:\n  height: 25 d\n",
                                      "pour:\n  mode: given\n  particles:\n"
                                      "    - {position: [4.8 d, 0, 5 d]}\n");
    expect_error(replace(given, "  count: 300\n", ""), 9, "overlaps a wall by 0.3 d");
    expect_error(replace(replace(given, "  count: 300\n", ""), "4.8 d", "5.2 d"), 9, "centres lie outside the funnel");
}

TEST(Scene, WrongTypesAndRanges) {
    expect_error(replace(kBase, "count: 300", "count: many"), 2, "not a whole number");
    expect_error(kBase + "walls:\n  restitution: 1.5\n", 10, "walls.restitution: must lie in (0, 1]");
    expect_error(kBase + "walls:\n  poisson_ratio: 0.7\n", 10, "must lie in [0, 0.5)");
    expect_error(replace(kBase, "orifice_diameter: 3 d", "orifice_diameter: 3 furlongs"), 6, "is not a length");
    expect_error(kBase + "stages: [settle, pour]\n", 9, "first stage must be 'pour'");
    expect_error(kBase + "pour_mode: layers\n", 9, "unknown key");
    expect_error("particles: [1, 2]\n", 1, "must be a mapping");
    expect_error("particles:\n  count: 3\n  :: bad\n  [\n", 5, "not valid YAML");  // unclosed at the end
}

namespace {

std::string with_top(const std::string& extra) {
    return "particles:\n  count: 100\n  diameter: 1.0e-3\nfunnel:\n  diameter: 15 d\n" + extra;
}

TEST(Scene, TimeStepAsAFractionOfTheRayleighTime) {
    const SceneDesc s = parse_scene(with_top("time_step: 0.5 t_R\n"), "<t>");
    const Real tr = rayleigh_time(s.radius(), s.density, s.particle.young_modulus, s.particle.poisson_ratio);
    EXPECT_DOUBLE_EQ(s.time_step, 0.5 * tr);
    EXPECT_DOUBLE_EQ(s.time_step_rayleigh, 0.5);
    EXPECT_NEAR(tr, 5.116e-7, 0.002e-7);  // docs/validation.md: t_R of the study material
    EXPECT_THROW(parse_scene(with_top("time_step: fast t_R\n"), "<t>"), SceneError);
    EXPECT_THROW(parse_scene(with_top("time_step: -1 t_R\n"), "<t>"), SceneError);
}

TEST(Scene, StiffnessSofteningScalesEAndTheTimeStep) {
    // docs/model.md §6: t_c goes as E^(-2/5): E/100 allows dt x 6.31
    const SceneDesc s = parse_scene(with_top("young_modulus_scale: 0.01\ntime_step: 5.0e-7\n"), "<t>");
    EXPECT_DOUBLE_EQ(s.particle.young_modulus, 70e9 * 0.01);
    EXPECT_DOUBLE_EQ(s.wall.young_modulus, 70e9 * 0.01);
    EXPECT_NEAR(s.time_step, 5e-7 * 6.3096, 5e-7 * 1e-4);
    EXPECT_DOUBLE_EQ(s.time_step_given, 5e-7);
    // a rigid wall stays rigid
    const SceneDesc r = parse_scene(with_top("young_modulus_scale: 0.1\nwalls:\n  young_modulus: inf\n"), "<t>");
    EXPECT_TRUE(std::isinf(r.wall.young_modulus));
    for (const char* bad : {"young_modulus_scale: 0\n", "young_modulus_scale: 2\n"}) {
        try {
            parse_scene(with_top(bad), "<t>");
            ADD_FAILURE() << bad << " was accepted";
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find("young_modulus_scale"), std::string::npos) << e.what();
        }
    }
}

}  // namespace

TEST(Scene, RoughFloorLiesOnAFlatBottomAndLeavesRoomForGivenParticles) {
    const std::string rough = replace(kBase, "  orifice_diameter: 3 d", "  orifice_diameter: 3 d\n  floor: rough");
    expect_error(replace(rough, "floor: rough", "floor: carpet"), 7, "'carpet' is not a floor");
    expect_error(replace(rough, "floor: rough", "floor: rough\n  cone_angle: 60"), 7,
                 "a rough floor lies on a flat bottom");
    expect_error(replace(rough, "orifice_diameter: 3 d", "orifice_diameter: 7 d"), 7,
                 "a ring at least two particle diameters wide");
    // the glued spheres come on top of the grains: ids 0 .. F-1, then the count poured
    const SceneDesc s = parse_scene(rough, "t");
    EXPECT_TRUE(s.rough_floor);
    EXPECT_GT(make_sim_params(s).capacity, s.count + 30);
    EXPECT_EQ(make_sim_params(parse_scene(kBase, "t")).capacity, s.count);
    const std::string given = replace(rough, "pour:\n  height: 25 d\n",
                                      "pour:\n  mode: given\n  particles:\n"
                                      "    - {position: [3 d, 0, 1.4 d]}\n");
    expect_error(replace(given, "  count: 300\n", ""), 10, "overlaps a sphere of the rough floor");
    EXPECT_NO_THROW(parse_scene(replace(replace(given, "  count: 300\n", ""), "1.4 d", "1.6 d"), "t"));
}
