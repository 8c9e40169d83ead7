#include "VolumesLogic.h"

#include <stdexcept>

#include "scene/DisplayNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"

namespace hepatica {

const std::vector<WindowLevelPreset>& VolumesLogic::presets() {
  static const std::vector<WindowLevelPreset> p{
      {"Abdomen", 400, 40}, {"Liver", 150, 90}, {"Bone", 1800, 400}, {"Lung", 1500, -600}};
  return p;
}

const std::vector<std::string>& VolumesLogic::colorMaps() {
  static const std::vector<std::string> maps{"grey", "hot", "rainbow", "viridis"};
  return maps;
}

VolumeInfo VolumesLogic::info(const VolumeNode* volume) {
  VolumeInfo out;
  vtkImageData* image = volume ? volume->imageData() : nullptr;
  if (!image || image->GetNumberOfPoints() == 0) return out;
  image->GetDimensions(out.dimensions);
  const ImageGeometry& g = volume->geometry();
  out.spacing = g.spacing;
  out.origin = g.origin;
  out.direction = g.direction;
  out.scalarType = image->GetScalarTypeAsString();
  out.components = image->GetNumberOfScalarComponents();
  image->GetScalarRange(out.range);
  out.sizeMB = static_cast<double>(image->GetActualMemorySize()) / 1024.0; // KiB -> MiB
  out.valid = true;
  return out;
}

// Saves the state of the display node (creating it if needed) in the open
// step; callers hold an UndoStep so creation and change undo together.
VolumeDisplayNode* VolumesLogic::displayForEdit(VolumeNode* volume, const std::string& label) {
  if (!volume || !volume->scene()) return nullptr;
  UndoStep step(volume->scene(), label);
  if (auto* d = volume->volumeDisplay()) {
    step.save(d);
    return d;
  }
  step.save(volume);
  return VolumeDisplayNode::SafeDownCast(volume->ensureDisplayNode());
}

bool VolumesLogic::setWindowLevel(VolumeNode* volume, double window, double level) {
  auto* d = volume ? volume->volumeDisplay() : nullptr;
  if (window <= 0 || (d && d->window() == window && d->level() == level)) return false;
  UndoStep step(volume ? volume->scene() : nullptr, "Window/level");
  if (!(d = displayForEdit(volume, "Window/level"))) return false;
  d->setWindowLevel(window, level);
  return true;
}

bool VolumesLogic::applyPreset(VolumeNode* volume, const std::string& presetName) {
  for (const auto& p : presets())
    if (p.name == presetName) return setWindowLevel(volume, p.window, p.level);
  return false;
}

bool VolumesLogic::setColorMap(VolumeNode* volume, const std::string& name) {
  auto* d = volume ? volume->volumeDisplay() : nullptr;
  if (d && d->colorMap() == name) return false;
  UndoStep step(volume ? volume->scene() : nullptr, "Colour map");
  if (!(d = displayForEdit(volume, "Colour map"))) return false;
  d->setColorMap(name);
  return true;
}

bool VolumesLogic::setInterpolate(VolumeNode* volume, bool on) {
  auto* d = volume ? volume->volumeDisplay() : nullptr;
  if (d && d->interpolate() == on) return false;
  UndoStep step(volume ? volume->scene() : nullptr, on ? "Interpolate" : "No interpolation");
  if (!(d = displayForEdit(volume, "Interpolation"))) return false;
  d->setInterpolate(on);
  return true;
}

void VolumesLogic::beginInteraction(VolumeNode* volume, const std::string& label) {
  if (!scene_) return;
  ++interactionDepth_;
  scene_->undoStack().beginStep(label);
  if (volume && volume->volumeDisplay()) scene_->undoStack().saveState(volume->volumeDisplay());
}

void VolumesLogic::endInteraction() {
  if (!scene_ || interactionDepth_ == 0) return;
  --interactionDepth_;
  scene_->undoStack().endStep();
}

ResampleRequest VolumesLogic::prepareResample(const VolumeNode* volume, const Vec3& spacing,
                                              Interpolation interpolation) {
  if (!volume || !volume->imageData() || volume->imageData()->GetNumberOfPoints() == 0)
    throw std::invalid_argument("resample: the volume has no image");
  for (double s : spacing)
    if (!(s > 0)) throw std::invalid_argument("resample: spacing must be positive");
  ResampleRequest r;
  r.image = volume->imageData(); // held by reference: nodes replace, never mutate, their image
  // The worker reads the scalar range (background level); computing it here
  // fills VTK's range cache so the worker only reads it and never races the
  // GUI thread writing it.
  r.image->GetScalarRange();
  r.geometry = volume->geometry();
  r.sourceID = volume->id();
  r.name = volume->name() + "_resampled";
  r.spacing = spacing;
  r.interpolation = interpolation;
  return r;
}

ResampledImage VolumesLogic::computeResample(const ResampleRequest& request, Progress& progress) {
  return resampleVolume(request.image, request.geometry, request.spacing, request.interpolation, progress);
}

VolumeNode* VolumesLogic::addResampled(const ResampleRequest& request, const ResampledImage& result) {
  if (!scene_) return nullptr;
  UndoStep step(scene_, "Resample volume");
  auto node = vtkSmartPointer<VolumeNode>::New();
  node->setName(scene_->uniqueName(request.name));
  node->setImageData(result.image, result.geometry);
  scene_->addNode(node);
  auto* display = VolumeDisplayNode::SafeDownCast(node->ensureDisplayNode());
  auto* source = VolumeNode::SafeDownCast(scene_->nodeByID(request.sourceID));
  if (display && source && source->volumeDisplay()) {
    auto* s = source->volumeDisplay();
    display->setWindowLevel(s->window(), s->level());
    display->setColorMap(s->colorMap());
    display->setInterpolate(s->interpolate());
  }
  return node;
}

VolumeNode* VolumesLogic::resample(VolumeNode* volume, const Vec3& spacing, Interpolation interpolation,
                                   Progress& progress) {
  ResampleRequest request = prepareResample(volume, spacing, interpolation);
  ResampledImage result = computeResample(request, progress);
  return addResampled(request, result);
}

} // namespace hepatica
