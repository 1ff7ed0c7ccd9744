#pragma once
#include <chrono>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "io/hdf5_handle.hpp"
#include "sim/replica_result.hpp"
#include "study/study.hpp"

namespace hopper {

/// The results file of a study (input/STUDY_SCHEMA.md "Results file"): the study text, a table
/// of the configurations with their scene texts, and one /results row per finished replica
/// (with its configuration index). Rows are never lost and the file is never left unreadable:
///  - each rank appends every finished row to its own journal (`<out>.rank<k>.journal`,
///    fixed-size checksummed records, written and fsync'ed before append() returns);
///  - the HDF5 file is only ever replaced whole, by a complete temporary file renamed over it
///    (a kill at any moment leaves the old file or the new one), by the writing rank at most
///    every `rewrite_every` seconds and at the end, with every rank's journal merged in, rows
///    sorted by (configuration, replica);
///  - on opening, the rows of the HDF5 file and of every journal are read back (a torn last
///    record is dropped): a study started again continues where it stopped.
/// A file or journal of another study is refused, and so is a file written by another build
/// (core/build_id.hpp) unless `accept_build` (a change proven not to move any trajectory): the
/// file's attribute `builds` then lists every build that wrote rows, one per line.
class StudyFile {
public:
    StudyFile(std::string path, const StudyDesc& study, int rank, bool writer,
              double rewrite_every = 5.0, bool accept_build = false);
    ~StudyFile();
    StudyFile(const StudyFile&) = delete;
    StudyFile& operator=(const StudyFile&) = delete;

    /// Every row known: the file's and the journals' at opening, this rank's since, and
    /// (on the writer) the other ranks' journals as of the last rewrite.
    const std::vector<ReplicaResult>& rows() const { return m_rows; }
    bool done(int configuration, int64_t replica) const;

    /// Journals the row (durable when this returns); the writer may rewrite the file.
    void append(const ReplicaResult& row);
    /// Writer: merges every journal, writes the final file and removes the journals (call once
    /// every rank has finished).
    void finish();

    const std::string& path() const { return m_path; }
    /// The fingerprint of the study text (what its journals and files are checked against).
    uint64_t study_hash() const { return m_study_hash; }

private:
    void read_existing(bool accept_build);
    void read_journals();
    void add(const ReplicaResult& row);
    void rewrite();

    std::string m_path;
    const StudyDesc& m_study;
    int m_rank;
    bool m_writer;
    double m_rewrite_every;
    uint64_t m_study_hash;
    std::vector<ReplicaResult> m_rows;
    std::vector<std::string> m_builds;  ///< every build that wrote rows, this one last
    std::set<std::pair<int, int64_t>> m_done;
    int m_journal = -1;  ///< this rank's journal (file descriptor)
    std::chrono::steady_clock::time_point m_last_rewrite;
};

/// Writes `path` whole: `write` fills a temporary file, which is then renamed over it (a kill at
/// any moment leaves the old file or the new one).
void replace_whole_file(const std::string& path, const std::function<void(hid_t)>& write);
/// The rows of a study results file, sorted by (configuration, replica), with the builds that
/// wrote them (attribute `builds`, one per line; `program`: the last).
void write_study_rows(hid_t file, std::vector<ReplicaResult> rows, const std::vector<std::string>& builds);
/// The builds that wrote a study results file's rows (`builds`, or `program` in a file without it).
std::vector<std::string> builds_of(hid_t file);

}  // namespace hopper
