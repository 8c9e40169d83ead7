#pragma once
// Conventions shared by every hepatica-cli subcommand: exit codes, error
// reporting, progress on stderr.
#include <chrono>
#include <functional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "util/Progress.h"

namespace CLI {
class App;
}

namespace hepatica::cli {

enum ExitCode : int { Success = 0, InternalError = 1, BadInput = 2 };

/// Thrown for invalid arguments or unusable input files: exit code 2.
struct BadInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs a subcommand body, mapping exceptions to messages on stderr and
/// exit codes: bad input (IOError, BadInputError, std::invalid_argument) → 2,
/// anything else → 1.
int runGuarded(const std::string& command, const std::function<int()>& body);

/// A Progress that prints "command: 42% message" lines on stderr (at most
/// one per percent), or nothing when quiet.
class StderrProgress {
public:
  StderrProgress(std::string command, bool quiet);
  Progress& progress() { return progress_; }

private:
  std::string command_;
  int lastPercent_ = -1;
  Progress progress_;
};

/// Writes JSON to a file (atomically) or to stdout when path is "-".
void writeJson(const nlohmann::json& j, const std::string& path);

/// Ends a command's --json report: the seconds since `start` at
/// `secondsAt` (a JSON pointer), then writeJson to `path` unless it is
/// empty (the IOError names the path). Returns whether stdout is still free
/// for the human summary, i.e. the report did not go there.
bool finishReport(nlohmann::json& report, const std::string& path, std::chrono::steady_clock::time_point start,
                  const std::string& secondsAt = "/seconds");

// Subcommand registration; each lives in its own file.
void addInfoCommand(CLI::App& app, int& exitCode);
void addConvertCommand(CLI::App& app, int& exitCode);
void addPhantomCommand(CLI::App& app, int& exitCode);
void addDemoCommand(CLI::App& app, int& exitCode);
void addEvaluateCommand(CLI::App& app, int& exitCode);
void addSurfaceCommand(CLI::App& app, int& exitCode);
void addSegmentCommand(CLI::App& app, int& exitCode);
void addMapCommand(CLI::App& app, int& exitCode);
void addRegisterCommand(CLI::App& app, int& exitCode);
void addResectionCommand(CLI::App& app, int& exitCode);
void addProjectCommand(CLI::App& app, int& exitCode);
void addLearnLandmarksCommand(CLI::App& app, int& exitCode);
void addCurveModelCommand(CLI::App& app, int& exitCode);
void addLandmarksCommand(CLI::App& app, int& exitCode);
void addAtlasCommand(CLI::App& app, int& exitCode);

} // namespace hepatica::cli
