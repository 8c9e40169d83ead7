// Liver Segmentation module logic, headless: parameters (presets, form
// fields, the CLI's --params file), running on a small phantom, replacing
// results undoably, cancellation and bad seeds.
#include <atomic>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "LiverSegmentationLogic.h"
#include "SeedsLogic.h"
#include "TestData.h"
#include "evaluation/SegmentationMetrics.h"
#include "phantom/AbdominalPhantom.h"
#include "phantom/PhantomScene.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"

using namespace hepatica;
using nlohmann::json;
using Logic = LiverSegmentationLogic;

namespace {

size_t leafCount(const json& j) {
  size_t n = 0;
  for (const auto& v : j) n += v.is_object() ? leafCount(v) : 1;
  return n;
}

const ParameterField& fieldAt(const std::vector<ParameterField>& fields, const std::string& path) {
  for (const auto& f : fields)
    if (f.path() == path) return f;
  throw std::runtime_error("no field " + path);
}

// A small phantom (160 x 160 x 40, 0.8 x 0.8 x 3 mm) in a scene, generated once.
struct LiverSegmentationOnPhantom : ::testing::Test {
  static Phantom* phantom;
  static void SetUpTestSuite() {
    PhantomOptions o;
    o.size = {160, 160, 40};
    o.spacing = {0.8, 0.8, 3.0};
    o.organMap = false;
    phantom = new Phantom(generatePhantom(o));
  }
  static void TearDownTestSuite() { delete phantom; }

  vtkNew<Scene> scene;
  Logic logic{scene};
  VolumeNode* ct = nullptr;
  SegmentationNode* truth = nullptr;
  MarkupsNode* seeds = nullptr;

  void SetUp() override {
    Phantom copy = *phantom;
    copy.ct = VolumeNode::SafeDownCast(phantom->ct->clone());
    copy.liverLabel = SegmentationNode::SafeDownCast(phantom->liverLabel->clone());
    addPhantomToScene(*scene, copy);
    ct = scene->nodesOfType<VolumeNode>().front();
    truth = scene->nodesOfType<SegmentationNode>().front();
    seeds = scene->nodesOfType<MarkupsNode>().front();
    scene->undoStack().clear();
  }

  double voe(const SegmentationNode& seg) {
    return evaluateSegmentation(seg, seg.segments().at(0).id, *truth, truth->segments().at(0).id).voe;
  }
  LiverSegmentationParameters fast() {
    auto p = Logic::preset("best");
    p.surface.targetVertices = 5000;
    return p;
  }
};
Phantom* LiverSegmentationOnPhantom::phantom = nullptr;

} // namespace

TEST(LiverSegmentationParameters, PresetsByName) {
  EXPECT_EQ(json(Logic::preset("best")), json(LiverSegmentationParameters::best()));
  EXPECT_EQ(json(Logic::preset("paper")), json(LiverSegmentationParameters::paper()));
  EXPECT_NE(json(Logic::preset("best")), json(Logic::preset("paper")));
  EXPECT_THROW(Logic::preset("fastest"), std::invalid_argument);
  EXPECT_EQ(Logic::presetNames().front(), "best"); // the default comes first
}

