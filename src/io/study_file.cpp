#include "io/study_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/build_id.hpp"
#include "core/error.hpp"
#include "core/fnv1a.hpp"
#include "io/hdf5_handle.hpp"
#include "io/results_file.hpp"

namespace hopper {

namespace {

/// A journal record: the row, the study it belongs to and a checksum of both.
struct JournalRecord {
    ReplicaResult row;
    uint64_t study_hash;
    uint64_t checksum;
};

uint64_t record_checksum(const JournalRecord& r) {
    return fnv1a(&r.row, sizeof r.row, fnv1a(&r.study_hash, sizeof r.study_hash));
}

std::string journal_path(const std::string& path, int rank) {
    return path + ".rank" + std::to_string(rank) + ".journal";
}

/// Journals of every rank count that ever ran this study (`<path>.rank<k>.journal`).
std::vector<std::string> journals_of(const std::string& path) {
    namespace fs = std::filesystem;
    const fs::path p(path);
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    const std::string prefix = p.filename().string() + ".rank";
    std::vector<std::string> out;
    if (!fs::exists(dir)) return out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(prefix, 0) == 0 && name.size() > 8 && name.substr(name.size() - 8) == ".journal")
            out.push_back(e.path().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) out.push_back(line);
    return out;
}

std::string join_lines(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& l : lines) out += (out.empty() ? "" : "\n") + l;
    return out;
}

void write_configurations(hid_t file, const StudyDesc& st) {
    struct Row {
        int32_t index;
        double orifice_diameter, cone_angle;
        int64_t particles;
        double clog_window, time_limit, diameter;
    };
    H5Handle t(H5Tcreate(H5T_COMPOUND, sizeof(Row)));
#define HOPPER_FIELD(name, type) h5_check(H5Tinsert(t, #name, offsetof(Row, name), type), #name)
    HOPPER_FIELD(index, H5T_NATIVE_INT32);
    HOPPER_FIELD(orifice_diameter, H5T_NATIVE_DOUBLE);
    HOPPER_FIELD(cone_angle, H5T_NATIVE_DOUBLE);
    HOPPER_FIELD(particles, H5T_NATIVE_INT64);
    HOPPER_FIELD(clog_window, H5T_NATIVE_DOUBLE);
    HOPPER_FIELD(time_limit, H5T_NATIVE_DOUBLE);
    HOPPER_FIELD(diameter, H5T_NATIVE_DOUBLE);
#undef HOPPER_FIELD
    std::vector<Row> rows;
    for (const StudyConfiguration& c : st.configurations)
        rows.push_back({c.index, c.scene.orifice_diameter, c.scene.cone_angle_deg, c.scene.count,
                        c.scene.clog_window, c.scene.discharge_time_limit, c.scene.diameter});
    const hsize_t n = rows.size();
    H5Handle space(H5Screate_simple(1, &n, nullptr));
    H5Handle set(H5Dcreate2(file, "configurations", t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 "configurations");
    h5_check(H5Dwrite(set, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()), "write configurations");
    h5_write_string_attribute(set, "units", "orifice_diameter, diameter [m]; cone_angle [deg]; "
                                            "clog_window, time_limit [s]");
    H5Handle scenes = h5_open_or_create_group(file, "scenes");
    for (const StudyConfiguration& c : st.configurations) {
        H5Handle g = h5_open_or_create_group(scenes, std::to_string(c.index));
        h5_write_string_attribute(g, "label", c.label);
        // the first configuration whose pack this one opens (-1: a pack of its own), so that
        // an analysis resamples configurations that share packs by replica index together
        int64_t pack = -1;
        if (!c.pack_key.empty())
            for (const StudyConfiguration& o : st.configurations)
                if (o.pack_key == c.pack_key) {
                    pack = o.index;
                    break;
                }
        h5_write_attribute(g, "pack", pack);
        h5_write_string_attribute(g, "scene_text", c.scene.text);
        write_scene_attributes(g, c.scene);
    }
}

}  // namespace

