#include "io/MarkupsIO.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace hepatica::io {

namespace {

std::string stem(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  const std::string ext = detail::fullExtension(path);
  return name.substr(0, name.size() - std::min(name.size(), ext.size()));
}

std::string readAll(const std::string& path) {
  detail::requireReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// --- .mrk.json reading --------------------------------------------------------

Vec3 readVec3(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) throw IOError(path, "control point position must be 3 numbers or \"\"");
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    v[i] = j.at(i).get<double>();
    if (!std::isfinite(v[i])) throw IOError(path, "control point position is not finite");
  }
  return v;
}

ControlPoint readPoint(const json& cp, bool ras, const std::string& path) {
  ControlPoint p;
  p.id = cp.value("id", std::string());
  p.label = cp.value("label", std::string());
  p.description = cp.value("description", std::string());
  p.associatedNodeID = cp.value("associatedNodeID", std::string());
  const bool hasPosition = cp.contains("position") && !cp["position"].is_string();
  if (hasPosition) p.position = readVec3(cp["position"], path);
  if (cp.contains("orientation")) {
    const json& o = cp["orientation"];
    if (!o.is_array() || o.size() != 9) throw IOError(path, "control point orientation must be 9 numbers");
    for (int i = 0; i < 9; ++i) p.orientation[i] = o.at(i).get<double>();
  }
  p.selected = cp.value("selected", true);
  p.locked = cp.value("locked", false);
  p.visible = cp.value("visibility", true);
  const std::string status = cp.value("positionStatus", hasPosition ? "defined" : "undefined");
  try {
    p.status = positionStatusFromString(status);
  } catch (const std::invalid_argument& e) {
    throw IOError(path, e.what());
  }
  if (ras) {  // Slicer RAS -> LPS: negate x, y and the first two rows of the orientation
    p.position[0] = -p.position[0], p.position[1] = -p.position[1];
    for (int i = 0; i < 6; ++i) p.orientation[i] = -p.orientation[i];
  }
  return p;
}

vtkSmartPointer<MarkupsNode> readMarkup(const json& m, const std::string& path, int index) {
  if (!m.is_object()) throw IOError(path, "markup " + std::to_string(index) + " is not an object");
  auto node = vtkSmartPointer<MarkupsNode>::New();
  try {
    node->setType(MarkupsNode::typeFromName(m.at("type").get<std::string>()));
  } catch (const std::invalid_argument& e) {
    throw IOError(path, std::string(e.what()) + " (supported: Fiducial, Curve, ClosedCurve, Plane)");
  }
  const std::string cs = m.value("coordinateSystem", "LPS");
  if (cs != "LPS" && cs != "RAS") throw IOError(path, "unknown coordinateSystem '" + cs + "' (LPS or RAS)");
  node->setName(m.value("name", stem(path) + (index ? "_" + std::to_string(index) : std::string())));
  node->setLabelFormat(m.value("labelFormat", std::string("%N-%d")));
  for (const json& cp : m.value("controlPoints", json::array())) {
    if (!cp.is_object()) throw IOError(path, "control point is not an object");
    if (node->addControlPoint(readPoint(cp, cs == "RAS", path)) < 0)
      throw IOError(path, "too many control points for a " + MarkupsNode::typeName(node->type()));
  }
  node->setLocked(m.value("locked", false));
  if (m.contains("display") && m["display"].is_object()) node->setAttribute(kDisplayAttribute, m["display"].dump());
  // Node attributes (e.g. landmark surface bindings); Slicer ignores the key.
  if (m.contains("attributes") && m["attributes"].is_object())
    for (const auto& [key, value] : m["attributes"].items())
      if (value.is_string()) node->setAttribute(key, value.get<std::string>());
  return node;
}

