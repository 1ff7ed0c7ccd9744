#include <fmt/format.h>

#include "app/commands.hpp"
#include "io/study_merge.hpp"

namespace hopper {

int merge_command(const MergeOptions& o) {
    const MergeReport r = merge_study_files(o.out, o.inputs, o.accept_build, o.overwrite);
    fmt::print("merged {} files into {}: {} rows", o.inputs.size(), o.out, r.rows);
    if (r.duplicates > 0) fmt::print(", {} replicas given twice (identical rows, kept once)", r.duplicates);
    fmt::print("\n");
    for (const std::string& line : r.missing) fmt::print("  {}\n", line);
    if (r.missing.empty()) fmt::print("  every replica of every configuration is there\n");
    return 0;
}

}  // namespace hopper
