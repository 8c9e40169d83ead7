#include <cmath>

#include <gtest/gtest.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkTriangleFilter.h>

#include "landmarks/PathLandmarks.h"

namespace hepatica {
namespace {

constexpr double kRadius = 50;

Vec3 onSphere(double latDeg, double lonDeg) {
  const double lat = latDeg * M_PI / 180, lon = lonDeg * M_PI / 180;
  return {kRadius * std::cos(lat) * std::cos(lon), kRadius * std::cos(lat) * std::sin(lon), kRadius * std::sin(lat)};
}

double dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

vtkSmartPointer<vtkPolyData> sphere() {
  vtkNew<vtkSphereSource> s;
  s->SetRadius(kRadius);
  s->SetThetaResolution(90);
  s->SetPhiResolution(90);
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(s->GetOutputPort());
  tri->Update();
  return tri->GetOutput();
}

// A smooth dimple 8 mm deep, 20 mm wide, pressed in radially at `centre`.
void dent(vtkPolyData* surface, const Vec3& centre) {
  vtkPoints* pts = surface->GetPoints();
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i) {
    Vec3 p;
    pts->GetPoint(i, p.data());
    const double d = dist(p, centre), depth = 8 * std::exp(-d * d / (2 * 10.0 * 10.0));
    const double s = (kRadius - depth) / kRadius;
    pts->SetPoint(i, p[0] * s, p[1] * s, p[2] * s);
  }
  pts->Modified();
}

SurfaceCurve meridian(const std::string& name, double lon, double fromLat, double toLat) {
  SurfaceCurve c;
  c.name = name;
  for (int k = 0; k <= 60; ++k) c.points.push_back(onSphere(fromLat + (toLat - fromLat) * k / 60.0, lon));
  return c;
}

LandmarkTemplate hepatectomy() { return *builtInLandmarkTemplate("hepatectomy-11"); }

// hepatectomy-11 with the session-9 rule for 3-5, 7-9: the paths' ends.
LandmarkTemplate hepatectomyAtPathEnds() {
  LandmarkTemplate t = hepatectomy();
  const std::map<std::string, std::string> at{{"3", "superior"}, {"4", "inferior"}, {"5", "superior"},
                                              {"7", "inferior"}, {"8", "superior"}, {"9", "inferior"}};
  for (auto& d : t.landmarks)
    if (at.count(d.label)) d.fromPath = {{"path", d.fromPath.value("path", "")}, {"at", at.at(d.label)}};
  return t;
}

TEST(PathLandmarks, TheHepatectomyTemplateDefinesItsPathLandmarksOnThePaths) {
  const LandmarkTemplate t = hepatectomy();
  const std::map<std::string, std::string> path{{"3", "LHV"}, {"4", "LHV"}, {"5", "MHV"}, {"7", "MHV"},
                                                {"8", "RHV"}, {"9", "RHV"}, {"10", "LPV"}, {"11", "RPV"}};
  for (const auto& d : t.landmarks) {
    if (path.count(d.label)) EXPECT_EQ(d.fromPath.value("path", ""), path.at(d.label)) << d.label;
    else EXPECT_TRUE(d.fromPath.empty()) << d.label << " is an anatomical point, not on a path";
  }
}

TEST(PathLandmarks, SuperiorAndInferiorAreThePathsEndsAlongS) {
  const auto surface = sphere();
  // The LHV path is drawn from its inferior end up; the MHV path top down.
  const std::vector<SurfaceCurve> paths{meridian("LHV", 30, -50, 65), meridian("MHV", -20, 70, -40)};
  std::vector<LandmarkProposal> proposals;
  const LandmarkTemplate t = hepatectomyAtPathEnds();
  EXPECT_EQ(placeOnResectionPaths(proposals, surface, t, paths), 4);
  auto at = [&](const std::string& label) { return proposals[size_t(t.indexOf(label))]; };
  EXPECT_LT(dist(at("3").point.position, onSphere(65, 30)), 0.5);
  EXPECT_LT(dist(at("4").point.position, onSphere(-50, 30)), 0.5);
  EXPECT_LT(dist(at("5").point.position, onSphere(70, -20)), 0.5);
  EXPECT_LT(dist(at("7").point.position, onSphere(-40, -20)), 0.5);
  for (const char* l : {"3", "4", "5", "7"}) {
    EXPECT_TRUE(at(l).valid()) << l;
    EXPECT_NE(at(l).note.find("path"), std::string::npos) << at(l).note;
  }
  // RHV not given: 8 and 9 are left as they were (unplaced here), saying why.
  EXPECT_FALSE(at("8").valid());
  EXPECT_NE(at("8").note.find("no RHV path given"), std::string::npos) << at("8").note;
}

TEST(PathLandmarks, ConcaveIsWhereThePathCrossesTheMostConcaveSurface) {
  auto surface = sphere();
  const Vec3 hilum = onSphere(-10, 120);
  dent(surface, hilum);
  // The LPV path runs over the dimple, off its middle; the RPV path misses it.
  const std::vector<SurfaceCurve> paths{meridian("LPV", 120, -50, 60), meridian("RPV", -60, -50, 60)};
  std::vector<LandmarkProposal> proposals;
  EXPECT_EQ(placeOnResectionPaths(proposals, surface, hepatectomy(), paths), 2);
  const LandmarkTemplate t = hepatectomy();
  const Vec3 lpv = proposals[size_t(t.indexOf("10"))].point.position;
  const double r = std::hypot(lpv[0], lpv[1], lpv[2]);
  EXPECT_LT(dist({lpv[0] * kRadius / r, lpv[1] * kRadius / r, lpv[2] * kRadius / r}, hilum), 4.0)
      << "the LPV exit lies in the dimple";
  EXPECT_LT(r, kRadius - 6) << "on the dented surface, not on the path's undented points";
  EXPECT_TRUE(proposals[size_t(t.indexOf("11"))].valid());
}

TEST(PathLandmarks, ProposalsAreReplacedOnlyWherePathsAreGivenAndMismatchesRefused) {
  const auto surface = sphere();
  const LandmarkTemplate t = hepatectomy();
  std::vector<LandmarkProposal> proposals = proposeLandmarks(surface, t);
  const auto before = proposals;
  EXPECT_EQ(placeOnResectionPaths(proposals, surface, t, {meridian("RHV", 200, -30, 30)}), 2);
  for (size_t i = 0; i < t.landmarks.size(); ++i) {
    const std::string& l = t.landmarks[i].label;
    if (l == "8" || l == "9") EXPECT_NE(proposals[i].point.cell, -1) << l;
    else if (!t.landmarks[i].fromPath.empty()) EXPECT_NE(proposals[i].note.find("proposal kept"), std::string::npos) << l;
    if (l != "8" && l != "9") EXPECT_EQ(proposals[i].vertex, before[i].vertex) << l;
  }
  std::vector<LandmarkProposal> wrong(3);
  EXPECT_THROW(placeOnResectionPaths(wrong, surface, t, {}), std::invalid_argument);
}

// A sphere cut by known planes (Couinaud's scheme on a ball): the hepatic-vein
// paths lie in the sagittal planes x = 20 (LHV), 0 (MHV), -20 (RHV), each an
// arc from posterior-superior over the top, down the anterior face, under
// the bottom and up the back to just above the equator; the portal paths lie in the transverse
// plane z = -10, LPV on the left (x > 0), RPV on the right ending on MHV.
constexpr double kPortalZ = -10;

SurfaceCurve sagittalArc(const std::string& name, double x) {
  SurfaceCurve c;
  c.name = name;
  const double r = std::sqrt(kRadius * kRadius - x * x);
  for (int k = 0; k <= 200; ++k) {
    const double t = (60 + 320.0 * k / 200) * M_PI / 180; // 60 and 380 deg: y > 0 (posterior), z > 0
    c.points.push_back({x, r * std::cos(t), r * std::sin(t)});
  }
  return c;
}

SurfaceCurve portalArc(const std::string& name, double fromDeg, double toDeg) {
  SurfaceCurve c;
  c.name = name;
  const double r = std::sqrt(kRadius * kRadius - kPortalZ * kPortalZ);
  for (int k = 0; k <= 200; ++k) {
    const double t = (fromDeg + (toDeg - fromDeg) * k / 200) * M_PI / 180;
    c.points.push_back({r * std::cos(t), r * std::sin(t), kPortalZ});
  }
  return c;
}

// Where the sagittal plane x meets the portal plane on the sphere, on the
// posterior (+1) or anterior (-1) side.
Vec3 portalMeeting(double x, double posterior) {
  return {x, posterior * std::sqrt(kRadius * kRadius - x * x - kPortalZ * kPortalZ), kPortalZ};
}

LandmarkTemplate pathTemplate(const nlohmann::json& rules) {
  nlohmann::json j = {{"id", "paths-test"}, {"landmarks", nlohmann::json::array()}};
  int label = 1;
  for (const auto& r : rules) j["landmarks"].push_back({{"label", std::to_string(label++)}, {"fromPath", r}});
  return landmarkTemplateFromJson(j);
}

std::vector<SurfaceCurve> couinaudPaths() {
  return {sagittalArc("LHV", 20), sagittalArc("MHV", 0), sagittalArc("RHV", -20), portalArc("LPV", -80, 80),
          portalArc("RPV", 90, 270)};
}

TEST(PathLandmarks, CrossingsAreWhereEachHepaticVeinPathMeetsThePortalPathsInFrontAndBehind) {
  const auto surface = sphere();
  const LandmarkTemplate t = pathTemplate({
      {{"path", "LHV"}, {"at", "crossing"}, {"with", "LPV"}, {"side", "anterior"}},
      {{"path", "LHV"}, {"at", "crossing"}, {"with", "LPV"}, {"side", "posterior"}},
      {{"path", "MHV"}, {"at", "crossing"}, {"with", "RPV"}, {"side", "anterior"}},
      {{"path", "MHV"}, {"at", "crossing"}, {"with", "RPV"}, {"side", "posterior"}},
      {{"path", "RHV"}, {"at", "crossing"}, {"with", "RPV"}, {"side", "anterior"}},
      {{"path", "RHV"}, {"at", "crossing"}, {"with", "RPV"}, {"side", "posterior"}},
  });
  std::vector<LandmarkProposal> proposals;
  ASSERT_EQ(placeOnResectionPaths(proposals, surface, t, couinaudPaths()), 6);
  const std::vector<Vec3> expected{portalMeeting(20, -1), portalMeeting(20, 1), portalMeeting(0, -1),
                                   portalMeeting(0, 1),   portalMeeting(-20, -1), portalMeeting(-20, 1)};
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_LT(dist(proposals[i].point.position, expected[i]), 1.5) << t.landmarks[i].label;
    EXPECT_NE(proposals[i].note.find("meets"), std::string::npos) << proposals[i].note;
  }
  // Six distinct points: the closest two are the 20 mm between neighbouring planes.
  for (size_t i = 0; i < 6; ++i)
    for (size_t j = i + 1; j < 6; ++j) EXPECT_GT(dist(proposals[i].point.position, proposals[j].point.position), 15);
}

