#pragma once
// Runs the real hepatica-cli executable (path in HEPATICA_CLI) for the CLI
// tests: exit code, stdout and stderr of one invocation.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "TestData.h"

namespace hepatica::test {

struct CliRun {
  int code;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `args` is appended to the executable as a shell command line; stdin is /dev/null.
inline CliRun cli(const std::string& args) {
  namespace fs = std::filesystem;
  static int counter = 0;
  static const fs::path dir = ::hepatica::test::tempDir("cli-run");
  const fs::path out = dir / ("out" + std::to_string(counter) + ".txt");
  const fs::path err = dir / ("err" + std::to_string(counter++) + ".txt");
  const std::string cmd =
      std::string(HEPATICA_CLI) + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

} // namespace hepatica::test