TEST(LiverSegmentationParameters, FormFieldsCoverEveryParameterAndRoundTrip) {
  for (const char* name : {"best", "paper"}) {
    const LiverSegmentationParameters p = Logic::preset(name);
    const std::vector<ParameterField> fields = Logic::parameterFields(p);
    EXPECT_EQ(fields.size(), leafCount(json(p))) << name;
    std::set<std::string> paths;
    for (const auto& f : fields) paths.insert(f.path());
    EXPECT_EQ(paths.size(), fields.size()) << "duplicate field";
    EXPECT_EQ(json(Logic::parametersFromFields(fields)), json(p)) << name;
  }
  const auto fields = Logic::parameterFields(Logic::preset("best"));
  EXPECT_EQ(fieldAt(fields, "seedModel.window").kind, ParameterField::Kind::Int);
  EXPECT_EQ(fieldAt(fields, "graphCut.alpha").kind, ParameterField::Kind::Double);
  EXPECT_EQ(fieldAt(fields, "compensateWindow").kind, ParameterField::Kind::Bool);
  EXPECT_EQ(fieldAt(fields, "compensateWindow").group, "seedModel");
  const ParameterField& mode = fieldAt(fields, "graphCut.mode");
  EXPECT_EQ(mode.kind, ParameterField::Kind::Choice);
  EXPECT_EQ(mode.choices, (std::vector<std::string>{"slice2d", "volume3d"}));
  // Stages in pipeline order: the seed model before the MRL before the graph cut.
  auto rank = [&](const std::string& path) {
    for (size_t i = 0; i < fields.size(); ++i)
      if (fields[i].path() == path) return i;
    return fields.size();
  };
  EXPECT_LT(rank("seedModel.window"), rank("mrl.iterations"));
  EXPECT_LT(rank("mrl.iterations"), rank("anisotropy.lambda"));
  EXPECT_LT(rank("anisotropy.lambda"), rank("graphCut.alpha"));
  EXPECT_LT(rank("graphCut.alpha"), rank("postProcessing.bottleneckRatio"));
  EXPECT_EQ(Logic::groupTitle("graphCut"), "4. Graph cut (§2.5)");

  // An edited field comes back in the parameters.
  auto edited = fields;
  for (auto& f : edited)
    if (f.path() == "graphCut.alpha") f.value = 0.45;
    else if (f.path() == "graphCut.mode") f.value = "volume3d";
  const auto p = Logic::parametersFromFields(edited);
  EXPECT_DOUBLE_EQ(p.graphCut.alpha, 0.45);
  EXPECT_EQ(p.graphCut.mode, GraphCutMode::Volume3D);
}

TEST(LiverSegmentationParameters, ParameterFilesAreTheCliFormat) {
  const auto dir = test::tempDir("liverseg-params");
  const std::string full = (dir / "full.json").string();
  Logic::writeParameterFile(Logic::preset("paper"), full);
  EXPECT_EQ(json(Logic::readParameterFile(full, Logic::preset("best"))), json(Logic::preset("paper")));

  // A partial file overrides only its keys (as hepatica-cli segment --params).
  const std::string patch = (dir / "patch.json").string();
  std::ofstream(patch) << R"({"graphCut": {"alpha": 0.5}, "mrl": {"iterations": 7}})";
  auto p = Logic::readParameterFile(patch, Logic::preset("best"));
  auto expected = Logic::preset("best");
  expected.graphCut.alpha = 0.5;
  expected.mrl.iterations = 7;
  EXPECT_EQ(json(p), json(expected));

  const std::string typo = (dir / "typo.json").string();
  std::ofstream(typo) << R"({"graphCut": {"alfa": 0.5}})";
  try {
    Logic::readParameterFile(typo, Logic::preset("best"));
    ADD_FAILURE() << "unknown key accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(typo), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("graphCut.alfa"), std::string::npos) << e.what();
  }
  const std::string broken = (dir / "broken.json").string();
  std::ofstream(broken) << "{ alpha: ";
  EXPECT_THROW(Logic::readParameterFile(broken, Logic::preset("best")), std::runtime_error);
  EXPECT_THROW(Logic::readParameterFile((dir / "missing.json").string(), Logic::preset("best")), std::runtime_error);
}

