#pragma once
// Logic of the Liver Segmentation module (Qt-free): parameters (presets, the
// `hepatica-cli segment --params` JSON file, a flat list of form fields),
// running segmentLiver on a copy of the inputs, and turning a result into
// scene nodes in one undo step. Re-running replaces the content of the
// previous result nodes of the same CT instead of adding new ones.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <vtkSmartPointer.h>

#include "segmentation/LiverSegmentationPipeline.h"

namespace hepatica {

class MarkupsNode;
class ModelNode;
class Node;
class Scene;
class SegmentationNode;
class UndoStep;
class VolumeNode;

/// What a run needs, copied from the scene on the GUI thread so that the
/// computation never touches the scene.
struct SegmentationInputs {
  vtkSmartPointer<VolumeNode> ct; ///< detached deep copy
  std::vector<Vec3> seeds;        ///< defined control points, LPS mm
  std::string ctID, seedsID;
  LiverSegmentationParameters params;
};

/// The nodes a run created or updated.
struct SegmentationOutputs {
  SegmentationNode* segmentation = nullptr;
  ModelNode* surface = nullptr;
  VolumeNode* probability = nullptr;
  VolumeNode* mrl = nullptr;
  VolumeNode* anisotropy = nullptr;
  SegmentationNode* graphCut = nullptr;
};

/// One entry of the parameter form: `section`.`key` of the parameter JSON
/// (section empty for top-level keys); `group` is the stage it is shown with.
struct ParameterField {
  enum class Kind { Bool, Int, Double, Choice, Text };
  std::string section, key, group;
  Kind kind = Kind::Double;
  nlohmann::json value;
  std::vector<std::string> choices; ///< Choice only
  std::string path() const { return section.empty() ? key : section + "." + key; }
};

class LiverSegmentationLogic {
public:
  /// Marks result nodes: the value names the kind (see the k* kinds), and
  /// kSourceAttribute holds the CT's ID.
  static constexpr const char* kResultAttribute = "LiverSegmentation.Result";
  static constexpr const char* kSourceAttribute = "LiverSegmentation.CT";
  static constexpr const char* kSegmentation = "segmentation";
  static constexpr const char* kSurface = "surface";
  static constexpr const char* kProbability = "probability";
  static constexpr const char* kMRL = "mrl";
  static constexpr const char* kAnisotropy = "anisotropy";
  static constexpr const char* kGraphCut = "graphCut";
  /// The intermediate maps in pipeline order.
  static const std::vector<std::string>& mapKinds();

  explicit LiverSegmentationLogic(Scene* scene) : scene_(scene) {}
  Scene* scene() const { return scene_; }

  // --- parameters ----------------------------------------------------------
  static std::vector<std::string> presetNames() { return {"best", "paper"}; }
  /// "best" (the default) or "paper"; std::invalid_argument otherwise.
  static LiverSegmentationParameters preset(const std::string& name);
  /// The keys of `patch` on top of `base` (unknown keys throw
  /// std::invalid_argument naming the key as written), as the CLI's --params.
  static LiverSegmentationParameters withPatch(const LiverSegmentationParameters& base, const nlohmann::json& patch);
  /// Reads a parameter file onto `base`; std::runtime_error "<path>: <reason>".
  static LiverSegmentationParameters readParameterFile(const std::string& path,
                                                       const LiverSegmentationParameters& base);
  /// Writes every parameter (a complete file for --params).
  static void writeParameterFile(const LiverSegmentationParameters& params, const std::string& path);
  /// Every parameter as a form field, grouped by stage in pipeline order.
  static std::vector<ParameterField> parameterFields(const LiverSegmentationParameters& params);
  static LiverSegmentationParameters parametersFromFields(const std::vector<ParameterField>& fields);
  /// Display title of a field group ("seedModel" -> "1. Seed probability (§2.1)").
  static std::string groupTitle(const std::string& group);

  // --- running -------------------------------------------------------------
  /// Copies the inputs; std::invalid_argument with a clear message for a
  /// missing CT or seed list, no seeds, or a seed the pipeline would refuse.
  SegmentationInputs prepare(const VolumeNode* ct, const MarkupsNode* seeds,
                             const LiverSegmentationParameters& params) const;
  /// The pipeline on the copies (any thread); throws Cancelled on cancel.
  static LiverSegmentationResult compute(const SegmentationInputs& inputs, Progress& progress);
  /// Puts the result in the scene as one undo step "Liver segmentation":
  /// segmentation "Liver" (label 1, segmentationOf the CT), surface model,
  /// and with keepIntermediateMaps the maps on the volume of interest.
  /// `visibleMap` (one of mapKinds() or empty) is the overlay shown.
  SegmentationOutputs apply(const SegmentationInputs& inputs, const LiverSegmentationResult& result,
                            const std::string& visibleMap = {});
  /// prepare + compute + apply, for scripts and tests.
  SegmentationOutputs run(const VolumeNode* ct, const MarkupsNode* seeds, const LiverSegmentationParameters& params,
                          Progress& progress = noProgress(), LiverSegmentationResult* resultOut = nullptr);

  /// The result node of `kind` for the CT with `ctID`, or null.
  Node* resultNode(const std::string& ctID, const std::string& kind) const;
  /// Shows the map `kind` of the CT's results and hides the others (display
  /// state, not an undo step); empty shows none. False when there is no such map.
  bool showMap(const std::string& ctID, const std::string& kind);

private:
  static constexpr const char* kStepLabel = "Liver segmentation";
  SegmentationOutputs applyStep(VolumeNode* ct, const SegmentationInputs& in, const LiverSegmentationResult& result,
                                const std::string& visibleMap);
  template <class T> T* reuseOrAdd(const std::string& ctID, const std::string& kind, const std::string& name,
                                  UndoStep& step, bool& created);
  void putSegmentation(const VolumeNode& ct, const SegmentationInputs& in, const LiverSegmentationResult& r,
                       SegmentationOutputs& out, UndoStep& step);
  void putSurface(const VolumeNode& ct, const LiverSegmentationResult& r, SegmentationOutputs& out, UndoStep& step);
  void putMaps(const VolumeNode& ct, bool keep, const LiverSegmentationResult& r, SegmentationOutputs& out,
               UndoStep& step);
  void removeResult(const std::string& ctID, const std::string& kind);
  VolumeNode* putMap(const VolumeNode& ct, const Volume<float>& map, const Box& voi, const std::string& kind,
                     const std::string& name, const std::string& colorMap, UndoStep& step);

  Scene* scene_;
};

} // namespace hepatica
