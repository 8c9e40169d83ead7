#include <fstream>

#include <gtest/gtest.h>

#include "TestData.h"
#include "io/IOCommon.h"
#include "landmarks/LandmarkTemplate.h"

namespace hepatica {
namespace {

TEST(LandmarkTemplate, BuiltInTemplatesHaveTheElevenLandmarksOfEachPaper) {
  const auto& all = builtInLandmarkTemplates();
  ASSERT_EQ(all.size(), 2u);
  for (const char* id : {"hepatectomy-11", "shape-model-11"}) {
    const auto t = builtInLandmarkTemplate(id);
    ASSERT_TRUE(t) << id;
    ASSERT_EQ(t->landmarks.size(), 11u) << id;
    for (int i = 0; i < 11; ++i) {
      EXPECT_EQ(t->landmarks[i].label, std::to_string(i + 1));
      EXPECT_FALSE(t->landmarks[i].proposal.empty()) << id << " " << i + 1;
    }
  }
  EXPECT_EQ(builtInLandmarkTemplate("shape-model-11")->landmarks[1].name, "Gallbladder (fundus)");
  EXPECT_EQ(builtInLandmarkTemplate("shape-model-11")->landmarks[6].name, "Vena cava (superior)");
  EXPECT_EQ(builtInLandmarkTemplate("hepatectomy-11")->landmarks[9].name, "LPV exit");
  EXPECT_FALSE(builtInLandmarkTemplate("nope"));
}

TEST(LandmarkTemplate, SaveLoadRoundTripKeepsEverything) {
  LandmarkTemplate t = *builtInLandmarkTemplate("shape-model-11");
  t.id = "mine";
  t.name = "My template";
  t.landmarks.push_back({"X", "Extra point", "", nlohmann::json::object()});
  const auto dir = test::tempDir("lm-template");
  const std::string path = (dir / "mine.landmarks.json").string();
  saveLandmarkTemplate(t, path);
  const LandmarkTemplate back = loadLandmarkTemplate(path);
  EXPECT_EQ(toJson(back), toJson(t));
  EXPECT_EQ(back.indexOf("X"), 11);
  EXPECT_EQ(back.indexOf("missing"), -1);
}

void expectLoadError(const std::string& text, const std::string& fragment) {
  const auto dir = test::tempDir("lm-template-bad");
  const std::string path = (dir / "bad.json").string();
  std::ofstream(path) << text;
  try {
    loadLandmarkTemplate(path);
    ADD_FAILURE() << "no error for " << text;
  } catch (const io::IOError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(LandmarkTemplate, BadTemplatesAreRefusedWithTheReason) {
  expectLoadError("{", "invalid JSON");
  expectLoadError(R"({"landmarks": [{"label": "1"}]})", "no \"id\"");
  expectLoadError(R"({"id": "t", "landmarks": []})", "no landmarks");
  expectLoadError(R"({"id": "t", "landmarks": [{"label": "1"}, {"label": "1"}]})", "label repeated");
  expectLoadError(R"({"id": "t", "landmarks": [{"label": "1", "proposal": {"objective": "magic"}}]})",
                  "unknown proposal objective 'magic'");
  expectLoadError(R"({"id": "t", "landmarks": [{"label": "1", "proposal": {"objective": "extreme"}}]})",
                  "direction must be 3 numbers");
  expectLoadError(R"({"id": "t", "landmarks": [{"label": "1", "proposal": {"objective": "concave", "region": {"Q": [0, 1]}}}]})",
                  "region axis 'Q'");
  expectLoadError(R"({"format": "other/2", "id": "t", "landmarks": [{"label": "1"}]})", "unknown template format");
  EXPECT_THROW(loadLandmarkTemplate("/nonexistent/t.json"), io::IOError);
}

} // namespace
} // namespace hepatica