TEST_F(LiverSegmentationOnPhantom, RunCreatesTheLiverAndItsSurface) {
  LiverSegmentationResult r;
  SegmentationOutputs out = logic.run(ct, seeds, fast(), noProgress(), &r);
  ASSERT_NE(out.segmentation, nullptr);
  ASSERT_NE(out.surface, nullptr);
  const SegmentationNode& seg = *out.segmentation;
  ASSERT_EQ(seg.segments().size(), 1u);
  EXPECT_EQ(seg.segments()[0].name, "Liver");
  EXPECT_EQ(seg.segments()[0].labelValue, 1);
  EXPECT_EQ(seg.referencedNode(role::SegmentationOf), ct);
  EXPECT_TRUE(seg.geometry().approxEquals(ct->geometry()));
  const double v = voe(seg);
  std::cout << "small phantom VOE " << v << " %, pipeline " << r.totalSeconds() << " s\n";
  EXPECT_LT(v, 20.0);
  EXPECT_GT(out.surface->polyData()->GetNumberOfPoints(), 100);
  EXPECT_FALSE(r.timings.empty());
  // No maps unless asked for; one undo step takes everything away.
  EXPECT_EQ(out.probability, nullptr);
  EXPECT_EQ(logic.resultNode(ct->id(), Logic::kMRL), nullptr);
  EXPECT_EQ(scene->undoStack().size(), 1u);
  scene->undoStack().undo();
  EXPECT_EQ(logic.resultNode(ct->id(), Logic::kSegmentation), nullptr);
  EXPECT_EQ(logic.resultNode(ct->id(), Logic::kSurface), nullptr);
  EXPECT_EQ(scene->nodesOfType<SegmentationNode>().size(), 1u); // the ground truth
}

TEST_F(LiverSegmentationOnPhantom, RerunReplacesTheResultUndoablyAndShowsMaps) {
  SegmentationOutputs first = logic.run(ct, seeds, fast());
  const size_t nodes = scene->nodeCount();
  const size_t voxels = first.segmentation->voxelCount(first.segmentation->segments()[0].id);
  auto p = fast();
  p.keepIntermediateMaps = true;
  p.mrl.iterations = 1;
  LiverSegmentationResult r;
  SegmentationOutputs second = logic.run(ct, seeds, p, noProgress(), &r);
  EXPECT_EQ(second.segmentation, first.segmentation); // replaced, not piled up
  EXPECT_EQ(second.surface, first.surface);
  EXPECT_EQ(scene->nodesOfType<SegmentationNode>().size(), 3u); // truth, result, graph cut
  ASSERT_TRUE(second.probability && second.mrl && second.anisotropy && second.graphCut);
  // Maps on the volume of interest, placed where the VOI lies in the CT.
  int dims[3];
  second.mrl->imageData()->GetDimensions(dims);
  EXPECT_EQ(dims[0], r.voi.size(0));
  EXPECT_EQ(dims[2], r.voi.size(2));
  const Vec3 lo = ct->geometry().indexToPhysical({double(r.voi.lo[0]), double(r.voi.lo[1]), double(r.voi.lo[2])});
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(second.mrl->geometry().origin[a], lo[a], 1e-9);
  EXPECT_EQ(second.graphCut->voxelCount(second.graphCut->segments()[0].id), countNonZero(r.graphCut));
  // Shown one at a time.
  EXPECT_TRUE(logic.showMap(ct->id(), Logic::kProbability));
  EXPECT_TRUE(second.probability->displayNode()->visible());
  EXPECT_FALSE(second.mrl->displayNode()->visible());
  EXPECT_TRUE(logic.showMap(ct->id(), ""));
  EXPECT_FALSE(second.probability->displayNode()->visible());

  // Undo restores the first result and drops the maps.
  scene->undoStack().undo();
  EXPECT_EQ(scene->nodeCount(), nodes);
  ASSERT_EQ(logic.resultNode(ct->id(), Logic::kSegmentation), first.segmentation);
  EXPECT_EQ(first.segmentation->voxelCount(first.segmentation->segments()[0].id), voxels);
  EXPECT_EQ(logic.resultNode(ct->id(), Logic::kMRL), nullptr);
  // A later run without maps removes stale ones.
  scene->undoStack().redo();
  ASSERT_NE(logic.resultNode(ct->id(), Logic::kMRL), nullptr);
  logic.run(ct, seeds, fast());
  EXPECT_EQ(logic.resultNode(ct->id(), Logic::kMRL), nullptr);
  EXPECT_EQ(logic.resultNode(ct->id(), Logic::kGraphCut), nullptr);
}

