#include "io/pack_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "io/hdf5_handle.hpp"

namespace hopper {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
    throw RunError(path + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
}

/// The value of a table cell: path:line:field (field counted from 1), as a compiler says it.
double number(const std::string& text, const std::string& path, int line, int field, const std::string& column) {
    const std::string t = trim(text);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(t.c_str(), &end);
    const std::string where = field > 0 ? std::to_string(line) + ":" + std::to_string(field) : std::to_string(line);
    if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
        throw RunError(path + ":" + where + ": column '" + column + "': '" + t + "' is not a number");
    if (!std::isfinite(v))  // strtod reads nan and inf: a state no run can start from
        throw RunError(path + ":" + where + ": column '" + column + "': '" + t + "' is not a finite number");
    return v;
}

/// Which column holds each quantity: a table's header (names as in `aliases`).
struct Columns {
    int id = -1, x[3] = {-1, -1, -1}, v[3] = {-1, -1, -1}, w[3] = {-1, -1, -1};
    int diameter = -1, radius = -1;
    std::vector<std::string> names;

    static Columns of(const std::vector<std::string>& names, const std::string& path, int line) {
        Columns c;
        c.names = names;
        auto find = [&](std::initializer_list<const char*> candidates) {
            for (const char* cand : candidates)
                for (std::size_t k = 0; k < names.size(); ++k)
                    if (lower(names[k]) == cand) return static_cast<int>(k);
            return -1;
        };
        c.id = find({"id"});
        const char* pos[3][2] = {{"x", "xu"}, {"y", "yu"}, {"z", "zu"}};
        const char* vel[3] = {"vx", "vy", "vz"};
        const char* spin[3][2] = {{"wx", "omegax"}, {"wy", "omegay"}, {"wz", "omegaz"}};
        for (int a = 0; a < 3; ++a) {
            c.x[a] = find({pos[a][0], pos[a][1]});
            c.v[a] = find({vel[a]});
            c.w[a] = find({spin[a][0], spin[a][1]});
        }
        c.diameter = find({"diameter", "d"});
        c.radius = find({"radius", "r"});
        std::string missing;
        for (const auto& [k, name] : {std::pair{c.id, "id"}, {c.x[0], "x"}, {c.x[1], "y"}, {c.x[2], "z"}})
            if (k < 0) missing += std::string(missing.empty() ? "" : ", ") + name;
        if (!missing.empty()) {
            std::string have;
            for (const auto& n : names) have += (have.empty() ? "" : " ") + n;
            fail(path, line, "the columns lack " + missing + " (columns: " + have + ")");
        }
        for (const int* group : {c.v, c.w})
            if ((group[0] >= 0) != (group[1] >= 0) || (group[0] >= 0) != (group[2] >= 0))
                fail(path, line, "a vector column (vx vy vz or wx wy wz) is given only in part");
        return c;
    }

