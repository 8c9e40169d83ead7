// The curve likelihood and the curve-feature refinement on generated shapes
// with a known answer: ellipsoids with a groove along a known curve.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/resection/GroovedEllipsoid.h"
#include "resection/projection/CurveFeatureRefinement.h"
#include "resection/projection/CurveLikelihood.h"
#include "resection/projection/CurveProjection.h"
#include "scene/VectorMath.h"

namespace hepatica {
namespace {

using test::Grooved;
using test::groovedEllipsoid;
using test::shifted;

struct Training {
  std::vector<Grooved> livers;
  std::vector<AnnotatedCurve> annotated;
};

/// Four annotated ellipsoids with their grooves at different places.
const Training& training() {
  static const Training t = [] {
    Training t;
    for (double g : {-30.0, -10.0, 15.0, 35.0}) t.livers.push_back(groovedEllipsoid(g));
    for (size_t k = 0; k < t.livers.size(); ++k)
      t.annotated.push_back({"groove" + std::to_string(k), &t.livers[k].mesh, nullptr, t.livers[k].groove});
    return t;
  }();
  return t;
}

TEST(CurveLikelihood, AGrooveIsFoundOnAnEllipsoidTheModelNeverSaw) {
  const CurveLikelihoodModel m = trainCurveLikelihood("groove", training().annotated);
  ASSERT_EQ(m.trainedOn.size(), 4u);
  const Grooved test = groovedEllipsoid(0.0);
  const ShapeFeatures f = curveFeatures(test.mesh);
  const std::vector<int> labels = curveLabels(test.mesh, test.groove, m.training);
  const Eigen::VectorXd p = m.probability(f);
  EXPECT_GT(rocAuc(p, labels), 0.95);
  // Hull depth alone separates a groove (it is its definition), so its AUC is near 1 too.
  for (size_t c = 0; c < f.names.size(); ++c)
    if (f.names[c] == "depth") EXPECT_GT(rocAuc(f.values.col(Eigen::Index(c)), labels), 0.9);
}

TEST(CurveFeatureRefinement, ADisplacedCurveLandsInTheGroove) {
  const CurveLikelihoodModel m = trainCurveLikelihood("groove", training().annotated);
  const Grooved test = groovedEllipsoid(0.0);
  const Eigen::VectorXd p = m.probability(curveFeatures(test.mesh));
  const std::vector<Vec3> projected = shifted(test.groove, 12.0); // a whole-curve displacement, as on real livers
  const double before = curveDistance(projected, test.groove).mean;
  ASSERT_GT(before, 10.0);
  CurveRefinementOptions o;
  o.corridorRadius = 25, o.endRadius = 15;
  const CurveRefinement r = refineCurve(test.mesh, p, projected, o);
  const CurveDistance after = curveDistance(r.curve, test.groove);
  EXPECT_LT(after.mean, 2.0) << "before " << before;
  EXPECT_LT(after.max, 8.0); // before: >= 12 everywhere
  EXPECT_GT(r.meanLikelihoodAfter, r.meanLikelihoodBefore);
  EXPECT_GT(r.endShift[0], 8.0);
  // Ends kept: the path still runs into the groove between them.
  o.endRadius = 0;
  const CurveRefinement kept = refineCurve(test.mesh, p, projected, o);
  EXPECT_LT(curveDistance(kept.curve, test.groove).mean, 0.6 * before);
  EXPECT_LT(kept.endShift[0], 7.0); // the nearest corridor vertex to a point ~1 mm off a ~4 mm mesh
}

TEST(CurveFeatureRefinement, AShiftedCurveIsMovedBackAsAWholeBeforeThePath) {
  const CurveLikelihoodModel m = trainCurveLikelihood("groove", training().annotated);
  const Grooved test = groovedEllipsoid(0.0);
  const Eigen::VectorXd p = m.probability(curveFeatures(test.mesh));
  const std::vector<Vec3> projected = shifted(test.groove, 18.0);
  CurveRefinementOptions o;
  o.corridorRadius = 6, o.endRadius = 0, o.keepSpan = false; // too narrow to reach the groove without the shift
  const double without = curveDistance(refineCurve(test.mesh, p, projected, o).curve, test.groove).mean;
  EXPECT_GT(without, 10.0);
  o.shiftRadius = 25;
  const CurveRefinement r = refineCurve(test.mesh, p, projected, o);
  EXPECT_LT(curveDistance(r.curve, test.groove).mean, 2.5) << "without the shift " << without;
  EXPECT_GT(norm(r.shift), 12.0);
  // A flat likelihood gives a curve on the surface no reason to move: it stays.
  const CurveRefinement flat = refineCurve(test.mesh, Eigen::VectorXd::Constant(test.mesh.vertexCount(), 0.5), test.groove, o);
  EXPECT_EQ(norm(flat.shift), 0.0);
  o.shiftStep = 0;
  EXPECT_THROW(refineCurve(test.mesh, p, projected, o), std::invalid_argument);
}

TEST(CurveFeatureRefinement, WithoutAFeatureTheCurveStaysInItsCorridor) {
  // A flat likelihood: the path is the shortest one between the ends, inside the corridor.
  const Grooved test = groovedEllipsoid(0.0);
  const std::vector<Vec3> projected = shifted(test.groove, 12.0);
  CurveRefinementOptions o;
  o.corridorRadius = 10;
  const CurveRefinement r = refineCurve(test.mesh, Eigen::VectorXd::Constant(test.mesh.vertexCount(), 0.5), projected, o);
  for (const Vec3& q : r.curve) EXPECT_LE(pointToPolyline(q, projected), 10.0 + 4.0); // a resampled edge may cut a corner
}

TEST(CurveLikelihood, TheLeaveOutIsHonoured) {
  // A liver whose "groove" label is elsewhere: left out, it changes nothing; kept in, it changes the model.
  std::vector<AnnotatedCurve> with = training().annotated;
  const Grooved wrong = groovedEllipsoid(20.0);
  std::vector<Vec3> elsewhere; // surface vertices along x = -20 on the anterior face: no groove there
  for (Eigen::Index i = 0; i < wrong.mesh.V.rows(); ++i)
    if (std::abs(wrong.mesh.V(i, 0) + 20) < 2 && wrong.mesh.V(i, 1) < -30)
      elsewhere.push_back({wrong.mesh.V(i, 0), wrong.mesh.V(i, 1), wrong.mesh.V(i, 2)});
  std::sort(elsewhere.begin(), elsewhere.end(), [](const Vec3& a, const Vec3& b) { return a[2] < b[2]; });
  with.push_back({"wrongly-labelled", &wrong.mesh, nullptr, elsewhere});
  const CurveLikelihoodModel clean = trainCurveLikelihood("groove", training().annotated);
  const CurveLikelihoodModel out = trainCurveLikelihood("groove", with, {"wrongly-labelled"});
  const CurveLikelihoodModel in = trainCurveLikelihood("groove", with);
  EXPECT_EQ(out.trainedOn, clean.trainedOn);
  EXPECT_EQ((out.weights - clean.weights).norm(), 0.0);
  EXPECT_GT((in.weights - clean.weights).norm(), 1e-3);
  EXPECT_EQ(in.trainedOn.size(), 5u);
  std::vector<std::string> all;
  for (const AnnotatedCurve& a : with) all.push_back(a.name);
  EXPECT_THROW(trainCurveLikelihood("groove", with, all), std::invalid_argument);
}

TEST(CurveLikelihood, ModelsRoundTripThroughJsonAndBadFilesAreRefused) {
  const CurveLikelihoodModel m = trainCurveLikelihood("groove", training().annotated);
  const std::vector<CurveLikelihoodModel> back = curveModelsFromJson(curveModelsToJson({m}), "model.json");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].curve, "groove");
  EXPECT_EQ(back[0].trainedOn, m.trainedOn);
  const ShapeFeatures f = curveFeatures(training().livers[0].mesh);
  EXPECT_LT((back[0].probability(f) - m.probability(f)).cwiseAbs().maxCoeff(), 1e-12);
  try {
    curveModelsFromJson("{\"format\": \"something else\"}", "x.json");
    FAIL() << "a foreign JSON was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.json"), std::string::npos);
  }
  EXPECT_THROW(curveModelsFromJson("{not json", "y.json"), std::runtime_error);
  ShapeFeatures fewer = f;
  fewer.names.pop_back();
  fewer.values.conservativeResize(Eigen::NoChange, fewer.values.cols() - 1);
  EXPECT_THROW(m.probability(fewer), std::invalid_argument);
}

