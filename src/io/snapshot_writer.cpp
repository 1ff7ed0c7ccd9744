#include "io/snapshot_writer.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "physics/particle_forces.hpp"

namespace hopper {

SnapshotWriter::SnapshotWriter(ResultsFile& file) : m_file(file) {}

void SnapshotWriter::write(const ParticleStore& p, int64_t step, double time) {
    // only particles still in the simulation
    std::vector<Vec3> x, v, w;
    std::vector<double> r;
    std::vector<int64_t> id;
    int64_t fixed = 0;  // the glued spheres of a rough floor: the lowest ids
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p.active[i]) continue;
        fixed += p.active[i] == kFixedParticle;
        x.push_back(p.position[i]);
        v.push_back(p.velocity[i]);
        if (p.rotation) w.push_back(p.omega[i]);
        r.push_back(p.radius[i]);
        id.push_back(p.id[i]);
    }
    H5Handle root = h5_open_or_create_group(m_file.handle(), "snapshots");
    const std::string name = fmt::format("{:012d}", step);
    H5Handle g = h5_open_or_create_group(root, name);
    h5_write(g, "position", x);
    h5_write(g, "velocity", v);
    if (p.rotation) h5_write(g, "angular_velocity", w);
    h5_write(g, "radius", r);
    h5_write(g, "id", id);
    h5_write_attribute(g, "time", time);
    h5_write_attribute(g, "step", step);
    h5_write_attribute(g, "fixed_particles", fixed);
    h5_check(H5Fflush(m_file.handle(), H5F_SCOPE_GLOBAL), "flush snapshot");
    m_entries.push_back({"/snapshots/" + name, time, x.size(), p.rotation});
    write_xdmf();
}

void SnapshotWriter::write_xdmf() const {
    const std::string h5_name = std::filesystem::path(m_file.path()).filename().string();
    const std::string path = m_file.path().substr(0, m_file.path().rfind('.')) + ".xmf";
    std::ofstream out(path + ".tmp");
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
           "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const Entry& e : m_entries) {
        auto item = [&](const char* field, int cols, const char* type) {
            const std::string dims = cols == 1 ? fmt::format("{}", e.count) : fmt::format("{} {}", e.count, cols);
            return fmt::format(
                "     <DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"8\" "
                "Format=\"HDF\">{}:{}/{}</DataItem>\n",
                dims, type, h5_name, e.group, field);
        };
        out << "   <Grid Name=\"" << e.group << "\" GridType=\"Uniform\">\n"
            << fmt::format("    <Time Value=\"{:.9g}\"/>\n", e.time)
            << fmt::format("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", e.count)
            << "    <Geometry GeometryType=\"XYZ\">\n" << item("position", 3, "Float") << "    </Geometry>\n";
        auto attribute = [&](const char* name, const char* field, int cols, const char* type) {
            out << fmt::format("    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n", name,
                               cols == 3 ? "Vector" : "Scalar")
                << item(field, cols, type) << "    </Attribute>\n";
        };
        attribute("velocity", "velocity", 3, "Float");
        if (e.rotation) attribute("angular_velocity", "angular_velocity", 3, "Float");
        attribute("radius", "radius", 1, "Float");
        attribute("id", "id", 1, "Int");
        out << "   </Grid>\n";
    }
    out << "  </Grid>\n </Domain>\n</Xdmf>\n";
    out.close();
    if (!out) throw RunError("cannot write " + path);
    std::filesystem::rename(path + ".tmp", path);
}

}  // namespace hopper