    PackParticle read(const std::vector<std::string>& f, const PackFileSpec& s, int line) const {
        if (f.size() < names.size())
            fail(s.path, line, "has " + std::to_string(f.size()) + " values for " + std::to_string(names.size()) + " columns");
        auto get = [&](int k) { return number(f[k], s.path, line, k + 1, names[k]); };
        PackParticle p;
        const double id_value = get(id);  // the id column (the local must not shadow it)
        if (id_value != static_cast<double>(static_cast<int64_t>(id_value))) fail(s.path, line, "id is not an integer");
        p.id = static_cast<int64_t>(id_value);
        p.position = s.length_unit * Vec3{get(x[0]), get(x[1]), get(x[2])} + s.offset;
        if (v[0] >= 0) p.velocity = s.length_unit * Vec3{get(v[0]), get(v[1]), get(v[2])};
        if (w[0] >= 0) p.angular_velocity = {get(w[0]), get(w[1]), get(w[2])};
        if (diameter >= 0) p.diameter = s.length_unit * get(diameter);
        else if (radius >= 0) p.diameter = 2 * s.length_unit * get(radius);
        return p;
    }
};

std::vector<std::string> split(const std::string& line, bool commas) {
    std::vector<std::string> out;
    if (commas) {
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
    } else {
        std::stringstream ss(line);
        std::string word;
        while (ss >> word) out.push_back(word);
    }
    return out;
}

std::vector<PackParticle> read_csv(const PackFileSpec& s) {
    std::ifstream in(s.path);
    std::string line;
    int n = 0;
    Columns cols;
    bool header = false;
    std::vector<PackParticle> out;
    while (std::getline(in, line)) {
        ++n;
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        if (!header) {
            cols = Columns::of(split(t, true), s.path, n);
            header = true;
            continue;
        }
        out.push_back(cols.read(split(t, true), s, n));
    }
    if (!header) fail(s.path, 0, "no header line (id,x,y,z,...)");
    return out;
}

/// A LAMMPS/LIGGGHTS text dump: the snapshot at TIMESTEP spec.step, or the last.
std::vector<PackParticle> read_lammps(const PackFileSpec& s) {
    std::ifstream in(s.path);
    std::string line;
    int n = 0;
    std::vector<PackParticle> current, chosen;
    int64_t timestep = -1;
    bool found = false;
    while (std::getline(in, line)) {
        ++n;
        const std::string t = trim(line);
        if (t.rfind("ITEM: TIMESTEP", 0) == 0) {
            if (!std::getline(in, line)) fail(s.path, n, "TIMESTEP without a value");
            ++n;
            timestep = static_cast<int64_t>(number(line, s.path, n, 0, "TIMESTEP"));
        } else if (t.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
            if (!std::getline(in, line)) fail(s.path, n, "NUMBER OF ATOMS without a value");
            ++n;
        } else if (t.rfind("ITEM: ATOMS", 0) == 0) {
            const Columns cols = Columns::of(split(t.substr(11), false), s.path, n);
            current.clear();
            std::streampos mark = in.tellg();
            while (std::getline(in, line)) {
                const std::string row = trim(line);
                if (row.rfind("ITEM:", 0) == 0) {
                    in.seekg(mark);
                    break;
                }
                ++n;
                mark = in.tellg();
                if (!row.empty()) current.push_back(cols.read(split(row, false), s, n));
            }
            if (s.step < 0 || timestep == s.step) {
                chosen = current;
                found = true;
            }
        }
    }
    if (!found) {
        if (s.step >= 0) fail(s.path, 0, "has no snapshot of TIMESTEP " + std::to_string(s.step));
        fail(s.path, 0, "has no 'ITEM: ATOMS' section: not a LAMMPS text dump");
    }
    return chosen;
}

/// A LAMMPS data file of atom_style granular: the Atoms section (id type diameter density x y z,
/// anything after them, e.g. image flags, ignored) and the Velocities section (id vx vy vz wx
/// wy wz), each a keyword line, a blank line and then its rows until the next blank line.
std::vector<PackParticle> read_lammps_data(const PackFileSpec& s) {
    std::ifstream in(s.path);
    std::string line;
    int n = 0;
    std::map<int64_t, std::size_t> index_of;
    std::vector<PackParticle> out;
    std::string section;
    bool rows_started = false;
    const std::vector<std::string> atoms{"id", "type", "diameter", "density", "x", "y", "z"};
    const std::vector<std::string> vels{"id", "vx", "vy", "vz", "wx", "wy", "wz"};
    while (std::getline(in, line)) {
        ++n;
        std::string t = trim(line.substr(0, line.find('#')));
        if (t.empty()) {
            if (rows_started) section.clear();  // a section's rows end at a blank line
            continue;
        }
        if (std::isalpha(static_cast<unsigned char>(t[0]))) {
            section = split(t, false).front();
            rows_started = false;
            continue;
        }
        if (section != "Atoms" && section != "Velocities") continue;  // the header, other sections
        rows_started = true;
        const std::vector<std::string> f = split(t, false);
        const auto& names = section == "Atoms" ? atoms : vels;
        if (f.size() < names.size())
            fail(s.path, n, section + " row has " + std::to_string(f.size()) + " values; atom_style granular "
                 "needs " + std::to_string(names.size()) + " (" + (section == "Atoms" ? "id type diameter density x y z"
                                                                                     : "id vx vy vz wx wy wz") + ")");
        auto get = [&](int k) { return number(f[k], s.path, n, k + 1, names[k]); };
        const double idv = get(0);
        if (idv != static_cast<double>(static_cast<int64_t>(idv))) fail(s.path, n, "id is not an integer");
        const int64_t id = static_cast<int64_t>(idv);
        if (section == "Atoms") {
            if (index_of.count(id)) fail(s.path, n, "id " + std::to_string(id) + " is given twice");
            PackParticle p;
            p.id = id;
            p.diameter = s.length_unit * get(2);
            p.position = s.length_unit * Vec3{get(4), get(5), get(6)} + s.offset;
            index_of[id] = out.size();
            out.push_back(p);
        } else {
            const auto it = index_of.find(id);
            if (it == index_of.end()) fail(s.path, n, "velocity of id " + std::to_string(id) + ", which Atoms lacks");
            out[it->second].velocity = s.length_unit * Vec3{get(1), get(2), get(3)};
            out[it->second].angular_velocity = {get(4), get(5), get(6)};
        }
    }
    if (out.empty()) fail(s.path, 0, "has no Atoms section: not a LAMMPS data file of atom_style granular");
    return out;
}

/// A hopper results file's snapshot (spec.step, or the last), without a rough floor's glued
/// spheres; positions in metres (the unit and offset still apply).
std::vector<PackParticle> read_hopper(const PackFileSpec& s) {
    H5Handle f = h5_open_file(s.path, false);
    if (!h5_exists(f, "snapshots")) fail(s.path, 0, "has no /snapshots (run with output.snapshot_every or --stage-snapshots)");
    H5Handle snaps(H5Gopen2(f, "snapshots", H5P_DEFAULT), "snapshots");
    H5G_info_t info;
    h5_check(H5Gget_info(snaps, &info), "reading " + s.path);
    std::map<int64_t, std::string> steps;
    for (hsize_t k = 0; k < info.nlinks; ++k) {
        char name[64];
        H5Lget_name_by_idx(snaps, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
        steps[std::atoll(name)] = name;
    }
    if (steps.empty()) fail(s.path, 0, "has no snapshot");
    const auto it = s.step < 0 ? std::prev(steps.end()) : steps.find(s.step);
    if (it == steps.end()) fail(s.path, 0, "has no snapshot of step " + std::to_string(s.step));
    H5Handle g(H5Gopen2(snaps, it->second.c_str(), H5P_DEFAULT), "snapshot");
    const std::vector<Vec3> x = h5_read_vec3(g, "position"), v = h5_read_vec3(g, "velocity");
    const std::vector<Vec3> w = h5_read_vec3(g, "angular_velocity");
    const std::vector<double> r = h5_read_doubles(g, "radius");
    const std::vector<int64_t> id = h5_read_ints(g, "id");
    const int64_t fixed = h5_read_int_attribute(g, "fixed_particles");
    std::vector<PackParticle> out;
    auto finite = [](Vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); };
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (id[i] < fixed) continue;  // the rough floor is the scene's, not the pack's
        if (!finite(x[i]) || !finite(v[i]) || (i < w.size() && !finite(w[i])) || !std::isfinite(r[i]))
            fail(s.path, 0, "snapshot " + it->second + ": particle id " + std::to_string(id[i]) +
                                " has a value that is not a finite number");
        PackParticle p;
        p.id = id[i] - fixed;
        p.position = s.length_unit * x[i] + s.offset;
        p.velocity = s.length_unit * v[i];
        if (i < w.size()) p.angular_velocity = w[i];
        p.diameter = 2 * s.length_unit * r[i];
        out.push_back(p);
    }
    return out;
}

}  // namespace

