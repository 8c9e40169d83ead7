#include "landmarks/LandmarkTemplate.h"

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/IOCommon.h"

namespace hepatica {

namespace detail {
const std::vector<const char*>& builtInLandmarkTemplateTexts(); // generated
}

using nlohmann::json;

int LandmarkTemplate::indexOf(const std::string& label) const {
  for (size_t i = 0; i < landmarks.size(); ++i)
    if (landmarks[i].label == label) return int(i);
  return -1;
}

namespace {

void requireRange(const json& r, const std::string& where) {
  if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() || r[0].get<double>() > r[1].get<double>())
    throw std::invalid_argument(where + ": a region range must be [lo, hi] with lo <= hi");
}

void requireVector(const json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw std::invalid_argument(where + " must be 3 numbers");
}

// The rule is interpreted by LandmarkProposal; checking it here makes a bad
// user template fail when it is loaded, not when the proposal runs.
void validateRule(const json& rule, const std::string& where) { // NOLINT(misc-no-recursion)
  if (rule.empty()) return;
  if (!rule.is_object()) throw std::invalid_argument(where + ": proposal must be an object");
  const std::string objective = rule.value("objective", "");
  static const std::set<std::string> known{"extreme", "nearest", "concave", "convex", "notch"};
  if (!known.count(objective))
    throw std::invalid_argument(where + ": unknown proposal objective '" + objective +
                                "' (extreme, nearest, concave, convex, notch)");
  if (rule.contains("on") && rule["on"] != "ridge") throw std::invalid_argument(where + ": on must be \"ridge\"");
  if (objective == "extreme") requireVector(rule.value("direction", json()), where + ": direction");
  if (objective == "nearest") requireVector(rule.value("anchor", json()), where + ": anchor");
  if (rule.contains("normal")) requireVector(rule["normal"], where + ": normal");
  if (rule.contains("near")) {
    const json& near = rule["near"];
    if (!near.is_object() || !near.value("radius", json()).is_number() ||
        !(near.value("label", json()).is_string() || near.value("rule", json()).is_object()))
      throw std::invalid_argument(where + ": near must be {\"label\": \"...\" or \"rule\": {...}, \"radius\": mm}");
    if (near.contains("rule")) validateRule(near["rule"], where + " (near rule)");
    if (near.contains("axis") && near["axis"] != "L" && near["axis"] != "P" && near["axis"] != "S")
      throw std::invalid_argument(where + ": near axis must be \"L\", \"P\" or \"S\"");
  }
  if (rule.contains("bias")) {
    if (!rule["bias"].is_object() || !rule["bias"].value("weight", json()).is_number())
      throw std::invalid_argument(where + ": bias must be {\"direction\": [l, p, s], \"weight\": w}");
    requireVector(rule["bias"].value("direction", json()), where + ": bias direction");
  }
  if (rule.contains("region")) {
    if (!rule["region"].is_object()) throw std::invalid_argument(where + ": region must be an object");
    for (const auto& [axis, range] : rule["region"].items()) {
      if (axis != "L" && axis != "P" && axis != "S")
        throw std::invalid_argument(where + ": region axis '" + axis + "' (L, P or S)");
      requireRange(range, where);
    }
  }
}

void validatePathRule(const json& rule, const std::string& where) {
  if (rule.empty()) return;
  if (!rule.is_object() || !rule.value("path", json()).is_string() || rule["path"].get<std::string>().empty())
    throw std::invalid_argument(where + ": fromPath must be {\"path\": \"LHV\", \"at\": ...}");
  static const std::set<std::string> at{"superior", "inferior", "concave", "outline", "crossing"};
  const std::string kind = rule.value("at", "");
  if (!at.count(kind))
    throw std::invalid_argument(where + ": fromPath at must be \"superior\", \"inferior\", \"concave\", "
                                        "\"outline\" or \"crossing\"");
  static const std::set<std::string> outlineSides{"superior", "inferior"};
  static const std::set<std::string> sides{"anterior", "posterior", "superior", "inferior", "left", "right"};
  const std::string side = rule.value("side", "");
  if (kind == "outline" && !outlineSides.count(side))
    throw std::invalid_argument(where + ": fromPath outline needs \"side\": \"superior\" or \"inferior\", got '" +
                                side + "'");
  if (kind == "crossing") {
    if (!rule.value("with", json()).is_string() || rule["with"].get<std::string>().empty() ||
        rule["with"] == rule["path"])
      throw std::invalid_argument(where + ": fromPath crossing needs \"with\": another path's name");
    if (!sides.count(side))
      throw std::invalid_argument(where + ": fromPath crossing needs \"side\": anterior, posterior, superior, "
                                          "inferior, left or right, got '" + side + "'");
  }
}

} // namespace

