// Runs every fuzz target's logic over its seed corpus (fuzz/corpus/<name>/),
// so the corpus is exercised by ctest without clang or libFuzzer.
#include <filesystem>

#include <gtest/gtest.h>

#include "FuzzTargets.h"
#include "IoTestUtil.h"

namespace fs = std::filesystem;

TEST(FuzzCorpus, EveryTargetSurvivesItsCorpus) {
  const fs::path corpus = HEPATICA_FUZZ_CORPUS_DIR;
  size_t total = 0;
  for (const auto& t : hepatica::fuzz::targets()) {
    const fs::path dir = corpus / t.name;
    ASSERT_TRUE(fs::is_directory(dir)) << "missing corpus folder " << dir;
    size_t files = 0;
    for (auto& e : fs::directory_iterator(dir)) {
      SCOPED_TRACE(e.path().string());
      const std::string bytes = hepatica::test::readFile(e.path().string());
      EXPECT_EQ(t.run(t, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
      ++files;
    }
    EXPECT_GT(files, 0u) << t.name;
    total += files;
  }
  std::cout << "ran " << total << " corpus files\n";
}
