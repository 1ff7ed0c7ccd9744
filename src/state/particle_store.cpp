#include "state/particle_store.hpp"


namespace hopper {

void ParticleStore::reserve(std::size_t n) {
    id.reserve(n);
    position.reserve(n);
    velocity.reserve(n);
    force.reserve(n);
    radius.reserve(n);
    mass.reserve(n);
    active.reserve(n);
    exited.reserve(n);
    if (rotation) {
        omega.reserve(n);
        torque.reserve(n);
        wall_history.reserve(n * kWallSlots);
    }
}

void ParticleStore::append(int64_t pid, Vec3 x, Vec3 v, Vec3 w, Real r, Real m, Vec3 gravity) {
    id.push_back(pid);
    position.push_back(x);
    velocity.push_back(v);
    force.push_back(m * gravity);
    radius.push_back(r);
    mass.push_back(m);
    active.push_back(1);
    exited.push_back(0);
    if (rotation) {
        omega.push_back(w);
        torque.push_back({});
        for (int k = 0; k < kWallSlots; ++k) wall_history.push_back({});
    }
}

std::vector<int32_t> ParticleStore::compact(const std::vector<uint8_t>& keep) {
    std::vector<int32_t> old_of_new;
    std::size_t out = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        if (!keep[i]) continue;
        old_of_new.push_back(static_cast<int32_t>(i));
        id[out] = id[i];
        position[out] = position[i];
        velocity[out] = velocity[i];
        force[out] = force[i];
        radius[out] = radius[i];
        mass[out] = mass[i];
        active[out] = active[i];
        exited[out] = exited[i];
        if (rotation) {
            omega[out] = omega[i];
            torque[out] = torque[i];
            for (int k = 0; k < kWallSlots; ++k)
                wall_history[out * kWallSlots + k] = wall_history[i * kWallSlots + k];
        }
        ++out;
    }
    auto shrink = [out](auto& v) { v.resize(out); };
    shrink(id), shrink(position), shrink(velocity), shrink(force), shrink(radius), shrink(mass);
    shrink(active), shrink(exited);
    if (rotation) {
        shrink(omega), shrink(torque);
        wall_history.resize(out * kWallSlots);
    }
    return old_of_new;
}

}  // namespace hopper