TEST(PathLandmarks, ACrossingNotMadeOnTheAskedSideFallsBackToThePathsFarthestPoint) {
  const auto surface = sphere();
  const LandmarkTemplate t = pathTemplate({
      {{"path", "LHV"}, {"at", "crossing"}, {"with", "LPV"}, {"side", "anterior"}},
      {{"path", "LHV"}, {"at", "crossing"}, {"with", "LPV"}, {"side", "posterior"}},
      {{"path", "MHV"}, {"at", "crossing"}, {"with", "RPV"}, {"side", "anterior"}},
  });
  // LPV only behind (y > 0), no RPV at all.
  std::vector<LandmarkProposal> proposals;
  ASSERT_EQ(placeOnResectionPaths(proposals, surface, t, {sagittalArc("LHV", 20), sagittalArc("MHV", 0),
                                                          portalArc("LPV", 0, 80)}),
            3);
  const double r20 = std::sqrt(kRadius * kRadius - 400);
  EXPECT_LT(dist(proposals[0].point.position, {20, -r20, 0}), 1.5) << "the LHV path's most anterior point";
  EXPECT_NE(proposals[0].note.find("only on the other side"), std::string::npos) << proposals[0].note;
  EXPECT_LT(dist(proposals[1].point.position, portalMeeting(20, 1)), 1.5);
  EXPECT_LT(dist(proposals[2].point.position, {0, -kRadius, 0}), 1.5) << "the MHV path's most anterior point";
  EXPECT_NE(proposals[2].note.find("no RPV path given"), std::string::npos) << proposals[2].note;
}

