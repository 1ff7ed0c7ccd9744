#pragma once
#include <string>
#include <vector>

#include "io/results_file.hpp"
#include "sim/backend.hpp"

namespace hopper {

/// Writes particle snapshots into /snapshots/<step> of the results file (position, velocity,
/// angular_velocity when the scene rotates, radius, id; attributes time and step) and keeps
/// an XDMF sidecar (<results>.xmf, a temporal collection of point clouds) that ParaView opens
/// directly.
class SnapshotWriter {
public:
    explicit SnapshotWriter(ResultsFile& file);
    void write(const ParticleStore& particles, int64_t step, double time);

private:
    void write_xdmf() const;
    struct Entry {
        std::string group;
        double time;
        std::size_t count;
        bool rotation;
    };
    ResultsFile& m_file;
    std::vector<Entry> m_entries;
};

}  // namespace hopper
