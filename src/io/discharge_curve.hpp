#pragma once
#include <cstdint>
#include <vector>

#include "io/hdf5_handle.hpp"
#include "sim/stage_machine.hpp"

namespace hopper {

/// The particles counted out against the time since the orifice opened, at every stage check
/// of the discharge: the flow rate W(t) of a single run (Beverloo's law, docs/validation.md V-17).
/// Written to the results file as /discharge/time [s] and /discharge/exits, and into every
/// checkpoint, so a run restarted during its discharge continues the whole curve.
class DischargeCurve {
public:
    void record(const StageState& s, double dt);
    void write(hid_t file) const;
    /// The curve written under `file` (a checkpoint's); empty when it has none.
    static DischargeCurve read(hid_t file);
    bool empty() const { return m_time.empty(); }

private:
    std::vector<double> m_time;
    std::vector<int64_t> m_exits;
};

}  // namespace hopper
