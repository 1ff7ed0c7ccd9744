#include "study/study_cost.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <map>

#include "sim/pool_key.hpp"
#include "sim/replica_cost.hpp"

namespace hopper {

namespace {

/// A configuration's replicas so far: how many, the censored ones, their wall and discharge
/// times summed.
struct Measured {
    int64_t rows = 0, censored = 0;
    double wall = 0, discharge = 0;
};

/// Where a configuration's rows sit between the model's two cases: 0 when their mean discharge
/// lasts as long as a start-up clog's, 1 when it lasts to the time limit. The simulated time is
/// the rows' own and holds on any machine; their wall time does not (another machine, another
/// backend, a GPU pool's slot time, cores shared with other work), so the plan prices the rows'
/// discharge at this CPU's measured rate instead.
double flow_share(const ReplicaCost& cost, double mean_discharge) {
    double clog = 0;
    for (const StageCost& s : cost.stages)
        if (s.stage == "discharge") clog = s.seconds;
    if (cost.flow.seconds <= clog) return 0;
    return std::clamp((mean_discharge - clog) / (cost.flow.seconds - clog), 0.0, 1.0);
}

}  // namespace

std::string describe_study_cost(const StudyDesc& st, const std::vector<ReplicaResult>& rows,
                                int64_t per_configuration, int threads) {
    threads = threads > 0 ? threads : omp_get_max_threads();
    std::map<int, Measured> measured;
    for (const ReplicaResult& r : rows) {
        Measured& m = measured[r.configuration];
        ++m.rows;
        m.censored += r.censored;
        m.wall += r.wall_seconds;
        m.discharge += r.discharge_time;
    }
    std::map<std::string, int> pack_users;
    for (const StudyConfiguration& c : st.configurations)
        if (st.shared_pack && !c.pack_key.empty()) ++pack_users[c.pack_key];
    std::vector<std::pair<SharedParams, double>> step_seconds;  // one measurement per replica pool
    std::string out = fmt::format(
        "plan of {} ({} configurations, {} replicas each{}), on this CPU with {} thread{}:\n\n"
        "| configuration | left | per replica: start-up clog / sustained flow | measured so far | "
        "expected here |\n|---|---|---|---|---|\n",
        st.path, st.configurations.size(), per_configuration,
        per_configuration < st.replicas ? " in this shard" : "", threads, threads == 1 ? "" : "s");
    double low = 0, high = 0, gpu_low = 0, gpu_high = 0, left_total = 0;
    const double card_rate = known_card_rates().front().particle_steps_per_second;
    for (const StudyConfiguration& c : st.configurations) {
        const Measured m = measured.count(c.index) ? measured.at(c.index) : Measured{};
        const double left = std::max<int64_t>(per_configuration - m.rows, 0);
        const SharedParams shared = shared_params(c.scene);
        auto known = std::find_if(step_seconds.begin(), step_seconds.end(),
                                  [&](const auto& k) { return k.first == shared; });
        if (known == step_seconds.end())
            known = step_seconds.insert(known, {shared, measure_step_seconds(c.scene, threads)});
        ReplicaCost cost = replica_cost(c.scene, threads, known->second);
        // a shared pack's pour and settle, paid once for all the configurations that open it
        const int users = pack_users.count(c.pack_key) ? std::max(pack_users[c.pack_key], 1) : 1;
        if (users > 1)
            for (StageCost& s : cost.stages)
                if (s.stage != "discharge") s.steps /= users;
        double clog = cost.clog_wall_seconds(), flow = cost.flow_wall_seconds();
        std::string so_far = "-";
        double lo = clog, hi = flow;
        double gpu_lo = cost.particle_steps(false) / card_rate, gpu_hi = cost.particle_steps(true) / card_rate;
        if (m.rows > 0) {
            const double f = flow_share(cost, m.discharge / m.rows);
            so_far = fmt::format("{} row{}, {:.0f} % flows, {:.2f} s of discharge each ({:.0f} s wall as run)", m.rows,
                                 m.rows == 1 ? "" : "s", 100.0 * m.censored / m.rows, m.discharge / m.rows,
                                 m.wall / m.rows);
            lo = hi = (1 - f) * clog + f * flow;
            gpu_lo = gpu_hi = (1 - f) * gpu_lo + f * gpu_hi;
        }
        low += left * lo;
        high += left * hi;
        left_total += left;
        gpu_low += left * gpu_lo;
        gpu_high += left * gpu_hi;
        out += fmt::format("| {} {} | {:.0f} | {:.0f} s / {:.0f} s{} | {} | {} |\n", c.index, c.label, left, clog,
                           flow, users > 1 ? fmt::format(" (pack shared by {})", users) : "", so_far,
                           lo == hi ? fmt::format("{:.2f} h", left * lo / 3600)
                                    : fmt::format("{:.2f} - {:.2f} h", left * lo / 3600, left * hi / 3600));
    }
    out += fmt::format("\n{:.0f} replicas left: {:.2f} - {:.2f} h here ({:.1f} - {:.1f} core-hours, "
                       "{:.0f} - {:.0f} replicas per hour); {:.2f} - {:.2f} GPU-hours on an {}\n",
                       left_total, low / 3600, high / 3600, low * threads / 3600, high * threads / 3600,
                       high > 0 ? 3600 * left_total / high : 0.0, low > 0 ? 3600 * left_total / low : 0.0,
                       gpu_low / 3600, gpu_high / 3600, known_card_rates().front().card);
    out += shared_cpu_note(threads);
    out += "(a range runs from every replica clogging at start-up to every one flowing to the time "
           "limit; where rows exist, their mean discharge time places the rest between the two)\n";
    return out;
}

}  // namespace hopper
