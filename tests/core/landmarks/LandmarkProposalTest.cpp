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
#include "TestData.h"
#include "io/ModelIO.h"
#include "landmarks/LandmarkProposal.h"
#include "landmarks/SurfaceLandmarks.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"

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

vtkSmartPointer<vtkPolyData> moved(vtkPolyData* surface, vtkTransform* t) {
  vtkNew<vtkTransformPolyDataFilter> f;
  f->SetInputData(surface);
  f->SetTransform(t);
  f->Update();
  return f->GetOutput();
}

// The shape frame depends on the surface alone: the demo liver turned any
// way (small, quarter and half turns about each axis, an oblique one, moved)
// gets the same vertices for every landmark of both templates.
TEST_F(PhantomProposal, ShapeFrameProposalsAreTheSameVerticesHoweverTheLiverIsTurned) {
  ProposalOptions shape;
  shape.frame = ProposalFrame::Shape;
  struct Turn {
    const char* name;
    double angle, x, y, z;
  };
  const Turn turns[] = {{"10 deg about S", 10, 0, 0, 1}, {"90 deg about L", 90, 1, 0, 0}, {"90 deg about P", 90, 0, 1, 0},
                        {"180 deg about S", 180, 0, 0, 1}, {"180 deg about L", 180, 1, 0, 0},
                        {"137 deg about (1, -2, 3)", 137, 1, -2, 3}};
  for (const char* id : {"hepatectomy-11", "shape-model-11"}) {
    const LandmarkTemplate t = *builtInLandmarkTemplate(id);
    const auto before = proposeLandmarks(liver_->surface, t, shape);
    for (const Turn& turn : turns) {
      vtkNew<vtkTransform> move;
      move->Translate(-40, 25, 300);
      move->RotateWXYZ(turn.angle, turn.x, turn.y, turn.z);
      const auto after = proposeLandmarks(moved(liver_->surface, move), t, shape);
      ASSERT_EQ(after.size(), before.size());
      for (size_t i = 0; i < before.size(); ++i) {
        ASSERT_TRUE(after[i].valid()) << after[i].note;
        EXPECT_EQ(after[i].vertex, before[i].vertex) << id << " landmark " << before[i].label << ", " << turn.name;
      }
    }
  }
}

// The patient frame reads the file's axes, so a turned liver gets other
// vertices: the reason the shape frame exists.
TEST_F(PhantomProposal, PatientFrameProposalsChangeWhenTheLiverIsTurned) {
  const LandmarkTemplate t = *builtInLandmarkTemplate("hepatectomy-11");
  const auto before = proposeLandmarks(liver_->surface, t);
  vtkNew<vtkTransform> move;
  move->RotateWXYZ(90, 1, 0, 0);
  const auto after = proposeLandmarks(moved(liver_->surface, move), t);
  int same = 0;
  for (size_t i = 0; i < before.size(); ++i) same += after[i].vertex == before[i].vertex;
  EXPECT_LT(same, 6);
}

// Auto keeps a liver's patient frame and turns to the shape frame where the
// file's axes are not the patient's: a 3D-IRCADb export (RAS) read as LPS is
// a half turn about S away from its patient frame.
TEST(LandmarkProposal, AutoFrameTrustsAPatientFrameAndNotAHalfTurnedOne) {
  HEPATICA_REQUIRE_SHARED(path, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj");
  vtkSmartPointer<vtkPolyData> ras = io::readModel(path.string())->polyData();
  vtkNew<vtkTransform> toLps;
  toLps->RotateZ(180); // x, y negated
  const vtkSmartPointer<vtkPolyData> lps = moved(ras, toLps);
  const FrameChoice inLps = chooseProposalFrame(lps, ProposalFrame::Auto);
  EXPECT_EQ(inLps.frame, ProposalFrame::Patient) << inLps.reason;
  EXPECT_LT(inLps.angleToFile, 40.0);
  const FrameChoice inRas = chooseProposalFrame(ras, ProposalFrame::Auto);
  EXPECT_EQ(inRas.frame, ProposalFrame::Shape) << inRas.reason;
  EXPECT_GT(inRas.angleToFile, 140.0);
  EXPECT_GE(inRas.agreement, 0.4);
  EXPECT_EQ(chooseProposalFrame(ras, ProposalFrame::Patient).frame, ProposalFrame::Patient) << "only Auto chooses";

  // In the shape frame both get the same vertices.
  ProposalOptions shape;
  shape.frame = ProposalFrame::Shape;
  const LandmarkTemplate t = *builtInLandmarkTemplate("hepatectomy-11");
  const auto a = proposeLandmarks(lps, t, shape), b = proposeLandmarks(ras, t, shape);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].vertex, b[i].vertex) << "landmark " << a[i].label;
}

TEST(LandmarkProposal, PairFrameIsOneFrameForBothLivers) {
  HEPATICA_REQUIRE_SHARED(path, "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj");
  vtkSmartPointer<vtkPolyData> ras = io::readModel(path.string())->polyData();
  vtkNew<vtkTransform> toLps;
  toLps->RotateZ(180);
  const vtkSmartPointer<vtkPolyData> lps = moved(ras, toLps);
  // Alone, auto reads them differently (above); as a pair, both in the shape frame.
  const FrameChoice a = choosePairFrame(lps, ras, ProposalFrame::Auto), b = choosePairFrame(ras, lps, ProposalFrame::Auto);
  EXPECT_EQ(a.frame, ProposalFrame::Shape) << a.reason;
  EXPECT_EQ(b.frame, ProposalFrame::Shape) << b.reason;
  EXPECT_NE(a.reason.find("both read in the shape frame"), std::string::npos) << a.reason;
  // Two livers auto reads alike keep that frame; an explicit frame is kept.
  EXPECT_EQ(choosePairFrame(lps, lps, ProposalFrame::Auto).frame, ProposalFrame::Patient);
  EXPECT_EQ(choosePairFrame(lps, ras, ProposalFrame::Patient).frame, ProposalFrame::Patient);
}

TEST(LandmarkProposal, FrameNamesRoundTripAndUnknownOnesAreRefused) {
  for (ProposalFrame f : {ProposalFrame::Patient, ProposalFrame::Shape, ProposalFrame::PrincipalAxes, ProposalFrame::Auto})
    EXPECT_EQ(proposalFrameFromString(toString(f)), f);
  try {
    proposalFrameFromString("ras");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'ras'"), std::string::npos) << e.what();
  }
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
