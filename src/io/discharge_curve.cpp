#include "io/discharge_curve.hpp"

namespace hopper {

void DischargeCurve::record(const StageState& s, double dt) {
    if (s.open_step < 0 || s.counters.step < s.open_step) return;  // not discharging yet
    const double t = double(s.counters.step - s.open_step) * dt;
    if (!m_time.empty() && t <= m_time.back()) return;  // the same check seen twice
    m_time.push_back(t);
    m_exits.push_back(s.counters.exits - s.exits_at_open);
}

void DischargeCurve::write(hid_t file) const {
    if (empty()) return;
    H5Handle g = h5_open_or_create_group(file, "discharge");
    h5_write(g, "time", m_time);  // replaces the curve a restarted run had
    h5_write(g, "exits", m_exits);
    h5_write_string_attribute(g, "description",
                              "particles counted out (exits) against the time since the orifice "
                              "opened (time, s), at every stage check");
}

}  // namespace hopper