TEST(PathLandmarks, MeetingsAreOnePointPerApproachIncludingAPathThatEndsOnTheOther) {
  const std::vector<Vec3> meetings = pathMeetings(sagittalArc("MHV", 0), portalArc("RPV", 90, 270), 3.0);
  ASSERT_EQ(meetings.size(), 2u) << "RPV starts and ends on MHV";
  EXPECT_LT(dist(meetings[0], portalMeeting(0, -1)), 1.0) << "in the order of the MHV path: in front first";
  EXPECT_LT(dist(meetings[1], portalMeeting(0, 1)), 1.0);
  EXPECT_TRUE(pathMeetings(sagittalArc("LHV", 20), sagittalArc("RHV", -20), 3.0).empty());
}

TEST(PathLandmarks, OutlineIsWhereThePathCrossesTheRimOfTheAnteriorView) {
  // The anterior view's outline of a sphere is its coronal great circle y = 0:
  // the LHV arc crosses it at its top and its bottom, not at its ends.
  const auto surface = sphere();
  const LandmarkTemplate t = pathTemplate({
      {{"path", "LHV"}, {"at", "outline"}, {"side", "superior"}},
      {{"path", "LHV"}, {"at", "outline"}, {"side", "inferior"}},
      {{"path", "LHV"}, {"at", "superior"}},
  });
  std::vector<LandmarkProposal> proposals;
  ASSERT_EQ(placeOnResectionPaths(proposals, surface, t, {sagittalArc("LHV", 20)}), 3);
  const double r20 = std::sqrt(kRadius * kRadius - 400);
  EXPECT_LT(dist(proposals[0].point.position, {20, 0, r20}), 3.0);
  EXPECT_LT(dist(proposals[1].point.position, {20, 0, -r20}), 3.0);
  EXPECT_NE(proposals[0].note.find("outline"), std::string::npos) << proposals[0].note;
  EXPECT_GT(dist(proposals[2].point.position, proposals[0].point.position), 20) << "the superior end is elsewhere";
}

