#include "scene/yaml_reader.hpp"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"

namespace hopper {

namespace {
bool parse_real(const std::string& s, Real& out) {
    const char* begin = s.c_str();
    char* end = nullptr;
    out = std::strtod(begin, &end);
    if (end == begin) return false;
    while (*end == ' ' || *end == '\t') ++end;
    return *end == '\0';
}
}  // namespace

std::string choice_names(const std::vector<std::pair<std::string, std::string>>& names_and_notes) {
    std::string out;
    for (std::size_t k = 0; k < names_and_notes.size(); ++k) {
        if (k) out += k + 1 == names_and_notes.size() ? " or " : ", ";
        out += names_and_notes[k].first;
        if (!names_and_notes[k].second.empty()) out += " (" + names_and_notes[k].second + ")";
    }
    return out;
}

Real parse_length(const std::string& text, Real diameter) {
    std::string s = text;
    auto strip = [](std::string& t) {
        while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.pop_back();
        while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.erase(t.begin());
    };
    strip(s);
    Real value = 0;
    if (parse_real(s, value)) return value;
    struct Unit {
        const char* suffix;
        Real scale;
    };
    const Unit units[] = {{"mm", 1e-3}, {"d", diameter}, {"m", 1.0}};
    for (const Unit& u : units) {
        const std::string suffix = u.suffix;
        if (s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0) {
            std::string number = s.substr(0, s.size() - suffix.size());
            strip(number);
            if (parse_real(number, value)) return value * u.scale;
        }
    }
    throw std::invalid_argument("'" + text +
                                "' is not a length: write metres (0.003), millimetres (\"3 mm\") "
                                "or particle diameters (\"3 d\")");
}

void reject_duplicate_keys(const YAML::Node& node, const std::string& file, const std::string& where) {
    if (node.IsSequence()) {
        for (const YAML::Node& item : node) reject_duplicate_keys(item, file, where);
        return;
    }
    if (!node.IsMap()) return;
    std::map<std::string, int> seen;
    for (const auto& kv : node) {
        const std::string key = kv.first.as<std::string>();
        const int line = kv.first.Mark().line + 1;
        const std::string name = where.empty() ? key : where + "." + key;
        if (const auto it = seen.find(key); it != seen.end())
            throw SceneError(file, line, "'" + name + "' is given twice (lines " + std::to_string(it->second) +
                                             " and " + std::to_string(line) + "); keep one");
        seen.emplace(key, line);
        reject_duplicate_keys(kv.second, file, name);
    }
}

YamlSection::YamlSection(YAML::Node node, std::string file, std::string name, Real diameter)
    : m_node(std::move(node)), m_file(std::move(file)), m_name(std::move(name)), m_diameter(diameter) {
    if (m_node && !m_node.IsNull() && !m_node.IsMap())
        throw SceneError(m_file, line(), "'" + m_name + "' must be a mapping of keys to values");
}

std::string YamlSection::full_key(const std::string& key) const {
    return m_name.empty() ? key : m_name + "." + key;
}

bool YamlSection::has(const std::string& key) const {
    return m_node && m_node.IsMap() && m_node[key];
}

int YamlSection::line_of(const std::string& key) const {
    if (has(key)) return m_node[key].Mark().line + 1;
    return line();
}

void YamlSection::fail(const std::string& key, const std::string& message) const {
    throw SceneError(m_file, line_of(key), full_key(key) + ": " + message);
}

YAML::Node YamlSection::scalar(const std::string& key) {
    m_known.insert(key);
    YAML::Node n = m_node[key];
    if (!n.IsScalar()) fail(key, "expected a single value");
    return n;
}

Real YamlSection::number(const std::string& key, Real fallback) {
    m_known.insert(key);
    if (!has(key)) return fallback;
    const std::string s = scalar(key).Scalar();
    Real v = 0;
    if (!parse_real(s, v)) fail(key, "'" + s + "' is not a number");
    return v;
}

Real YamlSection::length(const std::string& key, Real fallback) {
    m_known.insert(key);
    if (!has(key)) return fallback;
    const std::string s = scalar(key).Scalar();
    try {
        return parse_length(s, m_diameter);
    } catch (const std::invalid_argument& e) {
        fail(key, e.what());
    }
}

int64_t YamlSection::integer(const std::string& key, int64_t fallback) {
    m_known.insert(key);
    if (!has(key)) return fallback;
    const std::string s = scalar(key).Scalar();
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (end == s.c_str() || *end != '\0') fail(key, "'" + s + "' is not a whole number");
    return v;
}

bool YamlSection::boolean(const std::string& key, bool fallback) {
    m_known.insert(key);
    if (!has(key)) return fallback;
    const std::string s = scalar(key).Scalar();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
    fail(key, "'" + s + "' is not true or false");
}

std::string YamlSection::text(const std::string& key, const std::string& fallback) {
    m_known.insert(key);
    if (!has(key)) return fallback;
    return scalar(key).Scalar();
}

std::vector<std::string> YamlSection::text_list(const std::string& key,
                                                const std::vector<std::string>& fallback) {
    m_known.insert(key);
    if (!has(key)) return fallback;
    m_known.insert(key);
    YAML::Node n = m_node[key];
    if (!n.IsSequence()) fail(key, "expected a list, e.g. [pour, settle, discharge]");
    std::vector<std::string> out;
    for (const auto& item : n) {
        if (!item.IsScalar()) fail(key, "list items must be single words");
        out.push_back(item.Scalar());
    }
    return out;
}

Vec3 YamlSection::vector3(const std::string& key, Vec3 fallback) {
    m_known.insert(key);
    if (!has(key)) return fallback;
    m_known.insert(key);
    YAML::Node n = m_node[key];
    if (!n.IsSequence() || n.size() != 3) fail(key, "expected three numbers [x, y, z]");
    Real v[3];
    for (int k = 0; k < 3; ++k) {
        if (!n[k].IsScalar() || !parse_real(n[k].Scalar(), v[k]))
            fail(key, "'" + (n[k].IsScalar() ? n[k].Scalar() : std::string("?")) +
                          "' is not a number");
    }
    return {v[0], v[1], v[2]};
}

YAML::Node YamlSection::raw(const std::string& key) {
    m_known.insert(key);
    return m_node[key];
}

YamlSection YamlSection::section(const std::string& key) {
    m_known.insert(key);
    YAML::Node n = has(key) ? m_node[key] : YAML::Node();
    return YamlSection(n, m_file, full_key(key), m_diameter);
}

void YamlSection::reject_unknown_keys() const {
    if (!m_node || !m_node.IsMap()) return;
    for (const auto& kv : m_node) {
        const std::string key = kv.first.Scalar();
        if (m_known.count(key)) continue;
        std::ostringstream known;
        for (const auto& k : m_known) known << (known.tellp() > 0 ? ", " : "") << k;
        throw SceneError(m_file, kv.first.Mark().line + 1,
                         "unknown key '" + full_key(key) + "'" +
                             (m_known.empty() ? std::string()
                                             : " (this section accepts: " + known.str() + ")"));
    }
}

}  // namespace hopper
