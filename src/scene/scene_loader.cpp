#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/error.hpp"
#include "core/fnv1a.hpp"
#include "io/pack_file.hpp"
#include "physics/timestep.hpp"
#include "scene/funnel_shape.hpp"
#include "scene/initial_overlaps.hpp"
#include "scene/rough_floor.hpp"
#include "scene/scene.hpp"
#include "scene/timestep_analysis.hpp"
#include "scene/yaml_reader.hpp"

namespace hopper {

namespace {
Real sphere_mass(Real density, Real r) { return density * (4.0 / 3.0) * M_PI * r * r * r; }
}  // namespace

Real SceneDesc::particle_mass() const { return sphere_mass(density, radius()); }

Real SceneDesc::given_radius(std::size_t k) const {
    return given.at(k).diameter > 0 ? given[k].diameter / 2 : radius();
}

Real SceneDesc::given_mass(std::size_t k) const {
    return sphere_mass(given.at(k).density > 0 ? given[k].density : density, given_radius(k));
}

Real SceneDesc::max_radius() const {
    Real r = radius();
    for (std::size_t k = 0; k < given.size(); ++k) r = std::max(r, given_radius(k));
    return r;
}

const char* precision_name(Precision p) {
    switch (p) {
        case Precision::Mixed: return "mixed";
        case Precision::Float: return "float";
        default: return "double";
    }
}

std::optional<Precision> precision_from_name(const std::string& name) {
    for (const Precision p : {Precision::Double, Precision::Mixed, Precision::Float})
        if (name == precision_name(p)) return p;
    return std::nullopt;
}

namespace {

void require(bool ok, YamlSection& sec, const std::string& key, const std::string& message) {
    if (!ok) sec.fail(key, message);
}

MaterialDesc read_material(YamlSection& sec, const MaterialDesc& fallback) {
    MaterialDesc m;
    m.young_modulus = sec.number("young_modulus", fallback.young_modulus);
    m.poisson_ratio = sec.number("poisson_ratio", fallback.poisson_ratio);
    m.friction = sec.number("friction", fallback.friction);
    m.restitution = sec.number("restitution", fallback.restitution);
    require(m.young_modulus > 0, sec, "young_modulus", "must be positive (in Pa, e.g. 70e9)");
    require(m.poisson_ratio >= 0 && m.poisson_ratio < 0.5, sec, "poisson_ratio",
            "must lie in [0, 0.5)");
    require(m.friction >= 0, sec, "friction", "must be >= 0 (0 = frictionless)");
    require(m.restitution > 0 && m.restitution <= 1, sec, "restitution",
            "must lie in (0, 1] (1 = elastic)");
    return m;
}

void read_given_particles(YamlSection& pour, SceneDesc& s) {
    YAML::Node list = pour.raw("particles");
    if (!list) pour.fail("particles", "mode 'given' needs a 'particles' list");
    if (!list.IsSequence()) pour.fail("particles", "expected a list of {position, velocity}");
    for (std::size_t k = 0; k < list.size(); ++k) {
        YamlSection item(list[k], pour.file(), fmt::format("pour.particles[{}]", k), s.diameter);
        GivenParticle p;
        p.line = item.line();
        if (!item.has("position")) item.fail("position", "each particle needs a position [x, y, z]");
        // positions accept lengths with units, one per component
        YAML::Node pos = item.raw("position");
        if (!pos.IsSequence() || pos.size() != 3) item.fail("position", "expected [x, y, z]");
        Real c[3];
        for (int a = 0; a < 3; ++a) {
            try {
                c[a] = parse_length(pos[a].Scalar(), s.diameter);
            } catch (const std::invalid_argument& e) {
                item.fail("position", e.what());
            }
        }
        p.position = {c[0], c[1], c[2]};
        p.velocity = item.vector3("velocity", {});
        p.angular_velocity = item.vector3("angular_velocity", {});
        // spheres of other sizes (Chung & Ooi test 8): the same material, their own size
        p.diameter = item.length("diameter", 0);
        p.density = item.number("density", 0);
        if (item.has("diameter"))
            require(p.diameter > 0, item, "diameter", "must be positive (in metres, or in d)");
        if (item.has("density")) require(p.density > 0, item, "density", "must be positive (kg/m^3)");
        item.reject_unknown_keys();
        s.given.push_back(p);
    }
}

/// pour.mode file: the particles of a pack file (io/pack_file.hpp), in the scene's given list.
void read_pack_particles(YamlSection& pour, SceneDesc& s) {
    PackFileSpec spec;
    const std::string file = pour.text("file", "");
    if (file.empty()) pour.fail("file", "mode 'file' needs pour.file: a CSV, LAMMPS dump or hopper snapshot");
    std::filesystem::path path = file;
    if (path.is_relative() && !s.path.empty()) path = std::filesystem::path(s.path).parent_path() / path;
    spec.path = path.string();
    if (pour.has("format"))  // else from the file's extension
        spec.format = pour.choice<std::string>(
            "format", "", {{"csv", "csv"}, {"lammps", "lammps"}, {"lammps-data", "lammps-data"}, {"hopper", "hopper"}},
            "a pack format");
    if (spec.format.empty() && pack_format_of(spec.path).empty())
        pour.fail("file", "its extension names no format: give pour.format (csv, lammps, lammps-data or hopper)");
    spec.length_unit = pour.choice<Real>("units", "m", {{"m", 1}, {"mm", 1e-3}, {"d", s.diameter}},
                                         "a unit of the file's lengths and speeds");
    spec.offset = pour.vector3("offset", {});
    spec.step = pour.integer("step", -1);
    std::vector<PackParticle> pack;
    try {
        pack = read_pack_file(spec);
    } catch (const RunError& e) {
        pour.fail("file", e.what());
    }
    const int line = pour.line_of("file");
    for (const PackParticle& q : pack) {
        GivenParticle p;
        p.position = q.position;
        p.velocity = q.velocity;
        p.angular_velocity = q.angular_velocity;
        // a diameter within a part in 1e6 of the scene's is the scene's (no size mixture)
        if (q.diameter > 0 && std::fabs(q.diameter - s.diameter) > 1e-6 * s.diameter) p.diameter = q.diameter;
        p.line = line;
        p.source_id = q.id;
        s.given.push_back(p);
    }
    s.pour_file = spec.path;
    // the scene's identity (results files, studies, checkpoints) covers the pack's content
    std::ifstream in(spec.path, std::ios::binary);
    const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    s.text += fmt::format("\n# pour.file {} (FNV-1a {:016x})\n", spec.path, fnv1a(content.data(), content.size()));
}

}  // namespace

SceneDesc parse_scene(const std::string& text, const std::string& path) {
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        throw SceneError(path, e.mark.line + 1, "not valid YAML: " + e.msg);
    }
    SceneDesc s;
    s.path = path;
    s.text = text;
    if (!root.IsMap()) throw SceneError(path, 1, "a scene file must be a YAML mapping");
    reject_duplicate_keys(root, path);
    YamlSection top(root, path, "", s.diameter);