LandmarkTemplate landmarkTemplateFromJson(const json& j) {
  if (!j.is_object()) throw std::invalid_argument("a landmark template must be a JSON object");
  const std::string format = j.value("format", kLandmarkTemplateFormat);
  if (format != kLandmarkTemplateFormat)
    throw std::invalid_argument("unknown template format '" + format + "' (expected " + kLandmarkTemplateFormat + ")");
  LandmarkTemplate t;
  try {
    t.id = j.value("id", "");
    t.name = j.value("name", t.id);
    t.description = j.value("description", "");
    t.reference = j.value("reference", "");
    if (t.id.empty()) throw std::invalid_argument("template has no \"id\"");
    if (!j.contains("landmarks") || !j["landmarks"].is_array() || j["landmarks"].empty())
      throw std::invalid_argument("template '" + t.id + "' has no landmarks");
    std::set<std::string> labels;
    for (const json& l : j["landmarks"]) {
      if (!l.is_object()) throw std::invalid_argument("template '" + t.id + "': a landmark is not an object");
      LandmarkDefinition d;
      d.label = l.value("label", "");
      d.name = l.value("name", d.label);
      d.description = l.value("description", "");
      d.proposal = l.value("proposal", json::object());
      d.fromPath = l.value("fromPath", json::object());
      const std::string where = "template '" + t.id + "', landmark '" + d.label + "'";
      if (d.label.empty()) throw std::invalid_argument("template '" + t.id + "': a landmark has no label");
      if (!labels.insert(d.label).second) throw std::invalid_argument(where + ": label repeated");
      validateRule(d.proposal, where);
      validatePathRule(d.fromPath, where);
      t.landmarks.push_back(std::move(d));
    }
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("malformed landmark template: ") + e.what());
  }
  return t;
}

json toJson(const LandmarkTemplate& t) {
  json j{{"format", kLandmarkTemplateFormat}, {"id", t.id}, {"name", t.name}};
  if (!t.description.empty()) j["description"] = t.description;
  if (!t.reference.empty()) j["reference"] = t.reference;
  json list = json::array();
  for (const auto& d : t.landmarks) {
    json l{{"label", d.label}, {"name", d.name}};
    if (!d.description.empty()) l["description"] = d.description;
    if (!d.proposal.empty()) l["proposal"] = d.proposal;
    if (!d.fromPath.empty()) l["fromPath"] = d.fromPath;
    list.push_back(l);
  }
  j["landmarks"] = list;
  return j;
}

LandmarkTemplate loadLandmarkTemplate(const std::string& path) {
  io::detail::requireReadableFile(path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  try {
    return landmarkTemplateFromJson(json::parse(text.str()));
  } catch (const json::exception& e) {
    throw io::IOError(path, std::string("invalid JSON: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw io::IOError(path, e.what());
  }
}

void saveLandmarkTemplate(const LandmarkTemplate& t, const std::string& path) {
  io::detail::AtomicWrite w(path, {});
  {
    std::ofstream out(w.tempPath());
    out << toJson(t).dump(2) << "\n";
    if (!out) throw io::IOError(path, "write failed (disk full or no permission?)");
  }
  w.commit();
}

const std::vector<LandmarkTemplate>& builtInLandmarkTemplates() {
  static const std::vector<LandmarkTemplate> templates = [] {
    std::vector<LandmarkTemplate> out;
    for (const char* text : detail::builtInLandmarkTemplateTexts()) out.push_back(landmarkTemplateFromJson(json::parse(text)));
    return out;
  }();
  return templates;
}

std::optional<LandmarkTemplate> builtInLandmarkTemplate(const std::string& id) {
  for (const auto& t : builtInLandmarkTemplates())
    if (t.id == id) return t;
  return std::nullopt;
}

} // namespace hepatica
