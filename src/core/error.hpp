#pragma once
#include <stdexcept>
#include <string>

namespace hopper {

/// An error the user caused in a scene file: carries the file and line it points to.
class SceneError : public std::runtime_error {
public:
    SceneError(const std::string& file, int line, const std::string& message)
        : std::runtime_error(file + ":" + std::to_string(line) + ": " + message),
          m_file(file), m_line(line) {}
    const std::string& file() const { return m_file; }
    int line() const { return m_line; }

private:
    std::string m_file;
    int m_line;
};

/// A run that cannot go on (unstable state, unreadable checkpoint, I/O failure).
class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The state went unstable (NaN, runaway speed): the message says where and what limit.
class UnstableRun : public RunError {
public:
    using RunError::RunError;
};

/// Exit codes of the hopper program.
/// kExitSuspended: a study stopped on SIGTERM or SIGINT with its replicas in flight saved.
enum ExitCode : int {
    kExitOk = 0,
    kExitRunError = 1,
    kExitUsage = 2,
    kExitScene = 3,
    kExitSuspended = 4
};

}  // namespace hopper