TEST_F(LiverSegmentationOnPhantom, CancelLeavesTheSceneUnchanged) {
  const size_t nodes = scene->nodeCount();
  const SegmentationInputs in = logic.prepare(ct, seeds, fast());
  std::atomic<bool> sawGraphCut{false};
  // Cancelled as the user would, from outside while a stage runs: the
  // pipeline's next report throws.
  Progress* self = nullptr;
  Progress progress([&](double, const std::string& stage) {
    if (stage != "graph cut") return;
    sawGraphCut = true;
    self->cancel();
  });
  self = &progress;
  bool cancelled = false;
  std::thread worker([&] {
    try {
      Logic::compute(in, progress);
    } catch (const Cancelled&) {
      cancelled = true;
    }
  });
  worker.join();
  EXPECT_TRUE(cancelled);
  EXPECT_TRUE(sawGraphCut);
  EXPECT_EQ(scene->nodeCount(), nodes);
  EXPECT_EQ(scene->undoStack().size(), 0u);
  EXPECT_EQ(logic.resultNode(ct->id(), Logic::kSegmentation), nullptr);
}

TEST_F(LiverSegmentationOnPhantom, ACTRemovedDuringTheRunGetsNoResult) {
  const SegmentationInputs in = logic.prepare(ct, seeds, fast());
  LiverSegmentationResult r; // as if computed: the CT is gone when it arrives
  int dims[3];
  ct->imageData()->GetDimensions(dims);
  r.mask = Mask(dims[0], dims[1], dims[2], {1, 1, 1}, 1);
  scene->removeNodeAndDisplays(ct);
  const size_t nodes = scene->nodeCount(), steps = scene->undoStack().size();
  EXPECT_THROW(logic.apply(in, r), std::runtime_error);
  EXPECT_EQ(scene->nodeCount(), nodes);
  EXPECT_EQ(scene->undoStack().size(), steps);
}

TEST_F(LiverSegmentationOnPhantom, BadInputIsAClearErrorBeforeAnyWork) {
  auto p = fast();
  SeedsLogic seedsLogic(scene);
  MarkupsNode* empty = seedsLogic.createSeedList(ct);
  auto message = [&](const VolumeNode* v, const MarkupsNode* m) {
    try {
      logic.prepare(v, m, p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(nullptr, seeds).find("no CT"), std::string::npos);
  EXPECT_NE(message(ct, nullptr).find("no seed list"), std::string::npos);
  EXPECT_NE(message(ct, empty).find("no seeds"), std::string::npos);
  // A seed on tissue that is no liver (fat, lung, bone: the first such spot found).
  Vec3 bad{0, 0, 0};
  bool found = false;
  for (int y = 4; y < 160 && !found; y += 8)
    for (int x = 4; x < 160 && !found; x += 8) {
      bad = ct->geometry().indexToPhysical({double(x), double(y), 20});
      found = checkSeed(*ct, 0, bad, p).status == SeedCheck::Status::OutsideLiverRange;
    }
  ASSERT_TRUE(found) << "the phantom has no non-liver tissue";
  seedsLogic.addSeed(empty, bad);
  const std::string air = message(ct, empty);
  EXPECT_NE(air.find("seed 1"), std::string::npos) << air;
  EXPECT_NE(air.find("outside the plausible liver range"), std::string::npos) << air;
  seedsLogic.moveSeed(empty, 0, {1e4, 0, 0});
  EXPECT_NE(message(ct, empty).find("outside the volume"), std::string::npos);
}
