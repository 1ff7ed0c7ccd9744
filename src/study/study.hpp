#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene.hpp"

namespace hopper {

/// One configuration of a study: the base scene with the swept keys set to one combination of
/// their values (and the study's seed).
struct StudyConfiguration {
    int index = 0;
    std::vector<std::pair<std::string, std::string>> values;  ///< swept key, value as written
    std::string label;  ///< "funnel.orifice_diameter = 3 d, funnel.cone_angle = 30"
    SceneDesc scene;    ///< validated; its text is the configured scene file
    /// Configurations with the same non-empty key pour and settle the same pack (a flat
    /// smooth bottom, differing at most in the orifice and the discharge keys), which
    /// pack_scene (the scene without its discharge stage) makes (sim/shared_packs.hpp).
    std::string pack_key;
    SceneDesc pack_scene;
};

/// A study file (input/STUDY_SCHEMA.md): a base scene, the sweep (lists of values of any
/// scene keys; every combination is a configuration, the first key varying slowest), the
/// replicas per configuration and the seed every configuration's replicas use (replica r of
/// every configuration starts from the same random numbers: paired comparisons).
struct StudyDesc {
    std::string path, text;
    std::string scene_path;  ///< the base scene (relative paths: to the study file)
    int64_t replicas = 0;
    uint64_t seed = 1;
    bool shared_pack = true;  ///< configurations with the same pack_key share their packs
    std::vector<std::string> keys;
    std::vector<StudyConfiguration> configurations;
};

/// Reads and checks a study file and builds every configuration's scene; errors name
/// file:line (a bad swept value: the study line of its key, and what the scene check said).
StudyDesc load_study(const std::string& path);
StudyDesc parse_study(const std::string& text, const std::string& path);

}  // namespace hopper