StudyFile::StudyFile(std::string path, const StudyDesc& study, int rank, bool writer,
                     double rewrite_every, bool accept_build)
    : m_path(std::move(path)), m_study(study), m_rank(rank), m_writer(writer),
      m_rewrite_every(rewrite_every),
      m_study_hash(fnv1a(study.text.data(), study.text.size())) {
    read_existing(accept_build);
    if (std::find(m_builds.begin(), m_builds.end(), build_id()) == m_builds.end())
        m_builds.push_back(build_id());
    read_journals();
    m_journal = ::open(journal_path(m_path, m_rank).c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
    if (m_journal < 0) throw RunError("cannot write the journal " + journal_path(m_path, m_rank));
    m_last_rewrite = std::chrono::steady_clock::now();
    if (m_writer && !std::filesystem::exists(m_path)) rewrite();  // readable from the start
}

StudyFile::~StudyFile() {
    if (m_journal >= 0) ::close(m_journal);
}

bool StudyFile::done(int configuration, int64_t replica) const {
    return m_done.count({configuration, replica}) > 0;
}

void StudyFile::add(const ReplicaResult& row) {
    if (m_done.insert({row.configuration, row.replica}).second) m_rows.push_back(row);
}

void StudyFile::read_existing(bool accept_build) {
    if (!std::filesystem::exists(m_path)) return;
    H5Handle file = h5_open_file(m_path, false);
    std::string stored;
    try {
        stored = h5_read_string_attribute(file, "study_text");
    } catch (const RunError&) {
        throw RunError(m_path + " is not the results file of a study; choose another --out");
    }
    if (stored != m_study.text)
        throw RunError(m_path + " holds results of a different study (the study text differs); "
                                "choose another --out, or remove it to start over");
    const std::string program = h5_read_string_attribute(file, "program");
    if (program != build_id() && !accept_build)
        throw RunError(fmt::format(
            "{} was written by {}, and this is {}: another build may move trajectories, and one "
            "results file holds the rows of one model. Continue it with the build that wrote it, "
            "or pass --accept-build for a change proven not to move any trajectory",
            m_path, program, build_id()));
    m_builds = builds_of(file);
    for (const ReplicaResult& r : read_results(file)) add(r);
}

void StudyFile::read_journals() {
    for (const std::string& j : journals_of(m_path)) {
        std::ifstream in(j, std::ios::binary);
        JournalRecord rec;
        while (in.read(reinterpret_cast<char*>(&rec), sizeof rec)) {
            if (rec.checksum != record_checksum(rec)) break;  // a torn last record
            if (rec.study_hash != m_study_hash)
                throw RunError(j + " is the journal of a different study; remove it or choose "
                                   "another --out");
            add(rec.row);
        }
    }
}

void StudyFile::append(const ReplicaResult& row) {
    JournalRecord rec{};
    rec.row = row;
    rec.study_hash = m_study_hash;
    rec.checksum = record_checksum(rec);
    if (::write(m_journal, &rec, sizeof rec) != static_cast<ssize_t>(sizeof rec) || ::fsync(m_journal) != 0)
        throw RunError("cannot append to the journal " + journal_path(m_path, m_rank));
    add(row);
    const std::chrono::duration<double> since = std::chrono::steady_clock::now() - m_last_rewrite;
    if (m_writer && since.count() >= m_rewrite_every) {
        read_journals();  // the other ranks' rows so far
        rewrite();
    }
}

void replace_whole_file(const std::string& path, const std::function<void(hid_t)>& write) {
    const std::string tmp = path + ".tmp";
    {
        H5Handle file = h5_create_file(tmp);
        write(file);
    }
    const int fd = ::open(tmp.c_str(), O_RDONLY);
    if (fd >= 0) {
        ::fsync(fd);
        ::close(fd);
    }
    std::filesystem::rename(tmp, path);  // atomic: the old file or the new one
}

void write_study_rows(hid_t file, std::vector<ReplicaResult> rows, const std::vector<std::string>& builds) {
    std::sort(rows.begin(), rows.end(), [](const ReplicaResult& a, const ReplicaResult& b) {
        return std::make_pair(a.configuration, a.replica) < std::make_pair(b.configuration, b.replica);
    });
    h5_write_string_attribute(file, "program", builds.back());
    h5_write_string_attribute(file, "builds", join_lines(builds));
    create_results_table(file);
    append_results(file, rows);
}

std::vector<std::string> builds_of(hid_t file) {
    const std::string program = h5_read_string_attribute(file, "program");
    return split_lines(h5_has_attribute(file, "builds") ? h5_read_string_attribute(file, "builds") : program);
}

void StudyFile::rewrite() {
    replace_whole_file(m_path, [&](hid_t file) {
        h5_write_string_attribute(file, "study_text", m_study.text);
        h5_write_string_attribute(file, "study_path", m_study.path);
        h5_write_attribute(file, "replicas_per_configuration", m_study.replicas);
        write_configurations(file, m_study);
        write_study_rows(file, m_rows, m_builds);
    });
    m_last_rewrite = std::chrono::steady_clock::now();
}

void StudyFile::finish() {
    if (m_journal >= 0) ::close(m_journal);
    m_journal = -1;
    if (!m_writer) return;
    read_journals();
    rewrite();
    for (const std::string& j : journals_of(m_path)) std::filesystem::remove(j);
}

}  // namespace hopper