    // particles first: the diameter is the unit of "<x> d" lengths everywhere else
    YamlSection particles = top.section("particles");
    s.count = particles.integer("count", -1);
    s.diameter = particles.length("diameter", s.diameter);
    require(s.diameter > 0, particles, "diameter", "must be positive (in metres, e.g. 1e-3)");
    particles.set_diameter(s.diameter);
    top.set_diameter(s.diameter);
    s.density = particles.number("density", s.density);
    require(s.density > 0, particles, "density", "must be positive (kg/m^3)");
    s.particle = read_material(particles, MaterialDesc{});
    particles.reject_unknown_keys();
    YamlSection walls = top.section("walls");
    s.wall = read_material(walls, s.particle);
    walls.reject_unknown_keys();
    YamlSection contact = top.section("contact");
    s.clamp_tensile = contact.boolean("clamp_tensile", false);
    s.cap_spring_only = contact.choice<bool>("friction_cap", "total",
                                             {{"total", false, "docs/model.md §4: the total force"},
                                              {"spring", true, "the spring alone"}},
                                             "a friction cap");
    contact.reject_unknown_keys();

    YamlSection funnel = top.section("funnel");
    funnel.set_diameter(s.diameter);
    s.funnel_diameter = funnel.length("diameter", 15 * s.diameter);
    s.orifice_diameter = funnel.length("orifice_diameter", 3 * s.diameter);
    s.cone_angle_deg = funnel.number("cone_angle", 0);
    s.cylinder_wall_speed = funnel.number("cylinder_wall_speed", 0);
    s.rough_floor = funnel.choice<bool>("floor", "smooth",
                                        {{"smooth", false, "the plane"}, {"rough", true, "a layer of glued spheres on it"}},
                                        "a floor");
    funnel.reject_unknown_keys();
    require(s.funnel_diameter > 0, funnel, "diameter", "must be positive");
    require(s.orifice_diameter > 0, funnel, "orifice_diameter", "must be positive");
    require(s.orifice_diameter < s.funnel_diameter, funnel, "orifice_diameter",
            fmt::format("the orifice ({:.4g} m) is not narrower than the funnel ({:.4g} m); make "
                        "it smaller than funnel.diameter",
                        s.orifice_diameter, s.funnel_diameter));
    require(s.orifice_diameter > s.diameter, funnel, "orifice_diameter",
            fmt::format("the orifice ({:.4g} m) is not wider than a particle ({:.4g} m): nothing "
                        "can flow out",
                        s.orifice_diameter, s.diameter));
    require(s.funnel_diameter > 2 * s.diameter, funnel, "diameter",
            "the funnel must be wider than two particle diameters");
    require(s.cone_angle_deg >= 0 && s.cone_angle_deg < 90, funnel, "cone_angle",
            "must lie in [0, 90) degrees from the horizontal (0 = flat bottom)");
    require(!s.rough_floor || s.cone_angle_deg == 0, funnel, "floor",
            "a rough floor lies on a flat bottom: set cone_angle to 0 or the floor to smooth");
    require(!s.rough_floor || s.funnel_diameter - s.orifice_diameter >= 4 * s.diameter, funnel, "floor",
            "a rough floor needs a ring at least two particle diameters wide between the orifice "
            "and the cylinder");
    require(std::abs(s.cylinder_wall_speed) <= 1, funnel, "cylinder_wall_speed",
            "must be at most 1 m/s in size: the sliding wall mobilises a pile's wall friction "
            "slowly (a Janssen test uses ~1 mm/s)");