std::vector<vtkSmartPointer<MarkupsNode>> readJson(const std::string& path) {
  const std::string text = readAll(path);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    throw IOError(path, std::string("invalid JSON: ") + e.what());
  }
  if (!root.is_object() || !root.contains("markups") || !root["markups"].is_array())
    throw IOError(path, "not a markups file (no \"markups\" list)");
  std::vector<vtkSmartPointer<MarkupsNode>> out;
  try {
    int i = 0;
    for (const json& m : root["markups"]) out.push_back(readMarkup(m, path, i++));
  } catch (const json::exception& e) {
    throw IOError(path, std::string("invalid markups content: ") + e.what());
  }
  if (out.empty()) throw IOError(path, "file contains no markups");
  return out;
}

// --- CSV ------------------------------------------------------------------------

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
    else if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

double parseNumber(const std::string& s, const std::string& path, int line) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  if (s.empty() || !end || *end != '\0' || !std::isfinite(v))
    throw IOError(path, "line " + std::to_string(line) + ": '" + s + "' is not a number");
  return v;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

std::vector<vtkSmartPointer<MarkupsNode>> readCsv(const std::string& path) {
  std::istringstream in(readAll(path));
  std::string line;
  std::getline(in, line);
  const auto header = splitCsv(trimmed(line));
  const bool withStatus = header.size() == 5 && header[4] == "status";
  if (header.size() < 4 || header[0] != "label" || header[1] != "x" || header[2] != "y" || header[3] != "z" ||
      (header.size() > 4 && !withStatus))
    throw IOError(path, "CSV header must be 'label,x,y,z' or 'label,x,y,z,status'");
  auto node = vtkSmartPointer<MarkupsNode>::New();
  node->setName(stem(path));
  for (int n = 2; std::getline(in, line); ++n) {
    line = trimmed(line);
    if (line.empty()) continue;
    const auto f = splitCsv(line);
    if (f.size() != header.size()) throw IOError(path, "line " + std::to_string(n) + ": expected " + std::to_string(header.size()) + " fields");
    ControlPoint p;
    p.label = f[0];
    for (int a = 0; a < 3; ++a) p.position[a] = parseNumber(f[1 + a], path, n);
    try {
      if (withStatus) p.status = positionStatusFromString(f[4]);
    } catch (const std::invalid_argument& e) {
      throw IOError(path, "line " + std::to_string(n) + ": " + e.what());
    }
    node->addControlPoint(p);
  }
  return {node};
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

void writeCsv(const MarkupsNode& node, std::ostream& out) {
  out << "label,x,y,z,status\n";
  for (const auto& p : node.points())
    out << csvField(p.label) << ',' << num(p.position[0]) << ',' << num(p.position[1]) << ',' << num(p.position[2])
        << ',' << toString(p.status) << '\n';
}

// --- .mrk.json writing ----------------------------------------------------------

json pointJson(const ControlPoint& p) {
  json j;
  j["id"] = p.id;
  j["label"] = p.label;
  j["description"] = p.description;
  j["associatedNodeID"] = p.associatedNodeID;
  // Undefined points keep their last position too, so a round trip is exact.
  j["position"] = p.position;
  j["orientation"] = p.orientation;
  j["selected"] = p.selected;
  j["locked"] = p.locked;
  j["visibility"] = p.visible;
  j["positionStatus"] = toString(p.status);
  return j;
}

json displayJson(const MarkupsNode& node) {
  json d = json::object();
  if (node.hasAttribute(kDisplayAttribute)) d = json::parse(node.attribute(kDisplayAttribute), nullptr, false);
  if (!d.is_object()) d = json::object();
  if (auto* dn = MarkupsDisplayNode::SafeDownCast(node.displayNode())) {
    d["visibility"] = dn->visible();
    d["opacity"] = dn->opacity();
    d["color"] = dn->color();
    d["selectedColor"] = dn->selectedColor();
    d["glyphSize"] = dn->glyphSize();
    d["useGlyphScale"] = false;
    d["pointLabelsVisibility"] = dn->labelsVisible();
  }
  return d;
}

json markupJson(const MarkupsNode& node) {
  json m;
  m["type"] = MarkupsNode::typeName(node.type());
  m["name"] = node.name();
  m["coordinateSystem"] = "LPS";
  m["coordinateUnits"] = "mm";
  m["locked"] = node.locked();
  m["fixedNumberOfControlPoints"] = false;
  m["labelFormat"] = node.labelFormat();
  if (node.type() == MarkupsNode::Type::Plane) m["planeType"] = node.pointCount() == 3 ? "3Points" : "PointNormal";
  json cps = json::array();
  for (const auto& p : node.points()) cps.push_back(pointJson(p));
  m["controlPoints"] = cps;
  m["measurements"] = json::array();
  const json d = displayJson(node);
  if (!d.empty()) m["display"] = d;
  json attributes = json::object();
  for (const auto& [key, value] : node.attributes())
    if (key != kDisplayAttribute) attributes[key] = value;
  if (!attributes.empty()) m["attributes"] = attributes;
  return m;
}

void writeText(const std::string& file, const std::string& text, const std::string& path) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw IOError(path, "write failed (disk full or no permission?)");
}

} // namespace

