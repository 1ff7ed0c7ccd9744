#pragma once
#include <string>
#include <type_traits>

#include "scene/scene.hpp"

namespace hopper {

/// What a scene uses, derived once from the scene (docs/architecture.md "A scene pays only for what
/// it uses"). Each field becomes a template parameter in dispatch_features().
struct Features {
    bool friction = true;  ///< tangential history and rotation (mu > 0 anywhere)
    bool cone = false;     ///< a conical bottom (theta > 0); otherwise the flat-bottom plane
    Precision precision = Precision::Double;

    std::string describe() const;
};

Features derive_features(const SceneDesc& scene);

/// The compile-time form of Features. kFriction false removes the tangential force, the
/// angular velocity, the torques and every history array; kCone picks the bottom wall loop.
/// StateReal is the scalar of the overlaps, the force sums and the integration, ForceReal that
/// of the contact force laws (docs/architecture.md "Precision modes"); storage is double in every mode.
template <bool Friction, bool Cone, Precision P = Precision::Double>
struct FeatureSet {
    static constexpr bool kFriction = Friction;
    static constexpr bool kCone = Cone;
    static constexpr Precision kPrecision = P;
    using StateReal = std::conditional_t<P == Precision::Float, float, double>;
    using ForceReal = std::conditional_t<P == Precision::Double, double, float>;
};

namespace detail {
template <bool Friction, bool Cone, class Fn>
decltype(auto) dispatch_precision(Precision p, Fn&& fn) {
    if (p == Precision::Mixed) return fn(FeatureSet<Friction, Cone, Precision::Mixed>{});
    if (p == Precision::Float) return fn(FeatureSet<Friction, Cone, Precision::Float>{});
    return fn(FeatureSet<Friction, Cone, Precision::Double>{});
}
}  // namespace detail

/// The one place where runtime features turn into compiled variants: calls
/// fn(FeatureSet<...>{}) with the variant matching `f` and returns its result.
template <class Fn>
decltype(auto) dispatch_features(const Features& f, Fn&& fn) {
    if (f.friction) {
        if (f.cone) return detail::dispatch_precision<true, true>(f.precision, fn);
        return detail::dispatch_precision<true, false>(f.precision, fn);
    }
    if (f.cone) return detail::dispatch_precision<false, true>(f.precision, fn);
    return detail::dispatch_precision<false, false>(f.precision, fn);
}

}  // namespace hopper
