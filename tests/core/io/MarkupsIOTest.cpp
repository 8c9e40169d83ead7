// Markups round trips (.mrk.json and CSV) and Slicer RAS files.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "IoTestUtil.h"
#include "io/MarkupsIO.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"

namespace fs = std::filesystem;
using namespace hepatica;
using namespace hepatica::test;

namespace {

vtkSmartPointer<MarkupsNode> markups(MarkupsNode::Type type, const std::string& name, int n) {
  auto m = vtkSmartPointer<MarkupsNode>::New();
  m->setName(name);
  m->setType(type);
  for (int i = 0; i < n; ++i) {
    ControlPoint p;
    p.position = {i * 1.1 + 0.123456789012345, -i * 2.2, 3.3e-7 * i};
    p.label = name + " #" + std::to_string(i);
    p.description = i == 1 ? "with, comma \"quoted\"" : "";
    p.associatedNodeID = i == 0 ? "Volume1" : "";
    p.orientation = {0, 1, 0, -1, 0, 0, 0, 0, 1};
    p.selected = i % 2 == 0;
    p.locked = i == 1;
    p.visible = i != 2;
    p.status = i == 2 ? PositionStatus::Undefined : (i == 1 ? PositionStatus::Preview : PositionStatus::Defined);
    m->addControlPoint(p);
  }
  m->setLocked(type == MarkupsNode::Type::Plane);
  return m;
}

TEST(MarkupsIO, JsonRoundTripEveryType) {
  std::vector<vtkSmartPointer<MarkupsNode>> in{markups(MarkupsNode::Type::PointList, "F", 4),
                                               markups(MarkupsNode::Type::OpenCurve, "C", 5),
                                               markups(MarkupsNode::Type::ClosedCurve, "CC", 3),
                                               markups(MarkupsNode::Type::Plane, "P", 3)};
  in[0]->setLabelFormat("LM-%d");
  const auto dir = tempDir("mrkrt");
  const std::string path = (dir / "all.mrk.json").string();
  io::writeMarkups(in, path);
  const auto root = nlohmann::json::parse(readFile(path));
  EXPECT_EQ(root["@schema"], io::kMarkupsSchema);
  EXPECT_EQ(root["markups"][0]["coordinateSystem"], "LPS");
  auto out = io::readMarkups(path);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i]->name(), in[i]->name());
    EXPECT_EQ(out[i]->type(), in[i]->type());
    EXPECT_EQ(out[i]->locked(), in[i]->locked());
    EXPECT_EQ(out[i]->labelFormat(), in[i]->labelFormat());
    EXPECT_EQ(out[i]->points(), in[i]->points()) << in[i]->name();
  }
  fs::remove_all(dir);
}

TEST(MarkupsIO, SlicerRasFileIsConvertedAndDisplayKept) {
  const auto dir = tempDir("mrkras");
  const std::string path = (dir / "F.mrk.json").string();
  writeFile(path, R"({"@schema": "x", "markups": [{"type": "Fiducial", "coordinateSystem": "RAS",
    "controlPoints": [{"id": "1", "label": "F-1", "position": [1.5, -2.0, 3.0],
      "orientation": [-1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0], "positionStatus": "defined"},
      {"id": "2", "label": "F-2", "position": "", "positionStatus": "undefined"}],
    "display": {"color": [0.1, 0.2, 0.3], "glyphSize": 7.5, "visibility": false}}]})");
  auto out = io::readMarkups(path);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]->name(), "F");
  const ControlPoint& p = out[0]->point(0);
  EXPECT_EQ(p.position, (Vec3{-1.5, 2.0, 3.0}));
  EXPECT_EQ(p.orientation[0], 1.0);
  EXPECT_EQ(p.orientation[4], 1.0);
  EXPECT_EQ(out[0]->point(1).status, PositionStatus::Undefined);
  auto display = vtkSmartPointer<MarkupsDisplayNode>::New();
  io::applyStoredDisplay(*out[0], *display);
  EXPECT_EQ(display->color(), (Color{0.1, 0.2, 0.3}));
  EXPECT_EQ(display->glyphSize(), 7.5);
  EXPECT_FALSE(display->visible());
  fs::remove_all(dir);
}

TEST(MarkupsIO, CsvRoundTrip) {
  auto m = markups(MarkupsNode::Type::PointList, "landmarks", 4);
  const auto dir = tempDir("mrkcsv");
  const std::string path = (dir / "landmarks.csv").string();
  io::writeMarkups(std::vector<vtkSmartPointer<MarkupsNode>>{m}, path);
  auto out = io::readMarkups(path);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0]->pointCount(), 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(out[0]->point(i).label, m->point(i).label);
    EXPECT_EQ(out[0]->point(i).position, m->point(i).position);
    EXPECT_EQ(out[0]->point(i).status, m->point(i).status);
  }
  writeFile((dir / "plain.csv").string(), "label,x,y,z\r\nA,1,2,3\r\n\"B, b\",4,5,6\r\n");
  auto plain = io::readMarkups((dir / "plain.csv").string());
  EXPECT_EQ(plain[0]->point(1).label, "B, b");
  EXPECT_EQ(plain[0]->point(1).position, (Vec3{4, 5, 6}));
  expectIOError([&] { io::writeMarkups(std::vector<vtkSmartPointer<MarkupsNode>>{m, m}, path); }, path, "exactly one");
  fs::remove_all(dir);
}

} // namespace
