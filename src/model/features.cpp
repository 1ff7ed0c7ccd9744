#include "model/features.hpp"

namespace hopper {

Features derive_features(const SceneDesc& s) {
    Features f;
    f.friction = s.particle.friction > 0 || s.wall.friction > 0;
    f.cone = s.has_cone();
    f.precision = s.precision;
    return f;
}

std::string Features::describe() const {
    std::string out;
    out += friction ? "friction (tangential history, rotation)" : "frictionless (no history, no rotation)";
    out += cone ? ", walls: cylinder + cone + orifice rim + baffle"
                : ", walls: cylinder + flat bottom + orifice rim + baffle";
    out += ", precision: ";
    out += precision_name(precision);
    if (precision == Precision::Mixed) out += " (contact forces in float)";
    return out;
}

}  // namespace hopper
