#pragma once
#include <chrono>
#include <set>
#include <string>
#include <utility>
#include <vector>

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
/// A file or journal of another study is refused.
class StudyFile {
public:
    StudyFile(std::string path, const StudyDesc& study, int rank, bool writer,
              double rewrite_every = 5.0);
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
    void read_existing();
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
    std::set<std::pair<int, int64_t>> m_done;
    int m_journal = -1;  ///< this rank's journal (file descriptor)
    std::chrono::steady_clock::time_point m_last_rewrite;
};

}  // namespace hopper
