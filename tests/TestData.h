#pragma once
// Locations of test data. Tests on ../shared/data skip (with a message)
// where that folder is absent.
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

namespace hepatica::test {

inline std::filesystem::path sharedData() { return HEPATICA_SHARED_DATA_DIR; }

/// Path of a file under ../shared/data, or an empty path when missing.
inline std::filesystem::path sharedFile(const std::string& relative) {
  auto p = sharedData() / relative;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

namespace detail {
// Removes the test's temporary folders when the test process exits, so runs
// do not pile folders up in /tmp; HEPATICA_KEEP_TEST_FILES=1 keeps them for
// a look after a failure.
class TempDirRegistry {
public:
  void add(const std::filesystem::path& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    paths_.push_back(p);
  }
  ~TempDirRegistry() {
    if (const char* keep = std::getenv("HEPATICA_KEEP_TEST_FILES"); keep && *keep && *keep != '0') return;
    std::error_code ignored;
    for (const auto& p : paths_) std::filesystem::remove_all(p, ignored);
  }

private:
  std::mutex mutex_;
  std::vector<std::filesystem::path> paths_;
};

inline TempDirRegistry& tempDirRegistry() {
  static TempDirRegistry registry;
  return registry;
}
} // namespace detail

/// A fresh, empty temporary directory for one test, removed at process exit.
inline std::filesystem::path tempDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("hepatica-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  detail::tempDirRegistry().add(p);
  return p;
}

} // namespace hepatica::test

#define HEPATICA_REQUIRE_SHARED(var, relative)                                              \
  const std::filesystem::path var = ::hepatica::test::sharedFile(relative);                 \
  if (var.empty()) GTEST_SKIP() << "shared test data not found: " << (::hepatica::test::sharedData() / (relative)) \
                                << " (tests on real data skip where ../shared/data is absent)"
