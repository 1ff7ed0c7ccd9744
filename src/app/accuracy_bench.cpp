// hopper bench --accuracy: what each setting (precision mode x time step as a fraction of the
// Rayleigh time x stiffness softening) costs and what it changes, against the small-time-step reference with
// the study's material (docs/model.md §8, the study parameters). Probes: head-on impacts of two spheres at 0.05-2 m/s
// (restitution, contact time), an oblique impact on the wall (the tangential force history and
// the rebound), a settled pile in the closed funnel (wall forces against the weight), which
// also gives the cost per particle-step, and (--discharge) the steady discharge rate of a
// wide-orifice hopper, D = 6 d.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "backends/backend_factory.hpp"
#include "core/error.hpp"
#include "model/features.hpp"
#include "model/sim_params.hpp"
#include "sim/pour.hpp"
#include "sim/replica_run.hpp"

namespace hopper {

namespace {

struct Setting {
    double dt_fraction = 0;  ///< of the Rayleigh time of the unsoftened material
    double stiffness = 1;    ///< young_modulus_scale
    std::string precision = "double";
};

/// The study material with the setting's time step and softening; `count` spheres (0: given
/// ones) and the rest of the scene (gravity, funnel, stages) in `body`.
SceneDesc setting_scene(const Setting& s, int count, const std::string& body) {
    return parse_scene(fmt::format(R"(particles:
  {}diameter: 1.0e-3
  density: 2500
  young_modulus: 70.0e9
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
walls:
  young_modulus: 70.0e9
  poisson_ratio: 0.25
  friction: 0.2
  restitution: 0.8
time_step: {} t_R
young_modulus_scale: {}
precision: {}
{})",
                                   count > 0 ? fmt::format("count: {}\n  ", count) : "",
                                   s.dt_fraction, s.stiffness, s.precision, body),
                       "<accuracy benchmark>");
}

/// Two spheres or one, given, no gravity, in a wide funnel whose closed baffle (z = 0) is the
/// wall; `bodies` holds their YAML list entries.
SceneDesc impact_scene(const Setting& s, const std::string& bodies) {
    return setting_scene(s, 0, "funnel:\n  diameter: 40 d\n  orifice_diameter: 6 d\ngravity: 0\n"
                            "stages: [pour]\npour:\n  mode: given\n  particles:\n" + bodies);
}

/// A backend with the scene's given particles, baffle closed.
std::unique_ptr<Backend> loaded(const SceneDesc& scene, BackendKind kind) {
    auto backend = make_backend(kind, derive_features(scene), make_sim_params(scene));
    SimState state;
    state.particles.rotation = derive_features(scene).friction;
    Pourer(scene, 0).insert(state.particles, -1e300);
    backend->load(state);
    backend->set_baffle(true);
    return backend;
}

struct ContactRecord {
    double contact_time = 0;
    std::vector<double> fn, ft;  ///< normal and tangential force on sphere 0, each contact step
    SimState after;              ///< once the contact has opened
};

/// Steps one at a time until the first contact opens again; `overlap` of a state. The contact
/// time is found between steps: the overlap's zero crossings interpolated linearly at both ends.
template <class Overlap>
ContactRecord record_contact(Backend& backend, double dt, Overlap overlap) {
    ContactRecord out;
    StepCounters c;
    int64_t steps = 0;
    double previous = 0, opened_at = 0;  // the overlap one step earlier; the crossing into contact
    for (int64_t k = 0; k < 2000000; ++k) {
        backend.advance(1, c);
        SimState st;
        backend.store(st);
        const ParticleStore& p = st.particles;
        const double now = overlap(p);
        if (now > 0) {
            if (steps++ == 0) opened_at = k - now / (now - previous);
            out.fn.push_back(p.force[0].z);
            out.ft.push_back(p.force[0].x);
        } else if (steps > 0) {
            const double closed_at = k - 1 + previous / (previous - now);
            out.contact_time = (closed_at - opened_at) * dt;
            out.after = std::move(st);
            return out;
        }
        previous = now;
    }
    throw RunError("accuracy benchmark: an impact never ended");
}

struct HeadOn {
    double restitution = 0, contact_time = 0;
};

/// Two spheres meeting head-on at relative speed v along x, R/1000 apart.
HeadOn head_on(const Setting& s, double v, BackendKind kind) {
    const double R = 0.5e-3, x = R * 1.001;
    const SceneDesc scene = impact_scene(
        s, fmt::format("    - {{position: [{}, 0, 0.01], velocity: [{}, 0, 0]}}\n"
                       "    - {{position: [{}, 0, 0.01], velocity: [{}, 0, 0]}}\n",
                       -x, v / 2, x, -v / 2));
    auto backend = loaded(scene, kind);
    const ContactRecord r = record_contact(*backend, scene.time_step, [&](const ParticleStore& p) {
        return p.radius[0] + p.radius[1] - norm(p.position[1] - p.position[0]);
    });
    const ParticleStore& p = r.after.particles;
    return {(p.velocity[1].x - p.velocity[0].x) / v, r.contact_time};
}

struct Oblique {
    double impulse_ratio = 0;      ///< tangential / normal impulse on the sphere
    double spin = 0;               ///< omega R / v_t0 after the rebound
    std::vector<double> ft_shape;  ///< F_t / max F_n at 40 points of t / t_c
};

/// One sphere on the wall at 1 m/s, 45 degrees from the normal, no spin.
Oblique oblique(const Setting& s, BackendKind kind) {
    const double R = 0.5e-3, v = 1.0, a = M_PI / 4;
    const SceneDesc scene = impact_scene(
        s, fmt::format("    - {{position: [0, 0, {}], velocity: [{}, 0, {}]}}\n", R * 1.001,
                       v * std::sin(a), -v * std::cos(a)));
    auto backend = loaded(scene, kind);
    const ContactRecord r = record_contact(*backend, scene.time_step,
                                           [&](const ParticleStore& p) { return p.radius[0] - p.position[0].z; });
    Oblique out;
    double jn = 0, jt = 0, fn_max = 0;
    for (std::size_t k = 0; k < r.fn.size(); ++k) {
        jn += r.fn[k];
        jt += r.ft[k];
        fn_max = std::max(fn_max, r.fn[k]);
    }
    out.impulse_ratio = jt / jn;
    out.spin = r.after.particles.omega[0].y * R / (v * std::sin(a));
    const std::size_t n = r.fn.size();
    for (int k = 0; k < 40; ++k) {  // linear interpolation of the sampled curve at t / t_c
        const double pos = (k + 0.5) / 40 * n - 0.5;
        const std::size_t i = static_cast<std::size_t>(std::clamp(pos, 0.0, double(n - 1)));
        const std::size_t j = std::min(i + 1, n - 1);
        const double w = std::clamp(pos - double(i), 0.0, 1.0);
        out.ft_shape.push_back(((1 - w) * r.ft[i] + w * r.ft[j]) / fn_max);
    }
    return out;
}

struct Pile {
    double balance = 0;             ///< |sum of the total forces| / weight: the walls' share missing
    double us_per_particle_step = 0;
    int64_t steps = 0;
};

/// 500 spheres dropped as a lattice into a 10 d funnel, settled on the closed baffle (study
/// settle rule); the sum of the particles' total forces (weight + contacts; pair forces cancel)
/// is what the walls fail to carry of the weight.
Pile pile(const Setting& s, BackendKind kind) {
    SceneDesc scene = setting_scene(s, 500, R"(funnel:
  diameter: 10 d
  orifice_diameter: 3 d
stages: [pour, settle]
pour:
  mode: lattice
  height: 14 d
  seed: 3
settle:
  kinetic_energy: 6.5e-13
  max_time: 0.5
)");
    ReplicaRun run(scene, make_backend(kind, derive_features(scene), make_sim_params(scene)));
    const auto t0 = std::chrono::steady_clock::now();
    const ReplicaResult r = run.run();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // the total force averaged over 10 ms after settling: the pile's remaining vibration
    // averages out, what stays is force the walls do not carry
    Backend& backend = run.backend();
    StepCounters c = run.stage().counters;
    const int64_t chunk = 100, chunks = static_cast<int64_t>(std::ceil(0.01 / scene.time_step / chunk));
    Vec3 total{};
    SimState st;
    for (int64_t k = 0; k < chunks; ++k) {
        backend.advance(chunk, c);
        backend.store(st);
        for (std::size_t i = 0; i < st.particles.size(); ++i)
            total = total + st.particles.force[i] * (1.0 / double(chunks));
    }
    double weight = 0;  // nothing enters or leaves the closed funnel
    for (std::size_t i = 0; i < st.particles.size(); ++i) weight += st.particles.mass[i] * scene.gravity;
    return {norm(total) / weight, 1e6 * wall / (double(r.steps) * scene.count), r.steps};
}

/// 2,000 spheres settled in a 20 d funnel, then the orifice of 6 d opened: the discharge rate
/// [particles/s] while 10 % to 50 % of them leave (past the start-up, the fill still above the
/// orifice's reach), counted from the exits below the orifice.
double discharge_rate(const Setting& s, BackendKind kind) {
    const SceneDesc scene = setting_scene(s, 2000, R"(funnel:
  diameter: 20 d
  orifice_diameter: 6 d
stages: [pour, settle]
pour:
  mode: lattice
  height: 16 d
  seed: 4
settle:
  kinetic_energy: 6.5e-13
  max_time: 0.5
)");
    ReplicaRun run(scene, make_backend(kind, derive_features(scene), make_sim_params(scene)));
    run.run();
    Backend& backend = run.backend();
    StepCounters c = run.stage().counters;
    backend.set_baffle(false);
    const int64_t opened = c.step, start_exits = c.exits;
    const int64_t chunk = std::max<int64_t>(1, static_cast<int64_t>(1e-4 / scene.time_step));
    int64_t step_10 = -1;
    for (int64_t k = 0; k < 100000; ++k) {
        backend.advance(chunk, c);
        const int64_t out = c.exits - start_exits;
        if (step_10 < 0 && out >= scene.count / 10) step_10 = c.step;
        if (out >= scene.count / 2)
            return double(out - scene.count / 10) / (double(c.step - step_10) * scene.time_step);
        if ((c.step - opened) * scene.time_step > 2.0) break;
    }
    throw RunError("accuracy benchmark: the D = 6 d hopper did not discharge half its particles in 2 s");
}

struct Outcome {
    std::vector<HeadOn> head_on;
    Oblique oblique;
    Pile pile;
    double discharge_rate = 0;  ///< particles/s (0: not measured)
    double dt = 0;
};

const std::vector<double> kSpeeds = {0.05, 0.2, 0.5, 1.0, 2.0};

Outcome measure(const Setting& s, BackendKind kind, bool with_pile, bool with_discharge) {
    Outcome o;
    for (const double v : kSpeeds) o.head_on.push_back(head_on(s, v, kind));
    o.oblique = oblique(s, kind);
    if (with_pile) o.pile = pile(s, kind);
    if (with_discharge) o.discharge_rate = discharge_rate(s, kind);
    o.dt = impact_scene(s, "    - {position: [0, 0, 0.01]}\n").time_step;
    return o;
}

double relative(double x, double ref) { return std::fabs(x - ref) / std::fabs(ref); }

}  // namespace

