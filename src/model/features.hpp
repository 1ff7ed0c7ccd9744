#pragma once
#include <string>

#include "scene/scene.hpp"

namespace hopper {

/// What a scene uses, derived once from the scene (design.md "A scene pays only for the effects
/// it uses"). Each flag becomes a template parameter in dispatch_features().
struct Features {
    bool friction = true;  ///< tangential history and rotation (mu > 0 anywhere)
    bool cone = false;     ///< a conical bottom (theta > 0); otherwise the flat-bottom plane

    std::string describe() const;
};

Features derive_features(const SceneDesc& scene);

/// The compile-time form of Features. kFriction false removes the tangential force, the
/// angular velocity, the torques and every history array; kCone picks the bottom wall loop.
template <bool Friction, bool Cone>
struct FeatureSet {
    static constexpr bool kFriction = Friction;
    static constexpr bool kCone = Cone;
};

/// The one place where runtime features turn into compiled variants: calls
/// fn(FeatureSet<...>{}) with the variant matching `f` and returns its result.
template <class Fn>
decltype(auto) dispatch_features(const Features& f, Fn&& fn) {
    if (f.friction) {
        if (f.cone) return fn(FeatureSet<true, true>{});
        return fn(FeatureSet<true, false>{});
    }
    if (f.cone) return fn(FeatureSet<false, true>{});
    return fn(FeatureSet<false, false>{});
}

}  // namespace hopper
