#pragma once

namespace hopper {

/// The program and the build that made it: "hopper 0.2.0 (git 0123456789ab)", with ", with local
/// changes" where the compiled sources differed from that commit, or "hopper 0.2.0" built outside
/// git (cmake/build_id.cmake). `hopper --version` prints it and every results file records it
/// (attribute `program`), so rows of different builds are never mixed unknowingly.
const char* build_id();

}  // namespace hopper
