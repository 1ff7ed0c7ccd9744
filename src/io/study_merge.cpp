#include "io/study_merge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "io/hdf5_handle.hpp"
#include "io/results_file.hpp"
#include "io/study_file.hpp"

namespace hopper {

namespace {

/// The same replica's row: every field but the wall time, which no two runs share.
bool same_row(ReplicaResult a, ReplicaResult b) {
    a.wall_seconds = b.wall_seconds = 0;
    return a.configuration == b.configuration && a.seed == b.seed && a.replica == b.replica &&
           a.avalanche_size == b.avalanche_size && a.clog_time == b.clog_time &&
           a.censored == b.censored && a.reason == b.reason && a.pour_time == b.pour_time &&
           a.settle_time == b.settle_time && a.discharge_time == b.discharge_time &&
           a.settled == b.settled && a.particles_remaining == b.particles_remaining &&
           a.steps == b.steps && a.rest_avalanche_size == b.rest_avalanche_size &&
           a.rest_time == b.rest_time;
}

std::string missing_line(int configuration, const std::vector<int64_t>& gaps) {
    std::string first;
    for (std::size_t i = 0; i < std::min<std::size_t>(gaps.size(), 8); ++i)
        first += (i ? ", " : "") + std::to_string(gaps[i]);
    return fmt::format("configuration {}: {} missing ({}{})", configuration, gaps.size(), first,
                       gaps.size() > 8 ? ", ..." : "");
}

}  // namespace

MergeReport merge_study_files(const std::string& out, const std::vector<std::string>& inputs,
                              bool accept_build, bool overwrite) {
    if (inputs.empty()) throw RunError("hopper merge: no input files");
    if (std::filesystem::exists(out) && !overwrite)
        throw RunError(out + " exists; choose another output or pass --overwrite");
    for (const std::string& in : inputs) {
        if (!std::filesystem::exists(in)) throw RunError(in + ": no such file");
        if (std::filesystem::exists(out) && std::filesystem::equivalent(in, out))
            throw RunError(in + ": the output cannot be one of the inputs");
    }

    std::string text, first = inputs.front();
    int64_t replicas = 0;
    std::vector<std::string> builds;
    std::map<std::pair<int, int64_t>, std::pair<ReplicaResult, std::string>> rows;  // -> (row, file)
    MergeReport report;
    for (const std::string& in : inputs) {
        H5Handle file = h5_open_file(in, false);
        if (!h5_has_attribute(file, "study_text"))
            throw RunError(in + " is not the results file of a study");
        const std::string this_text = h5_read_string_attribute(file, "study_text");
        if (in == first) {
            text = this_text;
            replicas = h5_read_int_attribute(file, "replicas_per_configuration");
        } else if (this_text != text) {
            throw RunError(fmt::format("{} holds another study than {} (the study texts differ)", in, first));
        }
        for (const std::string& b : builds_of(file)) {
            if (std::find(builds.begin(), builds.end(), b) != builds.end()) continue;
            if (in != first && !accept_build)
                throw RunError(fmt::format("{} holds rows of {}, {} of {}: one results file holds the "
                                           "rows of one build (pass --accept-build for a change proven "
                                           "not to move any trajectory)", in, b, first, builds.front()));
            builds.push_back(b);
        }
        for (const ReplicaResult& r : read_results(file)) {
            const auto key = std::make_pair(static_cast<int>(r.configuration), r.replica);
            const auto it = rows.find(key);
            if (it == rows.end()) {
                rows.emplace(key, std::make_pair(r, in));
            } else if (same_row(it->second.first, r)) {
                ++report.duplicates;
            } else {
                throw RunError(fmt::format("configuration {} replica {}: {} and {} hold different rows "
                                           "(s = {} and {}): not one model, or not one seed",
                                           key.first, key.second, it->second.second, in,
                                           it->second.first.avalanche_size, r.avalanche_size));
            }
        }
    }

    H5Handle source = h5_open_file(first, false);
    std::vector<ReplicaResult> merged;
    for (const auto& [key, row] : rows) merged.push_back(row.first);
    int configurations = 0;
    {
        H5Handle set(H5Dopen2(source, "configurations", H5P_DEFAULT), "configurations");
        H5Handle space(H5Dget_space(set));
        configurations = static_cast<int>(H5Sget_simple_extent_npoints(space));
    }
    for (int c = 0; c < configurations; ++c) {
        std::vector<int64_t> gaps;
        for (int64_t r = 0; r < replicas; ++r)
            if (!rows.count({c, r})) gaps.push_back(r);
        if (!gaps.empty()) report.missing.push_back(missing_line(c, gaps));
    }
    report.rows = merged.size();
    replace_whole_file(out, [&](hid_t file) {
        h5_write_string_attribute(file, "study_text", text);
        h5_write_string_attribute(file, "study_path", h5_read_string_attribute(source, "study_path"));
        h5_write_attribute(file, "replicas_per_configuration", replicas);
        for (const char* part : {"configurations", "scenes"})  // as the study wrote them
            h5_check(H5Ocopy(source, part, file, part, H5P_DEFAULT, H5P_DEFAULT), part);
        write_study_rows(file, merged, builds);
    });
    return report;
}

}  // namespace hopper
