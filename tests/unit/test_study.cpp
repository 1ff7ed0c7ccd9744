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
    EXPECT_EQ(pool_key(st.configurations[1].scene), pool_key(st.configurations[2].scene));
    EXPECT_NE(pool_key(st.configurations[0].scene), pool_key(st.configurations[1].scene));
    EXPECT_EQ(pool_key(st.configurations[1].scene), pool_key(st.configurations[4].scene));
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