TEST(PathLandmarks, TheHepatectomyTemplateTakesTheAnteriorPortalCrossingsAndTheInferiorBorder) {
  // Session 10's reading (docs/resection.md "Session 10: Table 4 on phantom
  // pairs"): 3, 5, 8 where LPV / RPV meet the hepatic-vein path in front,
  // 4, 7, 9 where the path crosses the anterior view's outline below.
  const auto surface = sphere();
  const LandmarkTemplate t = hepatectomy();
  std::vector<LandmarkProposal> proposals;
  ASSERT_EQ(placeOnResectionPaths(proposals, surface, t, couinaudPaths()), 8);
  auto at = [&](const std::string& label) { return proposals[size_t(t.indexOf(label))].point.position; };
  const std::map<std::string, Vec3> expected{
      {"3", portalMeeting(20, -1)}, {"5", portalMeeting(0, -1)}, {"8", portalMeeting(-20, -1)},
      {"4", {20, 0, -std::sqrt(kRadius * kRadius - 400)}}, {"7", {0, 0, -kRadius}},
      {"9", {-20, 0, -std::sqrt(kRadius * kRadius - 400)}}};
  for (const auto& [label, point] : expected) EXPECT_LT(dist(at(label), point), 3.0) << label;
}

TEST(PathLandmarks, TemplateRuleIsCheckedAndRoundTrips) {
  nlohmann::json j = toJson(hepatectomy());
  EXPECT_EQ(landmarkTemplateFromJson(j).landmarks[2].fromPath, hepatectomy().landmarks[2].fromPath);
  j["landmarks"][2]["fromPath"]["at"] = "middle";
  try {
    landmarkTemplateFromJson(j);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("landmark '3'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fromPath at"), std::string::npos) << e.what();
  }
  j["landmarks"][2]["fromPath"] = {{"at", "superior"}};
  EXPECT_THROW(landmarkTemplateFromJson(j), std::invalid_argument);
  auto refused = [&](const nlohmann::json& rule, const std::string& why) {
    j["landmarks"][2]["fromPath"] = rule;
    try {
      landmarkTemplateFromJson(j);
      ADD_FAILURE() << rule.dump() << ": no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused({{"path", "LHV"}, {"at", "crossing"}, {"side", "anterior"}}, "\"with\": another path");
  refused({{"path", "LHV"}, {"at", "crossing"}, {"with", "LHV"}, {"side", "anterior"}}, "\"with\": another path");
  refused({{"path", "LHV"}, {"at", "crossing"}, {"with", "LPV"}, {"side", "front"}}, "got 'front'");
  refused({{"path", "LHV"}, {"at", "outline"}, {"side", "anterior"}}, "outline needs");
  j["landmarks"][2]["fromPath"] = {{"path", "LHV"}, {"at", "crossing"}, {"with", "LPV"}, {"side", "anterior"}};
  EXPECT_EQ(landmarkTemplateFromJson(j).landmarks[2].fromPath["with"], "LPV");
}

} // namespace
} // namespace hepatica