std::vector<vtkSmartPointer<MarkupsNode>> readMarkups(const std::string& path) {
  const std::string ext = detail::fullExtension(path);
  if (ext == ".mrk.json" || ext == ".json") return readJson(path);
  if (ext == ".csv") return readCsv(path);
  throw IOError(path, "unsupported markups extension '" + ext + "' (supported: .mrk.json, .json, .csv)");
}

void writeMarkups(const std::vector<MarkupsNode*>& nodes, const std::string& path, const WriteOptions& options) {
  const std::string ext = detail::fullExtension(path);
  if (ext != ".mrk.json" && ext != ".json" && ext != ".csv")
    throw IOError(path, "unsupported markups extension '" + ext + "' (supported: .mrk.json, .json, .csv)");
  if (nodes.empty()) throw IOError(path, "no markups to write");
  std::string text;
  if (ext == ".csv") {
    if (nodes.size() != 1) throw IOError(path, "a CSV file holds exactly one markups node");
    std::ostringstream s;
    writeCsv(*nodes.front(), s);
    text = s.str();
  } else {
    json root;
    root["@schema"] = kMarkupsSchema;
    root["markups"] = json::array();
    for (MarkupsNode* n : nodes) root["markups"].push_back(markupJson(*n));
    text = root.dump(4) + "\n";
  }
  detail::AtomicWrite w(path, options);
  writeText(w.tempPath(), text, path);
  w.commit();
}

void writeMarkups(const std::vector<vtkSmartPointer<MarkupsNode>>& nodes, const std::string& path,
                  const WriteOptions& options) {
  std::vector<MarkupsNode*> raw(nodes.begin(), nodes.end());
  writeMarkups(raw, path, options);
}

void applyStoredDisplay(const MarkupsNode& node, MarkupsDisplayNode& display) {
  if (!node.hasAttribute(kDisplayAttribute)) return;
  const json d = json::parse(node.attribute(kDisplayAttribute), nullptr, false);
  if (!d.is_object()) return;
  ModifyScope batch(&display);
  auto color = [&](const char* key) -> std::optional<Color> {
    if (!d.contains(key) || !d[key].is_array() || d[key].size() != 3) return std::nullopt;
    Color c;
    for (int i = 0; i < 3; ++i) c[i] = d[key][i].is_number() ? d[key][i].get<double>() : 0.0;
    return c;
  };
  if (auto c = color("color")) display.setColor(*c);
  if (d.contains("opacity") && d["opacity"].is_number()) display.setOpacity(d["opacity"].get<double>());
  if (d.contains("visibility") && d["visibility"].is_boolean()) display.setVisible(d["visibility"].get<bool>());
  if (d.contains("glyphSize") && d["glyphSize"].is_number()) display.setGlyphSize(d["glyphSize"].get<double>());
  if (d.contains("pointLabelsVisibility") && d["pointLabelsVisibility"].is_boolean())
    display.setLabelsVisible(d["pointLabelsVisibility"].get<bool>());
}

} // namespace hepatica::io