TEST(CurveLikelihood, BoostedTreesFindAGrooveOnAnEllipsoidTheyNeverSaw) {
  CurveTrainingOptions o;
  o.boostedRounds = 60, o.treeDepth = 2;
  const CurveLikelihoodModel m = trainCurveLikelihood("groove", training().annotated, {}, o);
  ASSERT_TRUE(m.boosted());
  EXPECT_EQ(m.trees.size(), 60u);
  const Grooved test = groovedEllipsoid(0.0);
  const ShapeFeatures f = curveFeatures(test.mesh);
  EXPECT_GT(rocAuc(m.probability(f), curveLabels(test.mesh, test.groove, m.training)), 0.95);
  // The grooves lie at different left-right places, so what the trees use most is the groove's shape, not a position.
  const auto most = std::max_element(m.gainByChannel.begin(), m.gainByChannel.end()) - m.gainByChannel.begin();
  EXPECT_EQ(m.channels[size_t(most)].rfind("position", 0), std::string::npos) << m.channels[size_t(most)];
}

TEST(CurveLikelihood, BoostedTreesExpressABandOneLinearChannelCannot) {
  // Positives where one channel lies in a middle band: no single weight on that channel separates them, two
  // thresholds do.
  ShapeFeatures f;
  f.names = {"x"};
  f.values.resize(1000, 1);
  for (Eigen::Index v = 0; v < f.values.rows(); ++v) f.values(v, 0) = double(v % 100) / 100.0;
  std::vector<int> labels(size_t(f.values.rows()));
  for (size_t v = 0; v < labels.size(); ++v) labels[v] = f.values(Eigen::Index(v), 0) > 0.4 && f.values(Eigen::Index(v), 0) <= 0.6;
  CurveLikelihoodModel stumps;
  stumps.curve = "band", stumps.channels = f.names;
  stumps.trees = {{{0, 0.4, 1, 2, 0}, {-1, 0, -1, -1, -2}, {0, 0.6, 3, 4, 0}, {-1, 0, -1, -1, 2}, {-1, 0, -1, -1, -2}}};
  EXPECT_GT(rocAuc(stumps.probability(f), labels), 0.99);
  CurveLikelihoodModel linear = stumps;
  linear.trees.clear(), linear.weights = Eigen::VectorXd::Ones(1);
  EXPECT_LT(std::abs(rocAuc(linear.probability(f), labels) - 0.5), 0.05);
}

