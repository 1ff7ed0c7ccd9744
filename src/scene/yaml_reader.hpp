#pragma once
#include <yaml-cpp/yaml.h>

#include <functional>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace hopper {

/// Refuses a key given twice in one mapping anywhere in the document (YAML readers keep one of
/// the two silently): SceneError at the second, naming both lines.
void reject_duplicate_keys(const YAML::Node& node, const std::string& file, const std::string& where = "");

/// One allowed value of a choice key (YamlSection::choice): its name in the file, what it sets,
/// and a note said in parentheses after the name when another name is refused.
template <class T>
struct Choice {
    const char* name;
    T value;
    const char* note = nullptr;
};

/// "a, b or c", each name with its note in parentheses.
std::string choice_names(const std::vector<std::pair<std::string, std::string>>& names_and_notes);

/// Reads one YAML mapping of a scene file, remembering which keys were read so that any key
/// left over is reported as unknown (with the list of keys that section accepts). Every
/// error names file:line. Lengths are a number in metres or a string "<x> d" (particle
/// diameters), "<x> mm" or "<x> m".
class YamlSection {
public:
    YamlSection(YAML::Node node, std::string file, std::string name, Real diameter);

    bool has(const std::string& key) const;
    int line_of(const std::string& key) const;
    int line() const { return m_node.Mark().line + 1; }

    Real number(const std::string& key, Real fallback);
    Real length(const std::string& key, Real fallback);
    int64_t integer(const std::string& key, int64_t fallback);
    bool boolean(const std::string& key, bool fallback);
    std::string text(const std::string& key, const std::string& fallback);
    std::vector<std::string> text_list(const std::string& key,
                                       const std::vector<std::string>& fallback);
    Vec3 vector3(const std::string& key, Vec3 fallback);
    YAML::Node raw(const std::string& key);
    YamlSection section(const std::string& key);

    /// The value of a key that names one of `choices` (`fallback`: the name taken when the key
    /// is absent); any other name fails with "'x' is not <what>: use a, b or c".
    template <class T>
    T choice(const std::string& key, const std::string& fallback, std::initializer_list<Choice<T>> choices,
             const std::string& what) {
        const std::string name = text(key, fallback);
        std::vector<std::pair<std::string, std::string>> allowed;
        for (const Choice<T>& c : choices) {
            if (name == c.name) return c.value;
            allowed.emplace_back(c.name, c.note ? c.note : "");
        }
        fail(key, "'" + name + "' is not " + what + ": use " + choice_names(allowed));
    }

    /// Fails on keys that no getter asked for.
    void reject_unknown_keys() const;
    /// Throws SceneError at the line of key (or of the section when key is absent).
    [[noreturn]] void fail(const std::string& key, const std::string& message) const;

    const std::string& file() const { return m_file; }
    void set_diameter(Real d) { m_diameter = d; }

private:
    std::string full_key(const std::string& key) const;
    YAML::Node scalar(const std::string& key);

    YAML::Node m_node;
    std::string m_file, m_name;
    Real m_diameter;
    std::set<std::string> m_known;
};

/// Converts "3 d", "2.5 mm", "0.01 m" or "0.01" into metres; throws std::invalid_argument.
Real parse_length(const std::string& text, Real diameter);

}  // namespace hopper