    s.gravity = top.number("gravity", s.gravity);
    require(s.gravity >= 0, top, "gravity", "must be >= 0 (it acts along -z)");
    // the time step in seconds or as a fraction of the Rayleigh time, "<x> t_R" (docs/model.md
    // 7.1), for the material as written; a stiffness softening then scales it by
    // scale^(-2/5), which keeps dt / t_c (docs/model.md §6)
    const std::string dt_text = top.text("time_step", "");
    if (dt_text.size() > 3 && dt_text.substr(dt_text.size() - 3) == "t_R") {
        try {
            s.time_step_rayleigh = std::stod(dt_text.substr(0, dt_text.size() - 3));
        } catch (const std::exception&) {
            top.fail("time_step", "'" + dt_text + "': a fraction of the Rayleigh time is written '0.5 t_R'");
        }
        require(s.time_step_rayleigh > 0, top, "time_step", "the fraction of t_R must be positive");
        s.time_step_given = s.time_step_rayleigh * rayleigh_time(s.radius(), s.density,
                                                                 s.particle.young_modulus,
                                                                 s.particle.poisson_ratio);
    } else if (!dt_text.empty()) {
        s.time_step_given = top.number("time_step", s.time_step);
    }
    require(s.time_step_given > 0, top, "time_step", "must be positive (seconds, or '<x> t_R')");
    s.young_modulus_scale = top.number("young_modulus_scale", 1);
    require(s.young_modulus_scale > 0 && s.young_modulus_scale <= 1, top, "young_modulus_scale",
            "must lie in (0, 1]: the factor that softens E (0.01 = a hundred times softer)");
    s.particle.young_modulus *= s.young_modulus_scale;
    if (std::isfinite(s.wall.young_modulus)) s.wall.young_modulus *= s.young_modulus_scale;
    s.time_step = s.time_step_given * std::pow(s.young_modulus_scale, -0.4);
    const bool auto_skin = top.text("neighbor_skin", "") == "auto";  // resolved once the pour is read
    if (!auto_skin) {
        s.neighbor_skin = top.length("neighbor_skin", 0.1 * s.diameter);
        require(s.neighbor_skin > 0 && s.neighbor_skin <= s.diameter, top, "neighbor_skin",
                "must lie in (0, d], or auto; 0.1 d is a good value");
    }

    const std::string precision = top.text("precision", "double");
    if (const auto mode = precision_from_name(precision)) s.precision = *mode;
    else top.fail("precision", "'" + precision + "' is not a precision mode: use double, mixed or float");

