// Study files: the sweep's configurations (every combination, first key slowest), their scenes
// and seeds, and the errors a bad study file gives.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "sim/pool_key.hpp"
#include "study/study.hpp"

using namespace hopper;

namespace {

/// A study text next to the tiny hopper scene (relative scene paths resolve from the study).
StudyDesc study(const std::string& body) {
    return parse_study("scene: test_tiny_hopper.yaml\n" + body, HOPPER_SOURCE_DIR "/input/study.yaml");
}

std::string error_of(const std::string& body) {
    try {
        study(body);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

TEST(Study, SweepGivesEveryCombinationFirstKeySlowest) {
    const StudyDesc st = study(
        "replicas: 4\nseed: 9\nsweep:\n  funnel.orifice_diameter: [2.4 d, 2.8 d]\n"
        "  funnel.cone_angle: [0, 30, 60]\n");
    ASSERT_EQ(st.configurations.size(), 6u);
    EXPECT_EQ(st.replicas, 4);
    const double d = 1e-3;
    const double D[] = {2.4, 2.4, 2.4, 2.8, 2.8, 2.8}, theta[] = {0, 30, 60, 0, 30, 60};
    for (int c = 0; c < 6; ++c) {
        const StudyConfiguration& cfg = st.configurations[c];
        EXPECT_EQ(cfg.index, c);
        EXPECT_NEAR(cfg.scene.orifice_diameter, D[c] * d, 1e-15) << c;
        EXPECT_DOUBLE_EQ(cfg.scene.cone_angle_deg, theta[c]) << c;
        EXPECT_EQ(cfg.scene.seed, 9u) << "every configuration uses the study's seed";
        EXPECT_EQ(cfg.scene.count, 250) << "the rest of the base scene is kept";
    }
    EXPECT_EQ(st.configurations[4].label, "funnel.orifice_diameter = 2.8 d, funnel.cone_angle = 30");
    // flat and coned funnels have different feature sets: they never share a replica pool
    EXPECT_EQ(shared_params(st.configurations[1].scene), shared_params(st.configurations[2].scene));
    EXPECT_NE(shared_params(st.configurations[0].scene), shared_params(st.configurations[1].scene));
    EXPECT_EQ(shared_params(st.configurations[1].scene), shared_params(st.configurations[4].scene));
}

// A replica pool's slots share what SharedParams holds: every scene key that reaches it must
// split the pool, and the keys a slot varies (orifice, cone angle within the feature set,
// seed, stage rules, exit depth) must not. A friction-cap sweep once ran its spring-cap rows
// with the base scene's total cap on the GPU: the cap is compared with the material pair now.
TEST(Study, EveryKeyTheSlotsShareSplitsThePool) {
    const SharedParams base = shared_params(study("replicas: 1\n").configurations[0].scene);
    const char* shared[] = {
        "contact.friction_cap: [spring]", "contact.clamp_tensile: [true]", "particles.young_modulus: [0.6e9]",
        "particles.poisson_ratio: [0.3]", "particles.friction: [0.3]", "particles.restitution: [0.7]",
        "walls.young_modulus: [0.6e9]", "walls.friction: [0.3]", "walls.restitution: [0.7]",
        "young_modulus_scale: [0.5]", "particles.count: [200]", "particles.diameter: [1.1e-3]",
        "particles.density: [2600]", "funnel.diameter: [9 d]", "gravity: [9.0]", "time_step: [1.5e-6]",
        "neighbor_skin: [0.2 d]", "pour.height: [18 d]", "pour.speed: [0.4]", "pour.speed_spread: [0.04]",
        "pour.mode: [lattice]", "output.check_every: [50]", "settle.kinetic_energy: [1.0e-12]"};
    for (const char* key : shared)
        EXPECT_NE(shared_params(study(std::string("replicas: 1\nsweep:\n  ") + key + "\n").configurations[0].scene), base)
            << key << " changes what the slots share";
    const char* per_slot[] = {"funnel.orifice_diameter: [2.6 d]", "discharge.clog_window: [0.2]",
                              "discharge.exit_depth: [2 d]", "settle.max_time: [0.2]", "settle.open_at: [0.5]",
                              "discharge.stop_at_rest: [false]", "discharge.time_limit: [2.0]"};
    for (const char* key : per_slot)
        EXPECT_EQ(shared_params(study(std::string("replicas: 1\nsweep:\n  ") + key + "\n").configurations[0].scene), base)
            << key << " is a slot's own";
    const StudyDesc caps = study("replicas: 1\nsweep:\n  contact.friction_cap: [total, spring]\n");
    EXPECT_NE(shared_params(caps.configurations[0].scene), shared_params(caps.configurations[1].scene))
        << "a friction-cap sweep runs in two pools, each with its own material pair";
}

TEST(Study, WithoutASweepTheBaseSceneIsTheOneConfiguration) {
    const StudyDesc st = study("replicas: 2\n");
    ASSERT_EQ(st.configurations.size(), 1u);
    EXPECT_EQ(st.configurations[0].label, "base scene");
    EXPECT_EQ(st.configurations[0].scene.seed, 1u);
}

TEST(Study, BadStudiesSayWhatAndWhere) {
    EXPECT_NE(error_of("replicas: 2\nrepeats: 3\n").find("unknown key 'repeats'"), std::string::npos);
    EXPECT_NE(error_of("sweep:\n  funnel.cone_angle: [0]\n").find("replicas"), std::string::npos);
    EXPECT_NE(error_of("replicas: 2\nsweep:\n  funnel.cone_angle: []\n").find("study.yaml:4"),
              std::string::npos);
    // a swept value the scene check refuses: the study line of the sweep and the scene's reason
    const std::string bad = error_of("replicas: 2\nsweep:\n  funnel.orifice_diameter: [2.4 d, 9 d]\n");
    EXPECT_NE(bad.find("study.yaml:4"), std::string::npos) << bad;
    EXPECT_NE(bad.find("configuration 1"), std::string::npos) << bad;
    EXPECT_NE(bad.find("orifice_diameter"), std::string::npos) << bad;
    const std::string typo = error_of("replicas: 2\nsweep:\n  funnel.orifce_diameter: [3 d]\n");
    EXPECT_NE(typo.find("orifce_diameter"), std::string::npos) << typo;
    EXPECT_NE(error_of("replicas: 2\nsweep:\n  pour.seed: [1, 2]\n").find("not swept"), std::string::npos);
}

}  // namespace

namespace {

TEST(Study, EveryStudyFileInInputLoads) {
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(HOPPER_SOURCE_DIR "/input/studies")) {
        if (e.path().extension() != ".yaml") continue;
        ++files;
        EXPECT_NO_THROW({
            const StudyDesc st = load_study(e.path().string());
            EXPECT_GE(st.configurations.size(), 1u);
        }) << e.path();
    }
    EXPECT_GE(files, 5);
}

}  // namespace
