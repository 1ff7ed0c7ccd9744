#include "study/study.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "scene/yaml_reader.hpp"

namespace hopper {

namespace {

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw RunError("cannot read " + path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// root[a][b]... = value for the key "a.b...", creating the mappings on the way.
void set_key(YAML::Node root, const std::string& key, const std::string& value) {
    YAML::Node node;
    node.reset(root);
    std::size_t from = 0;
    while (true) {
        const std::size_t dot = key.find('.', from);
        const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
        if (dot == std::string::npos) {
            node[part] = value;
            return;
        }
        if (!node[part].IsDefined() || node[part].IsNull()) node[part] = YAML::Node(YAML::NodeType::Map);
        node.reset(node[part]);  // rebind (operator= would overwrite the node's value)
        from = dot + 1;
    }
}

/// The configuration's pack: with a flat smooth bottom and the baffle closed (one plane) the
/// pour and the settling do not depend on the orifice or on the discharge keys, so the key is
/// the configured scene without them; a cone or a rough floor (whose geometry or glued spheres
/// follow the orifice) pours its own.
void set_pack(StudyConfiguration& cfg, const YAML::Node& scene) {
    const SceneDesc& s = cfg.scene;
    if (s.has_cone() || s.rough_floor || !s.run_settle || !s.run_discharge) return;
    YAML::Node fill = YAML::Clone(scene);
    fill.remove("discharge");
    if (fill["funnel"].IsMap()) fill["funnel"].remove("orifice_diameter");
    YAML::Emitter emit;
    emit << fill;
    cfg.pack_key = emit.c_str();
    cfg.pack_scene = s;
    cfg.pack_scene.run_discharge = false;
}

}  // namespace

StudyDesc parse_study(const std::string& text, const std::string& path) {
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        throw SceneError(path, e.mark.line + 1, std::string("not valid YAML: ") + e.msg);
    }
    if (!root.IsMap()) throw SceneError(path, 1, "a study file is a mapping (scene, replicas, seed, sweep)");
    reject_duplicate_keys(root, path);
    YamlSection top(root, path, "", 1e-3);
    StudyDesc st;
    st.path = path;
    st.text = text;
    st.scene_path = top.text("scene", "");
    if (st.scene_path.empty()) top.fail("scene", "the base scene file is required (scene: flat_D3.yaml)");
    st.replicas = top.integer("replicas", 0);
    if (st.replicas < 1) top.fail("replicas", "replicas per configuration: a positive integer is required");
    const int64_t seed = top.integer("seed", 1);
    if (seed < 0) top.fail("seed", "must be >= 0");
    st.seed = static_cast<uint64_t>(seed);
    st.shared_pack = top.boolean("shared_pack", true);
    YAML::Node sweep = top.raw("sweep");
    top.reject_unknown_keys();

    std::vector<std::vector<std::string>> lists;
    std::vector<int> lines;
    if (sweep.IsDefined() && !sweep.IsNull()) {
        if (!sweep.IsMap()) top.fail("sweep", "a mapping of scene keys to lists of values");
        for (const auto& kv : sweep) {
            const std::string key = kv.first.as<std::string>();
            const int line = kv.first.Mark().line + 1;
            std::vector<std::string> values;
            if (kv.second.IsSequence()) {
                for (const auto& v : kv.second) {
                    if (!v.IsScalar()) throw SceneError(path, line, "sweep " + key + ": values must be scalars");
                    values.push_back(v.as<std::string>());
                }
            } else if (kv.second.IsScalar()) {
                values.push_back(kv.second.as<std::string>());
            } else {
                throw SceneError(path, line, "sweep " + key + ": a list of values");
            }
            if (values.empty()) throw SceneError(path, line, "sweep " + key + ": the list is empty");
            if (key == "pour.seed") throw SceneError(path, line, "the seed is the study's (seed:), not swept");
            st.keys.push_back(key);
            lists.push_back(values);
            lines.push_back(line);
        }
    }

    std::filesystem::path scene_file = st.scene_path;
    if (scene_file.is_relative()) scene_file = std::filesystem::path(path).parent_path() / scene_file;
    const std::string base_text = read_text(scene_file.string());
    // every combination, the first key varying slowest
    std::size_t total = 1;
    for (const auto& l : lists) total *= l.size();
    for (std::size_t c = 0; c < total; ++c) {
        StudyConfiguration cfg;
        cfg.index = static_cast<int>(c);
        YAML::Node scene = YAML::Load(base_text);
        std::size_t rest = c;
        std::vector<std::size_t> pick(lists.size());
        for (std::size_t k = lists.size(); k-- > 0;) {
            pick[k] = rest % lists[k].size();
            rest /= lists[k].size();
        }
        for (std::size_t k = 0; k < lists.size(); ++k) {
            cfg.values.emplace_back(st.keys[k], lists[k][pick[k]]);
            set_key(scene, st.keys[k], lists[k][pick[k]]);
            cfg.label += (k ? ", " : "") + st.keys[k] + " = " + lists[k][pick[k]];
        }
        if (cfg.label.empty()) cfg.label = "base scene";
        set_key(scene, "pour.seed", std::to_string(st.seed));
        YAML::Emitter emit;
        emit << scene;
        const std::string label = fmt::format("{} (configuration {}: {})", scene_file.string(), c, cfg.label);
        try {
            cfg.scene = parse_scene(std::string(emit.c_str()) + "\n", label);
        } catch (const SceneError& e) {
            const int line = lists.empty() ? top.line_of("scene") : lines[0];
            throw SceneError(path, line, fmt::format("configuration {} ({}): {}", c, cfg.label, e.what()));
        }
        if (st.shared_pack) set_pack(cfg, scene);
        st.configurations.push_back(std::move(cfg));
    }
    return st;
}

StudyDesc load_study(const std::string& path) { return parse_study(read_text(path), path); }

}  // namespace hopper
