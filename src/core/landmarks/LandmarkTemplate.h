#pragma once
// Named landmark templates (docs/landmarks.md): an ordered list of landmarks
// with labels, names and an optional rule for the automatic proposal. The
// built-in templates are JSON resources (resources/landmarks) compiled into
// the library; users load and save their own in the same format.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hepatica {

struct LandmarkDefinition {
  std::string label;       // control-point label, unique in the template ("1", "2", ...)
  std::string name;        // short anatomical name
  std::string description;
  nlohmann::json proposal = nlohmann::json::object(); // rule of LandmarkProposal.h; empty = no proposal
  /// Where the landmark lies on a resection path when a plan exists
  /// (PathLandmarks.h): {"path": "LHV", "at": "superior" | "inferior" | "concave"}, {"path": "LHV", "at":
  /// "outline", "side": "superior"}, {"path": "LHV", "at": "crossing", "with": "LPV", "side": "anterior"};
  /// empty = not on a path.
  nlohmann::json fromPath = nlohmann::json::object();
};

struct LandmarkTemplate {
  std::string id;          // file-name-like key ("hepatectomy-11")
  std::string name;        // shown to the user
  std::string description;
  std::string reference;
  std::vector<LandmarkDefinition> landmarks;

  int indexOf(const std::string& label) const; // -1 when absent
};

inline constexpr const char* kLandmarkTemplateFormat = "hepatica-landmark-template/1";

/// Throws std::invalid_argument naming the problem (missing id/name, no
/// landmarks, empty or repeated labels, a malformed proposal rule).
LandmarkTemplate landmarkTemplateFromJson(const nlohmann::json& j);
nlohmann::json toJson(const LandmarkTemplate& t);

/// Throws io::IOError "<path>: <reason>".
LandmarkTemplate loadLandmarkTemplate(const std::string& path);
void saveLandmarkTemplate(const LandmarkTemplate& t, const std::string& path);

/// The templates shipped with the program ("hepatectomy-11", "shape-model-11").
const std::vector<LandmarkTemplate>& builtInLandmarkTemplates();
std::optional<LandmarkTemplate> builtInLandmarkTemplate(const std::string& id);

} // namespace hepatica