    const auto stages = top.text_list("stages", {"pour", "settle", "discharge"});
    s.run_settle = s.run_discharge = false;
    if (stages.empty() || stages.front() != "pour")
        top.fail("stages", "the first stage must be 'pour'");
    const char* order[] = {"pour", "settle", "discharge"};
    std::size_t next = 0;
    for (const auto& st : stages) {
        while (next < 3 && st != order[next]) ++next;
        if (next == 3)
            top.fail("stages", "'" + st + "' is not a stage or out of order; stages are, in "
                               "order: pour, settle, discharge");
        if (st == "settle") s.run_settle = true;
        if (st == "discharge") s.run_discharge = true;
        ++next;
    }

    YamlSection pour = top.section("pour");
    // 'file' is a given list read from a pack file
    struct PourSource {
        PourMode mode;
        bool from_file;
    };
    const PourSource source = pour.choice<PourSource>("mode", "layers",
                                                      {{"layers", {PourMode::Layers, false}},
                                                       {"lattice", {PourMode::Lattice, false}},
                                                       {"given", {PourMode::Given, false}},
                                                       {"file", {PourMode::Given, true}}},
                                                      "a pour mode");
    s.pour_mode = source.mode;
    s.pour_height = pour.length("height", 40 * s.diameter);
    s.pour_speed = pour.number("speed", s.pour_speed);
    s.pour_speed_spread = pour.number("speed_spread", s.pour_speed_spread);
    const int64_t seed = pour.integer("seed", 1);
    require(seed >= 0, pour, "seed", "must be >= 0");
    s.seed = static_cast<uint64_t>(seed);
    require(s.pour_speed >= 0, pour, "speed", "must be >= 0 (downward speed, m/s)");
    require(s.pour_speed_spread >= 0, pour, "speed_spread", "must be >= 0 (m/s)");
    if (s.pour_mode == PourMode::Given) {
        s.overlap_tolerance = pour.length("overlap_tolerance", 1e-3 * s.diameter);
        require(s.overlap_tolerance >= 0 && s.overlap_tolerance < 0.1 * s.diameter, pour, "overlap_tolerance",
                "must lie in [0, 0.1 d): how far given particles may overlap each other and the walls");
        if (source.from_file) read_pack_particles(pour, s);
        else read_given_particles(pour, s);
    }
    pour.reject_unknown_keys();

    YamlSection settle = top.section("settle");
    s.settle_kinetic_energy = settle.number("kinetic_energy", -1);
    s.settle_max_time = settle.number("max_time", s.settle_max_time);
    s.settle_open_at = settle.number("open_at", s.settle_open_at);
    settle.reject_unknown_keys();
    if (s.settle_kinetic_energy < 0)  // default: mean speed 1 mm/s, ~1 % of sqrt(g d)
        s.settle_kinetic_energy = 0.5 * s.particle_mass() * 1e-6;
    require(s.settle_max_time > 0, settle, "max_time", "must be positive (seconds)");
    require(s.settle_open_at >= 0, settle, "open_at",
            "must be >= 0 (seconds since the pour began; 0 = the kinetic-energy rule)");

    YamlSection dis = top.section("discharge");
    s.exit_depth = dis.length("exit_depth", 1 * s.diameter);
    s.removal_depth = dis.length("removal_depth", 5 * s.diameter);
    s.clog_window = dis.number("clog_window", s.clog_window);
    s.clog_speed = dis.number("clog_speed", s.clog_speed);
    s.clog_region = dis.number("clog_region", s.clog_region);
    s.rest_window = dis.number("rest_window", s.rest_window);
    s.rest_speed = dis.number("rest_speed", s.rest_speed);
    s.stop_at_rest = dis.boolean("stop_at_rest", s.stop_at_rest);
    s.discharge_time_limit = dis.number("time_limit", s.discharge_time_limit);
    dis.reject_unknown_keys();
    require(s.exit_depth > 0, dis, "exit_depth", "must be positive");
    require(s.removal_depth > s.exit_depth + s.diameter, dis, "removal_depth",
            "must exceed exit_depth by more than a diameter, so a particle is counted before "
            "it is removed");
    require(s.clog_window > 0, dis, "clog_window", "must be positive (seconds)");
    require(s.clog_speed > 0, dis, "clog_speed", "must be positive (m/s)");
    require(s.clog_region > 0, dis, "clog_region", "must be positive (orifice diameters)");
    require(s.rest_window > 0, dis, "rest_window", "must be positive (seconds)");
    require(s.rest_speed >= 0, dis, "rest_speed", "must be >= 0 (m/s; 0: no early clog)");
    require(s.rest_speed <= s.clog_speed, dis, "rest_speed",
            "must not exceed clog_speed (at rest is stricter than the window's test)");
    require(s.rest_window <= s.clog_window, dis, "rest_window", "must not exceed clog_window");
    require(s.discharge_time_limit > s.clog_window, dis, "time_limit",
            "must be longer than the clog window");

