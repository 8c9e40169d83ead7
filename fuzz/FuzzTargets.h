#pragma once
// Fuzz target logic as plain functions, shared by the libFuzzer executables
// (FuzzMain.cpp) and the corpus test run by ctest (no clang needed).
// Each writes the input to a temporary file with the reader's extension and
// calls the reader; IOError is the only acceptable failure, anything else
// (another exception, a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hepatica::fuzz {

struct Target {
  std::string name;       // also the corpus folder name: fuzz/corpus/<name>/
  std::string extension;  // of the temporary input file
  int (*run)(const Target&, const std::uint8_t* data, std::size_t size);
};

const std::vector<Target>& targets();
const Target* findTarget(const std::string& name);

int fuzzReadVolume(const Target&, const std::uint8_t* data, std::size_t size);
int fuzzReadSegmentation(const Target&, const std::uint8_t* data, std::size_t size);
int fuzzReadModel(const Target&, const std::uint8_t* data, std::size_t size);
int fuzzReadMarkups(const Target&, const std::uint8_t* data, std::size_t size);
int fuzzLoadSceneJson(const Target&, const std::uint8_t* data, std::size_t size);
int fuzzLoadSceneZip(const Target&, const std::uint8_t* data, std::size_t size);

} // namespace hepatica::fuzz