TEST(CurveLikelihood, BoostedModelsRoundTripThroughJsonAndBadTreesAreRefused) {
  CurveTrainingOptions o;
  o.boostedRounds = 20, o.treeDepth = 2;
  const CurveLikelihoodModel m = trainCurveLikelihood("groove", training().annotated, {}, o);
  const std::string text = curveModelsToJson({m});
  const std::vector<CurveLikelihoodModel> back = curveModelsFromJson(text, "boosted.json");
  ASSERT_EQ(back.size(), 1u);
  ASSERT_TRUE(back[0].boosted());
  EXPECT_EQ(back[0].trees.size(), m.trees.size());
  const ShapeFeatures f = curveFeatures(training().livers[1].mesh);
  EXPECT_LT((back[0].probability(f) - m.probability(f)).cwiseAbs().maxCoeff(), 1e-12);
  std::string bad = text;
  const size_t at = bad.find("\"left\": ");
  ASSERT_NE(at, std::string::npos);
  bad.replace(at, bad.find(',', at) - at, "\"left\": 9999");
  try {
    curveModelsFromJson(bad, "bad-tree.json");
    FAIL() << "a tree pointing outside itself was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad-tree.json"), std::string::npos);
  }
  CurveTrainingOptions wrong;
  wrong.boostedRounds = 10, wrong.treeDepth = 0;
  EXPECT_THROW(trainCurveLikelihood("groove", training().annotated, {}, wrong), std::invalid_argument);
}

TEST(CurveFeatureRefinement, KeepSpanStopsBothEndsFromGatheringAtOneLikelySpot) {
  const Grooved test = groovedEllipsoid(0.0);
  const Vec3 middle = test.groove[test.groove.size() / 2];
  Eigen::VectorXd p(test.mesh.vertexCount());
  for (int v = 0; v < test.mesh.vertexCount(); ++v) {
    const Vec3 q{test.mesh.V(v, 0), test.mesh.V(v, 1), test.mesh.V(v, 2)};
    p[v] = std::exp(-std::pow(std::hypot(q[0] - middle[0], q[1] - middle[1], q[2] - middle[2]) / 10.0, 2));
  }
  auto span = [](const std::vector<Vec3>& c) {
    return std::hypot(c.front()[0] - c.back()[0], c.front()[1] - c.back()[1], c.front()[2] - c.back()[2]);
  };
  CurveRefinementOptions o;
  o.corridorRadius = 30, o.endRadius = 80, o.keepSpan = false; // ends free to reach the spot
  const double projected = span(test.groove);
  EXPECT_LT(span(refineCurve(test.mesh, p, test.groove, o).curve), 0.5 * projected);
  o.keepSpan = true;
  EXPECT_GE(span(refineCurve(test.mesh, p, test.groove, o).curve), projected - 4.0); // one edge of snapping
}

TEST(CurveFeatureRefinement, RefusesBadInput) {
  const Grooved test = groovedEllipsoid(0.0);
  const Eigen::VectorXd p = Eigen::VectorXd::Constant(test.mesh.vertexCount(), 0.5);
  EXPECT_THROW(refineCurve(test.mesh, Eigen::VectorXd::Zero(3), test.groove), std::invalid_argument);
  EXPECT_THROW(refineCurve(test.mesh, p, {test.groove.front()}), std::invalid_argument);
  CurveRefinementOptions o;
  o.epsilon = 0;
  EXPECT_THROW(refineCurve(test.mesh, p, test.groove, o), std::invalid_argument);
}

TEST(RocAuc, CountsTiesHalfAndIgnoresUnlabelled) {
  Eigen::VectorXd s(5);
  s << 0.1, 0.4, 0.4, 0.9, 5.0;
  EXPECT_DOUBLE_EQ(rocAuc(s, {0, 0, 1, 1, -1}), (1 + 1 + 0.5 + 1) / 4.0);
  EXPECT_TRUE(std::isnan(rocAuc(s, {0, 0, 0, 0, -1})));
}

} // namespace
} // namespace hepatica
