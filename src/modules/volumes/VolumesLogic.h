#pragma once
// Logic of the Volumes module (Qt-free): volume information, undoable edits
// of the volume display (window/level, colour map, interpolation) and
// resampling to a new spacing as a new volume node.
#include <string>
#include <vector>

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include "image/ResampleVolume.h"
#include "scene/ImageGeometry.h"
#include "util/Progress.h"

namespace hepatica {

class Scene;
class VolumeNode;
class VolumeDisplayNode;

struct WindowLevelPreset {
  std::string name;
  double window;
  double level;
};

struct VolumeInfo {
  int dimensions[3] = {0, 0, 0};
  Vec3 spacing{1, 1, 1};
  Vec3 origin{0, 0, 0};
  Mat3 direction{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  std::string scalarType;  // "short", "unsigned char", ...
  int components = 0;
  double range[2] = {0, 0};
  double sizeMB = 0;       // voxel data in MiB
  bool valid = false;      // false: no image
};

/// Everything a resample needs, captured on the GUI thread so the worker
/// never touches the scene.
struct ResampleRequest {
  vtkSmartPointer<vtkImageData> image;
  ImageGeometry geometry;
  std::string sourceID;
  std::string name;        // of the new node
  Vec3 spacing{1, 1, 1};
  Interpolation interpolation = Interpolation::Linear;
};

class VolumesLogic {
public:
  explicit VolumesLogic(Scene* scene) : scene_(scene) {}
  Scene* scene() const { return scene_; }

  static const std::vector<WindowLevelPreset>& presets();  // abdomen, liver, bone, lung
  static const std::vector<std::string>& colorMaps();      // grey, hot, rainbow, viridis
  static VolumeInfo info(const VolumeNode* volume);

  // Undoable display edits; false when nothing changed.
  bool setWindowLevel(VolumeNode* volume, double window, double level);
  bool applyPreset(VolumeNode* volume, const std::string& presetName);
  bool setColorMap(VolumeNode* volume, const std::string& name);
  bool setInterpolate(VolumeNode* volume, bool on);
  /// Groups the edits until endInteraction() into one undo step (a slider drag).
  void beginInteraction(VolumeNode* volume, const std::string& label);
  void endInteraction();

  /// Captures the inputs (GUI thread). Throws std::invalid_argument for a
  /// volume without image or a non-positive spacing.
  static ResampleRequest prepareResample(const VolumeNode* volume, const Vec3& spacing, Interpolation interpolation);
  /// The computation (any thread); throws Cancelled when cancelled.
  static ResampledImage computeResample(const ResampleRequest& request, Progress& progress);
  /// Adds "<name>_resampled" with the source's display settings, as one undo step (GUI thread).
  VolumeNode* addResampled(const ResampleRequest& request, const ResampledImage& result);
  /// All three at once, synchronously.
  VolumeNode* resample(VolumeNode* volume, const Vec3& spacing, Interpolation interpolation,
                       Progress& progress = noProgress());

private:
  VolumeDisplayNode* displayForEdit(VolumeNode* volume, const std::string& label);

  Scene* scene_;
  int interactionDepth_ = 0;
};

} // namespace hepatica
