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
  EXPECT_EQ(placeOnResectionPaths(proposals, surface, hepatectomy(), paths), 4);
  const LandmarkTemplate t = hepatectomy();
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
}

} // namespace
} // namespace hepatica
