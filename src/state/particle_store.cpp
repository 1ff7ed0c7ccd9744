#include "state/particle_store.hpp"

namespace hopper {

void ParticleStore::reserve(std::size_t n) {
    id.reserve(n);
    for_each_field([&](const FieldInfo& f, auto& v) {
        if (f.present(rotation)) v.reserve(n * f.width);
    }, *this);
}

void ParticleStore::append(int64_t pid, Vec3 x, Vec3 v, Vec3 w, Real r, Real m, Vec3 gravity) {
    id.push_back(pid);
    for_each_field([&](const FieldInfo& f, auto& a) {
        if (f.present(rotation)) a.resize(a.size() + f.width);
    }, *this);
    position.back() = x;
    velocity.back() = v;
    force.back() = m * gravity;
    radius.back() = r;
    mass.back() = m;
    active.back() = 1;
    if (rotation) omega.back() = w;
}

void ParticleStore::append_from(const ParticleStore& from, std::size_t i) {
    id.push_back(from.id[i]);
    for_each_field([&](const FieldInfo& f, auto& to, const auto& src) {
        if (!f.present(rotation)) return;
        const std::size_t w = f.width;
        to.insert(to.end(), src.begin() + i * w, src.begin() + (i + 1) * w);
    }, *this, from);
}

std::vector<int32_t> ParticleStore::compact(const std::vector<uint8_t>& keep) {
    std::vector<int32_t> old_of_new;
    for (std::size_t i = 0; i < size(); ++i)
        if (keep[i]) old_of_new.push_back(static_cast<int32_t>(i));
    const std::size_t out = old_of_new.size();
    auto squeeze = [&](auto& v, std::size_t w) {
        for (std::size_t k = 0; k < out; ++k)
            for (std::size_t s = 0; s < w; ++s) v[k * w + s] = v[old_of_new[k] * w + s];
        v.resize(out * w);
    };
    squeeze(id, 1);
    for_each_field([&](const FieldInfo& f, auto& v) {
        if (f.present(rotation)) squeeze(v, f.width);
    }, *this);
    return old_of_new;
}

}  // namespace hopper