    YamlSection decomp = top.section("decomposition");
    s.decomposition_graph = decomp.choice<bool>("method", "slabs", {{"slabs", false}, {"graph", true}},
                                                "a decomposition");
    s.rebalance_every = decomp.integer("rebalance_every", s.rebalance_every);
    require(s.rebalance_every >= 0, decomp, "rebalance_every", "must be >= 0 (0: never)");
    decomp.reject_unknown_keys();

    YamlSection out = top.section("output");
    s.check_every = out.integer("check_every", s.check_every);
    s.snapshot_every = out.integer("snapshot_every", 0);
    out.reject_unknown_keys();
    require(s.check_every >= 1, out, "check_every", "must be >= 1 step");
    require(s.snapshot_every >= 0, out, "snapshot_every", "must be >= 0 (0 = no snapshots)");
    if (s.snapshot_every % s.check_every != 0)
        out.fail("snapshot_every", fmt::format("must be a multiple of check_every ({})",
                                               s.check_every));
    top.reject_unknown_keys();

    // cross-checks between sections
    const FunnelShape shape = funnel_shape(s);
    if (s.pour_mode == PourMode::Given) {
        if (s.count >= 0 && s.count != static_cast<int64_t>(s.given.size()))
            particles.fail("count", fmt::format("is {} but {} holds {}; drop count or make them agree",
                                                s.count, s.pour_file.empty() ? "pour.particles" : s.pour_file,
                                                s.given.size()));
        s.count = static_cast<int64_t>(s.given.size());
        if (s.count == 0) pour.fail("particles", "the list is empty");
        const InitialOverlaps o = check_initial_overlaps(s, pour.line_of(s.pour_file.empty() ? "particles" : "file"));
        if (o.pairs > 0 || o.walls > 0) s.initial_overlaps = o.describe(s);
    } else {
        require(s.count > 0, particles, "count", "must be a positive number of particles");
        const Real bottom = std::max(shape.cone_top_z, floor_top(s));
        require(s.pour_height >= bottom + s.diameter, pour, "height",
                fmt::format("the insertion plane ({:.4g} m) must lie at least a diameter above "
                            "the {} ({:.4g} m)",
                            s.pour_height, s.rough_floor ? "rough floor's top" : "cone top", bottom));
        const double capacity = shape.capacity(s.pour_height, s.radius(), s.pour_mode);
        if (static_cast<double>(s.count) > capacity)
            particles.fail("count",
                           fmt::format("{} particles cannot fit below the insertion plane at "
                                       "{:.4g} m (room for about {:.0f}); raise pour.height or "
                                       "lower the count",
                                       s.count, s.pour_height, capacity));
    }

    if (auto_skin) s.neighbor_skin = auto_neighbor_skin(s);
    const TimestepAnalysis ts = analyse_timestep(s);
    if (ts.unstable())
        top.fail("time_step",
                 fmt::format("{:.3e} s cannot be stable for this material: the velocity-Verlet "
                             "limit at the expected impact speed {:.2f} m/s is {:.3e} s and a "
                             "collision lasts {:.1f} steps (need >= {:.0f}); use at most {:.3e} s",
                             s.time_step, ts.impact_speed, ts.stability_limit,
                             ts.steps_per_collision, TimestepAnalysis::kMinStepsPerCollision,
                             std::min(ts.stability_limit,
                                      std::min(ts.contact_time_pp, ts.contact_time_pw) /
                                          TimestepAnalysis::kMinStepsPerCollision)));
    return s;
}

SceneDesc load_scene(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw SceneError(path, 0, "cannot open the scene file");
    std::stringstream buf;
    buf << in.rdbuf();
    return parse_scene(buf.str(), path);
}

}  // namespace hopper
