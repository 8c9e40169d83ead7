#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSphereSource.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include "PhantomLiver.h"
#include "landmarks/LandmarkProposal.h"
#include "landmarks/SurfaceLandmarks.h"
#include "scene/MarkupsNode.h"

namespace hepatica {
namespace {

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

class PhantomProposal : public ::testing::Test {
protected:
  static void SetUpTestSuite() { liver_ = new test::PhantomLiver(test::makePhantomLiver()); }
  static void TearDownTestSuite() { delete liver_; }
  static test::PhantomLiver* liver_;
};
test::PhantomLiver* PhantomProposal::liver_ = nullptr;

// Tolerances (mm) documented in docs/landmarks.md: the phantom's liver is
// about 200 x 160 x 150 mm; a proposal is meant to be a starting point the
// user moves, and the known points are themselves defined only to a few mm.
TEST_F(PhantomProposal, ShapeModelProposalsLandNearThePhantomsKnownAnatomy) {
  ASSERT_GE(liver_->known.size(), 5u);
  const LandmarkTemplate t = *builtInLandmarkTemplate("shape-model-11");
  const auto proposals = proposeLandmarks(liver_->surface, t);
  ASSERT_EQ(proposals.size(), 11u);
  const std::map<std::string, double> tolerance{{"Indentation of gallbladder", 25}, {"Gallbladder (fundus)", 25},
                                                {"Vena cava (superior)", 25}, {"Vena cava (inferior)", 25},
                                                {"Left part of porta hepatis", 25}};
  std::vector<double> d;
  for (const auto& p : proposals) {
    ASSERT_TRUE(p.valid()) << p.label << ": " << p.note;
    EXPECT_LT(p.point.distance, 1e-6) << "proposals lie on the surface";
    auto known = liver_->known.find(p.name);
    if (known == liver_->known.end()) continue;
    d.push_back(dist(p.point.position, known->second));
    std::cout << "[ proposal ] " << p.label << " " << p.name << ": " << d.back() << " mm" << (p.note.empty() ? "" : " (" + p.note + ")") << "\n";
    EXPECT_LT(d.back(), tolerance.at(p.name)) << p.name;
  }
  std::sort(d.begin(), d.end());
  double mean = 0;
  for (double x : d) mean += x / d.size();
  std::cout << "[ proposal ] mean " << mean << " mm, median " << d[d.size() / 2] << " mm over " << d.size() << "\n";
}

TEST_F(PhantomProposal, HepatectomyGallbladderFossaLandsInTheGallbladderBed) {
  const auto proposals = proposeLandmarks(liver_->surface, *builtInLandmarkTemplate("hepatectomy-11"));
  ASSERT_EQ(proposals[5].name, "Gallbladder fossa");
  ASSERT_TRUE(liver_->known.count("Indentation of gallbladder"));
  const double d = dist(proposals[5].point.position, liver_->known.at("Indentation of gallbladder"));
  std::cout << "[ proposal ] hepatectomy 6 Gallbladder fossa: " << d << " mm\n";
  EXPECT_LT(d, 25.0);
  for (const auto& p : proposals) EXPECT_TRUE(p.valid()) << p.label;
}

TEST_F(PhantomProposal, ProposalsFollowARigidMotionOfTheSurface) {
  const LandmarkTemplate t = *builtInLandmarkTemplate("hepatectomy-11");
  const auto before = proposeLandmarks(liver_->surface, t);
  vtkNew<vtkTransform> move;
  move->Translate(30, -20, 55);
  move->RotateZ(8); // small enough for the principal-axes frame to stay matched to LPS
  vtkNew<vtkTransformPolyDataFilter> f;
  f->SetInputData(liver_->surface);
  f->SetTransform(move);
  f->Update();
  const auto after = proposeLandmarks(f->GetOutput(), t);
  ASSERT_EQ(before.size(), after.size());
  int same = 0;
  for (size_t i = 0; i < before.size(); ++i) {
    double q[3];
    move->TransformPoint(before[i].point.position.data(), q);
    same += dist({q[0], q[1], q[2]}, after[i].point.position) < 15.0;
  }
  EXPECT_GE(same, 9) << "most proposals move with the surface";
}

TEST(LandmarkProposal, ExtremeRulesFindTheEndsOfAnEllipsoid) {
  vtkNew<vtkSphereSource> s;
  s->SetThetaResolution(60);
  s->SetPhiResolution(40);
  s->SetRadius(1);
  vtkNew<vtkTransform> scale;
  scale->Scale(100, 60, 40);
  vtkNew<vtkTransformPolyDataFilter> f;
  f->SetInputConnection(s->GetOutputPort());
  f->SetTransform(scale);
  f->Update();
  LandmarkTemplate t = landmarkTemplateFromJson(nlohmann::json::parse(R"({"id": "e", "landmarks": [
    {"label": "left", "proposal": {"objective": "extreme", "direction": [1, 0, 0]}},
    {"label": "top", "proposal": {"objective": "extreme", "direction": [0, 0, 1]}},
    {"label": "front", "proposal": {"objective": "nearest", "anchor": [0.5, 0.0, 0.5]}},
    {"label": "none"}]})"));
  const auto p = proposeLandmarks(f->GetOutput(), t);
  EXPECT_LT(dist(p[0].point.position, {100, 0, 0}), 3.0);
  EXPECT_LT(dist(p[1].point.position, {0, 0, 40}), 3.0);
  EXPECT_LT(dist(p[2].point.position, {0, -60, 0}), 3.0);
  EXPECT_FALSE(p[3].valid());
  EXPECT_FALSE(p[3].note.empty());

  auto placed = vtkSmartPointer<MarkupsNode>::New();
  placed->addPoint({100, 0, 10}, "left");
  placed->addPoint({0, 0, 40}, "top");
  placed->setPointStatus(1, PositionStatus::Preview); // not confirmed: not compared
  const auto d = proposalDistances(p, *placed);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].label, "left");
  EXPECT_NEAR(d[0].distance, dist(p[0].point.position, {100, 0, 10}), 1e-9);
}

TEST(LandmarkProposal, ConcavityIsNegativeOnASphereAndPositiveInADent) {
  vtkNew<vtkSphereSource> s;
  s->SetThetaResolution(60);
  s->SetPhiResolution(40);
  s->SetRadius(50);
  s->Update();
  const Eigen::VectorXd c = surfaceConcavity(s->GetOutput(), 10.0);
  EXPECT_LT(c.maxCoeff(), 0.0);
  // Push the cap beyond z = 35 inward (mirrored): a dent around the pole.
  vtkNew<vtkPolyData> dented;
  dented->DeepCopy(s->GetOutput());
  for (vtkIdType i = 0; i < dented->GetNumberOfPoints(); ++i) {
    double p[3];
    dented->GetPoint(i, p);
    if (p[2] > 35) p[2] = 35 - 0.5 * (p[2] - 35);
    dented->GetPoints()->SetPoint(i, p);
  }
  const Eigen::VectorXd d = surfaceConcavity(dented, 10.0);
  vtkIdType pole = 0;
  for (vtkIdType i = 0; i < dented->GetNumberOfPoints(); ++i) {
    double p[3];
    dented->GetPoint(i, p);
    if (std::hypot(p[0], p[1]) < 1e-6 && p[2] > 0) pole = i;
  }
  EXPECT_GT(d[pole], 0.0);
}

} // namespace
} // namespace hepatica