std::string pack_format_of(const std::string& path) {
    const std::string ext = lower(std::filesystem::path(path).extension().string());
    if (ext == ".csv") return "csv";
    if (ext == ".dump" || ext == ".lammpstrj" || ext == ".liggghts") return "lammps";
    if (ext == ".data") return "lammps-data";
    if (ext == ".h5" || ext == ".hdf5") return "hopper";
    return "";
}

std::vector<PackParticle> read_pack_file(const PackFileSpec& spec) {
    if (!std::filesystem::exists(spec.path)) fail(spec.path, 0, "no such file");
    const std::string format = spec.format.empty() ? pack_format_of(spec.path) : spec.format;
    std::vector<PackParticle> out;
    if (format == "csv") out = read_csv(spec);
    else if (format == "lammps") out = read_lammps(spec);
    else if (format == "lammps-data") out = read_lammps_data(spec);
    else if (format == "hopper") out = read_hopper(spec);
    else fail(spec.path, 0, "unknown format '" + format + "': give pour.format (csv, lammps, lammps-data or hopper)");
    std::stable_sort(out.begin(), out.end(), [](const PackParticle& a, const PackParticle& b) { return a.id < b.id; });
    for (std::size_t k = 1; k < out.size(); ++k)
        if (out[k].id == out[k - 1].id) fail(spec.path, 0, "id " + std::to_string(out[k].id) + " is given twice");
    if (out.empty()) fail(spec.path, 0, "holds no particle");
    return out;
}

}  // namespace hopper