int bench_accuracy(const BenchOptions& o) {
    const BackendKind kind = parse_backend(o.backend);
    const Setting reference{o.reference_dt_fraction, 1, "double"};
    fmt::print("# hopper accuracy benchmark, {} backend; reference: double precision, dt = {:g} "
               "t_R, E = 70 GPa (docs/model.md §8, the study parameters)\n",
               backend_name(kind), reference.dt_fraction);
    fmt::print("# errors are relative to the reference; restitution and contact time: the worst "
               "over head-on impacts at {} m/s; oblique: 45 deg at 1 m/s on the wall; pile: 500 "
               "spheres settled in the closed funnel\n",
               fmt::join(kSpeeds, ", "));
    std::fflush(stdout);
    const Outcome ref = measure(reference, kind, o.accuracy_pile, o.accuracy_discharge);
    std::FILE* csv = o.csv.empty() ? nullptr : std::fopen(o.csv.c_str(), "w");
    if (!o.csv.empty() && !csv) throw RunError("cannot write " + o.csv);
    if (csv)
        std::fprintf(csv, "backend,precision,dt_fraction,stiffness_scale,dt,restitution_error,"
                          "contact_time_error,impulse_ratio_error,spin_error,tangential_shape_error,"
                          "pile_balance,discharge_rate_error,us_per_particle_step,"
                          "cost_per_simulated_second\n");
    fmt::print("| precision | dt / t_R | E scale | dt [s] | restitution | contact time | J_t/J_n | rebound "
               "spin | F_t(t/t_c) | pile: walls vs weight | discharge rate D = 6 d | us per particle-step "
               "| CPU/GPU-s per particle per simulated s |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::vector<Setting> settings{reference};  // the reference's own row first (its noise)
    const std::vector<std::string> precisions = o.precisions.empty() ? std::vector<std::string>{"double"} : o.precisions;
    for (const std::string& precision : precisions)
        for (const double stiffness : o.stiffness_scales)
            for (const double fraction : o.dt_fractions)
                if (fraction != reference.dt_fraction || stiffness != 1 || precision != "double")
                    settings.push_back({fraction, stiffness, precision});
    for (const Setting& s : settings) {
        const double fraction = s.dt_fraction, stiffness = s.stiffness;
        const Outcome m = &s == &settings.front() ? ref : measure(s, kind, o.accuracy_pile, o.accuracy_discharge);
        double e_err = 0, tc_err = 0, shape_err = 0;
        for (std::size_t k = 0; k < kSpeeds.size(); ++k) {
            e_err = std::max(e_err, relative(m.head_on[k].restitution, ref.head_on[k].restitution));
            tc_err = std::max(tc_err, relative(m.head_on[k].contact_time, ref.head_on[k].contact_time));
        }
        for (std::size_t k = 0; k < m.oblique.ft_shape.size(); ++k)
            shape_err = std::max(shape_err, std::fabs(m.oblique.ft_shape[k] - ref.oblique.ft_shape[k]));
        const double j_err = relative(m.oblique.impulse_ratio, ref.oblique.impulse_ratio);
        const double w_err = relative(m.oblique.spin, ref.oblique.spin);
        const double per_second = m.pile.us_per_particle_step * 1e-6 / m.dt;
        const double rate_err = o.accuracy_discharge ? relative(m.discharge_rate, ref.discharge_rate) : 0;
        // without the pile nothing is timed: its columns say so rather than print zeros
        const bool piled = o.accuracy_pile;
        fmt::print("| {} | {:g} | {:g} | {:.3g} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {} "
                   "| {} | {} | {} |\n",
                   s.precision, fraction, stiffness, m.dt, e_err, tc_err, j_err, w_err, shape_err,
                   piled ? fmt::format("{:.2e}", m.pile.balance) : "-",
                   o.accuracy_discharge ? fmt::format("{:.2e} ({:.0f}/s)", rate_err, m.discharge_rate) : "-",
                   piled ? fmt::format("{:.3f}", m.pile.us_per_particle_step) : "-",
                   piled ? fmt::format("{:.3g}", per_second) : "-");
        if (csv)
            std::fprintf(csv, "%s,%s,%g,%g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n",
                         backend_name(kind), s.precision.c_str(), fraction, stiffness, m.dt, e_err, tc_err, j_err,
                         w_err, shape_err, m.pile.balance, rate_err, m.pile.us_per_particle_step, per_second);
        std::fflush(stdout);
    }
    if (csv) std::fclose(csv);
    return 0;
}

}  // namespace hopper
