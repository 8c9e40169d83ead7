// Resection Projection module logic on scene nodes: a curve of a rotated copy
// lands on the source's own, names kept, table and chart filled, several
// subsets and a reference route; the shape refinement reaches the alignment;
// segments carried onto the source liver; a notch-anchored curve ends on the
// source's proposed notch;
// bad input says what to run first; a cancelled run changes nothing.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "ProjectionScene.h"
#include "ResectionProjectionLogic.h"
#include "TestData.h"
#include "resection/projection/NotchAnchoredCurve.h"
#include "scene/VectorMath.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"

using namespace hepatica;
namespace fs = std::filesystem;

namespace {

class ResectionProjectionTest : public ::testing::Test {
protected:
  void SetUp() override {
    scene = vtkSmartPointer<Scene>::New();
    s = test::buildProjectionScene(scene, 12, true);
  }
  ResectionProjectionParameters parameters() const {
    ResectionProjectionParameters p;
    p.sourceModelID = s.source->id();
    p.targetModelID = s.target->id();
    p.sourceLandmarksID = s.sourceLandmarks->id();
    p.targetLandmarksID = s.targetLandmarks->id();
    for (auto* c : s.targetCurves) p.targetCurveIDs.push_back(c->id());
    for (auto* c : s.sourceCurves) p.sourceCurveIDs.push_back(c->id());
    return p;
  }
  std::string errorOf(const ResectionProjectionParameters& p) const {
    try {
      ResectionProjectionLogic(scene).gather(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
  vtkSmartPointer<Scene> scene;
  test::ProjectionScene s;
};

} // namespace

TEST_F(ResectionProjectionTest, CurvesOfARotatedCopyLandOnTheSourcesOwnWithTwoSubsets) {
  ResectionProjectionLogic logic(scene);
  ResectionProjectionParameters p = parameters();
  p.subsets = "all; 1,2,3,5";
  const size_t before = scene->nodeCount();
  ResectionProjectionResult r;
  const ResectionProjectionNodes ids = logic.run(p, &r);
  ASSERT_EQ(ids.curveIDs.size(), 4u); // 2 curves x 2 subsets
  EXPECT_EQ(scene->nodeCount(), before + 4 + 4); // + display nodes
  for (size_t k = 0; k < ids.curveIDs.size(); ++k) {
    auto* n = MarkupsNode::SafeDownCast(scene->nodeByID(ids.curveIDs[k]));
    ASSERT_TRUE(n);
    EXPECT_EQ(n->name(), k % 2 ? "RHV" : "LHV");
    EXPECT_EQ(n->attribute("projection.subset"), k < 2 ? "all" : "1,2,3,5");
    EXPECT_EQ(n->attribute("projection.route"), "direct");
    std::vector<Vec3> got, own;
    for (const auto& q : n->points()) got.push_back(q.position);
    for (const auto& q : s.sourceCurves[k % 2]->points()) own.push_back(q.position);
    EXPECT_LT(curveDistance(got, own).mean, 1.0) << n->name();
  }
  // Table: per subset two curves and the average.
  ASSERT_EQ(r.table.size(), 6u);
  EXPECT_EQ(r.table[2].curve, "Average");
  EXPECT_EQ(r.table[3].subset, "1,2,3,5");
  for (const auto& row : r.table) EXPECT_LT(row.distance.mean, 1.0) << row.subset << " " << row.curve;
  ASSERT_GT(r.chartPng.size(), 1000u);
  EXPECT_EQ(std::string(r.chartPng.begin() + 1, r.chartPng.begin() + 4), "PNG");
  const fs::path dir = test::tempDir("resection-projection-logic");
  ResectionProjectionLogic::saveChart(r, (dir / "chart.svg").string());
  std::ifstream svg(dir / "chart.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("1,2,3,5 rms"), std::string::npos);
  // One undo step removes every projected curve.
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(scene->nodeCount(), before);
}

TEST_F(ResectionProjectionTest, ThroughAReferenceLiver) {
  ResectionProjectionParameters p = parameters();
  p.referenceModelID = s.reference->id();
  p.referenceLandmarksID = s.referenceLandmarks->id();
  ResectionProjectionResult r;
  const auto ids = ResectionProjectionLogic(scene).run(p, &r);
  ASSERT_EQ(ids.curveIDs.size(), 2u);
  EXPECT_TRUE(r.study.throughReference);
  EXPECT_EQ(MarkupsNode::SafeDownCast(scene->nodeByID(ids.curveIDs[0]))->attribute("projection.route"),
            "through Reference liver");
  for (const auto& row : r.table) EXPECT_LT(row.distance.mean, 1.0) << row.curve;
}

TEST_F(ResectionProjectionTest, RefineByShapeReachesTheAlignment) {
  ResectionProjectionLogic logic(scene);
  ResectionProjectionParameters p = parameters();
  const ResectionProjectionResult plain = ResectionProjectionLogic::compute(logic.gather(p));
  ASSERT_EQ(plain.study.subsets.size(), 1u);
  EXPECT_TRUE(plain.study.subsets.front().route.legs.front().refinementStages.empty());
  p.refineByShape = true;
  const ResectionProjectionInput in = logic.gather(p);
  EXPECT_TRUE(in.study.alignment.refineByShape);
  const ResectionProjectionResult refined = ResectionProjectionLogic::compute(in);
  const LiverCorrespondence& leg = refined.study.subsets.front().route.legs.front();
  EXPECT_FALSE(leg.refinementStages.empty());
  // A rotated copy: equal shape everywhere, so the refinement keeps the curves on the source's own.
  EXPECT_LT(leg.refinementMeanDisplacement, 0.01);
  for (const auto& row : refined.table) EXPECT_LT(row.distance.mean, 1.0) << row.curve;
}

TEST_F(ResectionProjectionTest, BadInputSaysWhatToRunFirst) {
  ResectionProjectionParameters p = parameters();
  // No landmarks placed on the target.
  auto* empty = scene->addNew<MarkupsNode>("empty");
  p.targetLandmarksID = empty->id();
  EXPECT_NE(errorOf(p).find("place them in the Landmarks module first"), std::string::npos) << errorOf(p);
  p.targetLandmarksID = "";
  EXPECT_NE(errorOf(p).find("Landmarks module"), std::string::npos) << errorOf(p);
  // Landmark counts differ.
  p = parameters();
  s.targetLandmarks->removePoint(5);
  EXPECT_NE(errorOf(p).find("landmark counts differ"), std::string::npos) << errorOf(p);
  p.subsets = "1,2,3,4";
  EXPECT_EQ(errorOf(p), ""); // a subset both have is fine
  p.subsets = "1,2,99";
  EXPECT_NE(errorOf(p).find("'99'"), std::string::npos) << errorOf(p);
  // Not genus 0: an open surface.
  p = parameters();
  TriMesh open = s.sourceMesh;
  open.F.conservativeResize(open.F.rows() - 1, 3);
  s.source->setPolyData(toPolyData(open));
  EXPECT_NE(errorOf(p).find("Surface module"), std::string::npos) << errorOf(p);
  p.targetCurveIDs.clear();
  EXPECT_NE(errorOf(p).find("target curve"), std::string::npos) << errorOf(p);
}

TEST_F(ResectionProjectionTest, CancelledComputationLeavesTheSceneUnchanged) {
  ResectionProjectionLogic logic(scene);
  const ResectionProjectionInput in = logic.gather(parameters());
  const size_t nodes = scene->nodeCount(), steps = scene->undoStack().size();
  int calls = 0;
  Progress* self = nullptr;
  Progress progress([&](double, const std::string&) {
    if (++calls >= 3) self->cancel();
  });
  self = &progress;
  EXPECT_THROW(ResectionProjectionLogic::compute(in, progress), Cancelled);
  EXPECT_EQ(scene->nodeCount(), nodes);
  EXPECT_EQ(scene->undoStack().size(), steps);
}

TEST_F(ResectionProjectionTest, SegmentsOfTheTargetLandOnTheSourceLiver) {
  const test::SegmentInputs inputs = test::addSegmentInputs(scene, s);
  ResectionProjectionParameters p = parameters();
  p.targetSegmentsID = inputs.segments->id();
  p.sourceLabelID = inputs.label->id();
  ResectionProjectionResult r;
  const auto ids = ResectionProjectionLogic(scene).run(p, &r);
  auto* out = SegmentationNode::SafeDownCast(scene->nodeByID(ids.segmentsID));
  ASSERT_TRUE(out);
  EXPECT_EQ(out->name(), "Target segments (projected)");
  ASSERT_EQ(out->segments().size(), 2u);
  EXPECT_EQ(out->segments()[0].name, "left");
  EXPECT_NE(out->displayNode(), inputs.segments->displayNode());
  EXPECT_NEAR(out->volumeML(out->segments()[0].id), inputs.expectedLeftML, 0.03 * inputs.expectedLeftML);
  ASSERT_EQ(r.segments.volumes.size(), 2u);
  EXPECT_NEAR(r.segments.volumes[1].sourceML, r.segments.volumes[1].targetML, 0.03 * r.segments.volumes[1].targetML);
  // Only one of the two inputs: refused.
  p.sourceLabelID.clear();
  EXPECT_NE(errorOf(p).find("needs both"), std::string::npos) << errorOf(p);
}

TEST_F(ResectionProjectionTest, ANotchAnchoredCurveEndsOnTheSourcesProposedNotch) {
  // LHV stands in for a ligament: its end nearer the target's proposed notch goes onto the source's, faded.
  const LigamentEnds source = proposedLigamentEnds(s.sourceMesh), target = proposedLigamentEnds(s.targetMesh);
  std::vector<Vec3> lhv;
  for (const auto& q : s.targetCurves[0]->points()) lhv.push_back(q.position);
  const bool lastAtNotch = distance(lhv.back(), target.notch) <= distance(lhv.front(), target.notch);
  auto projectedEnds = [&](const ResectionProjectionParameters& p, std::vector<std::string>* anchored = nullptr) {
    ResectionProjectionResult r;
    const auto ids = ResectionProjectionLogic(scene).run(p, &r);
    if (anchored) *anchored = r.study.subsets.front().anchored;
    const auto* n = MarkupsNode::SafeDownCast(scene->nodeByID(ids.curveIDs[0]));
    return std::make_pair(n->points().front().position, n->points().back().position);
  };
  ResectionProjectionParameters p = parameters();
  const auto plain = projectedEnds(p);
  const Vec3 plainNotchEnd = lastAtNotch ? plain.second : plain.first;
  ASSERT_GT(distance(plainNotchEnd, source.notch), 1.0) << "the test needs a projected end off the notch";
  p.notchAnchoredCurves = "LHV";
  std::vector<std::string> anchored;
  const auto one = projectedEnds(p, &anchored);
  EXPECT_LT(distance(lastAtNotch ? one.second : one.first, source.notch), 1e-6);
  EXPECT_LT(distance(lastAtNotch ? one.first : one.second, lastAtNotch ? plain.first : plain.second), 1.0)
      << "faded: the other end stays where the projection put it";
  EXPECT_EQ(anchored, std::vector<std::string>{"LHV"});
  p.anchorSuperiorEnd = true;
  const auto both = projectedEnds(p);
  EXPECT_LT(distance(lastAtNotch ? both.first : both.second, source.superior), 1e-6);
  p.notchAnchoredCurves = "Ligament";
  EXPECT_NE(errorOf(p).find("'Ligament'"), std::string::npos) << errorOf(p);
  p.notchAnchoredCurves.clear();
  EXPECT_NE(errorOf(p).find("superior end"), std::string::npos) << errorOf(p);
}
