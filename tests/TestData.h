#pragma once
// Locations of test data. Tests on ../shared/data skip (with a message)
// where that folder is absent.
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

namespace hepatica::test {

inline std::filesystem::path sharedData() { return HEPATICA_SHARED_DATA_DIR; }

/// Path of a file under ../shared/data, or an empty path when missing.
inline std::filesystem::path sharedFile(const std::string& relative) {
  auto p = sharedData() / relative;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

/// A fresh, empty temporary directory for one test.
inline std::filesystem::path tempDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("hepatica-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

} // namespace hepatica::test

#define HEPATICA_REQUIRE_SHARED(var, relative)                                              \
  const std::filesystem::path var = ::hepatica::test::sharedFile(relative);                 \
  if (var.empty()) GTEST_SKIP() << "shared test data not found: " << (::hepatica::test::sharedData() / (relative)) \
                                << " (tests on real data skip where ../shared/data is absent)"
