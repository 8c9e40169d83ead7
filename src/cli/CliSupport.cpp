#include "CliSupport.h"

#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "io/IOCommon.h"
#include "io/TextFile.h"

namespace hepatica::cli {

int runGuarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const io::IOError& e) {
    std::cerr << "hepatica-cli " << command << ": error: " << e.what() << "\n";
    return BadInput;
  } catch (const BadInputError& e) {
    std::cerr << "hepatica-cli " << command << ": error: " << e.what() << "\n";
    return BadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "hepatica-cli " << command << ": error: " << e.what() << "\n";
    return BadInput;
  } catch (const Cancelled&) {
    std::cerr << "hepatica-cli " << command << ": cancelled\n";
    return InternalError;
  } catch (const std::exception& e) {
    std::cerr << "hepatica-cli " << command << ": internal error: " << e.what() << "\n";
    return InternalError;
  }
}

StderrProgress::StderrProgress(std::string command, bool quiet)
    : command_(std::move(command)), progress_([this, quiet](double f, const std::string& msg) {
        int percent = static_cast<int>(f * 100.0);
        if (quiet || percent == lastPercent_) return;
        lastPercent_ = percent;
        std::fprintf(stderr, "%s: %3d%% %s\n", command_.c_str(), percent, msg.c_str());
      }) {}

void writeJson(const nlohmann::json& j, const std::string& path) {
  const std::string text = j.dump(2) + "\n";
  if (path == "-" || path.empty()) {
    std::cout << text;
    return;
  }
  io::writeTextFile(path, text);
}

bool finishReport(nlohmann::json& report, const std::string& path, std::chrono::steady_clock::time_point start,
                  const std::string& secondsAt) {
  report[nlohmann::json::json_pointer(secondsAt)] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!path.empty()) writeJson(report, path);
  return path != "-";
}

} // namespace hepatica::cli
