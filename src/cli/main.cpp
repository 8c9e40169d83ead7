// hepatica-cli: every Hepatica algorithm as a subcommand for batch work.
// Exit codes: 0 success, 2 bad input, 1 internal error.
#include <CLI/CLI.hpp>

#include "CliSupport.h"

int main(int argc, char** argv) {
  CLI::App app{"Hepatica command line: liver surgery planning algorithms for batch work"};
  app.require_subcommand(1);
  app.set_version_flag("--version", HEPATICA_VERSION);
  int exitCode = hepatica::cli::Success;
  hepatica::cli::addInfoCommand(app, exitCode);
  hepatica::cli::addConvertCommand(app, exitCode);
  hepatica::cli::addPhantomCommand(app, exitCode);
  hepatica::cli::addDemoCommand(app, exitCode);
  hepatica::cli::addEvaluateCommand(app, exitCode);
  hepatica::cli::addSurfaceCommand(app, exitCode);
  hepatica::cli::addSegmentCommand(app, exitCode);
  hepatica::cli::addMapCommand(app, exitCode);
  hepatica::cli::addRegisterCommand(app, exitCode);
  hepatica::cli::addResectionCommand(app, exitCode);
  hepatica::cli::addProjectCommand(app, exitCode);
  hepatica::cli::addLearnLandmarksCommand(app, exitCode);
  hepatica::cli::addCurveModelCommand(app, exitCode);
  hepatica::cli::addLandmarksCommand(app, exitCode);
  hepatica::cli::addAtlasCommand(app, exitCode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : hepatica::cli::BadInput;
  }
  return exitCode;
}
