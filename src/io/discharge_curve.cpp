#include "io/discharge_curve.hpp"

#include "core/error.hpp"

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

DischargeCurve DischargeCurve::read(hid_t file) {
    DischargeCurve c;
    if (!h5_exists(file, "discharge")) return c;
    H5Handle g(H5Gopen2(file, "discharge", H5P_DEFAULT), "discharge");
    c.m_time = h5_read_doubles(g, "time");
    c.m_exits = h5_read_ints(g, "exits");
    if (c.m_time.size() != c.m_exits.size())
        throw RunError("the discharge curve is damaged: time and exits differ in length");
    return c;
}

}  // namespace hopper
