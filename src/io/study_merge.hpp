#pragma once
#include <string>
#include <vector>

namespace hopper {

/// What `hopper merge` found.
struct MergeReport {
    std::size_t rows = 0;        ///< in the merged file
    std::size_t duplicates = 0;  ///< rows given by more than one input, identical but for wall time
    std::vector<std::string> missing;  ///< per configuration with gaps: "configuration k: n missing (r, ...)"
};

/// Joins results files of one study (shards, `hopper study --shard k/K`, or the files of
/// separate machines) into `out`: the file one uninterrupted run gives, row for row. Inputs of
/// another study text, or written by another build unless `accept_build`, are refused naming
/// the file; a replica given twice with different content (anything but its wall time) is an
/// error naming both files. Replicas missing from every input are reported, not refused.
MergeReport merge_study_files(const std::string& out, const std::vector<std::string>& inputs,
                              bool accept_build, bool overwrite);

}  // namespace hopper
