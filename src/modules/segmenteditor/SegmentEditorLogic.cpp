#include "SegmentEditorLogic.h"

#include <algorithm>
#include <stdexcept>

#include <vtkImageData.h>

#include "scene/DisplayNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"

namespace hepatica {

void SegmentEditorLogic::setTarget(SegmentationNode* node, const std::string& segmentId) {
  if (stroking_) endStroke();
  nodeID_ = node ? node->id() : std::string();
  segmentId_ = node ? segmentId : std::string();
}

SegmentationNode* SegmentEditorLogic::segmentation() const {
  if (!scene_ || nodeID_.empty()) return nullptr;
  auto* node = SegmentationNode::SafeDownCast(scene_->nodeByID(nodeID_));
  return node && node->segment(segmentId_) && node->hasGrid() ? node : nullptr;
}

SegmentationNode* SegmentEditorLogic::createSegmentation(VolumeNode* volume, const std::string& segmentName) {
  if (!scene_ || !volume || !volume->imageData()) return nullptr;
  UndoStep step(scene_, "New segmentation");
  auto node = vtkSmartPointer<SegmentationNode>::New();
  node->setName(scene_->uniqueName(volume->name() + " segmentation"));
  int dims[3];
  volume->imageData()->GetDimensions(dims);
  node->setGrid(dims, volume->geometry());
  node->setReference(role::SegmentationOf, volume->id());
  scene_->addNode(node);
  node->ensureDisplayNode();
  const std::string id = node->addSegment(segmentName, segmentPaletteColor(0));
  setTarget(node, id);
  return node;
}

std::string SegmentEditorLogic::addSegment(const std::string& name) {
  auto* node = scene_ ? SegmentationNode::SafeDownCast(scene_->nodeByID(nodeID_)) : nullptr;
  if (!node || !node->hasGrid()) return {};
  UndoStep step(scene_, "Add segment");
  step.save(node);
  const std::string id = node->addSegment(name, segmentPaletteColor(int(node->segments().size())));
  setTarget(node, id);
  return id;
}

void SegmentEditorLogic::setBrushDiameterMM(double mm) { diameter_ = std::clamp(mm, 0.1, 500.0); }

EditResult SegmentEditorLogic::dab(const Vec3& from, const Vec3& to) {
  return paintBrush(*segmentation(), segmentId_, from, to, diameter_ / 2, shape_, normal_, action_,
                    recorder_.get());
}

void SegmentEditorLogic::beginStroke(EditAction action, const Vec3& lps, const Vec3& normal) {
  if (stroking_) endStroke();
  SegmentationNode* node = segmentation();
  if (!node) return;
  stroking_ = true;
  stepOpen_ = false;
  strokeChanged_ = 0;
  action_ = action;
  normal_ = normal;
  last_ = lps;
  recorder_ = std::make_unique<VoxelChangeRecorder>(*node);
  continueStroke(lps);
}

void SegmentEditorLogic::continueStroke(const Vec3& lps) {
  SegmentationNode* node = segmentation();
  if (!stroking_ || !node || &recorder_->node() != node) return;
  const size_t changed = dab(last_, lps).changed;
  last_ = lps;
  if (changed && !stepOpen_) {
    // Open while the stroke lasts, so that undo waits for its end.
    scene_->undoStack().beginStep(action_ == EditAction::Paint ? "Paint" : "Erase");
    stepOpen_ = true;
  }
  strokeChanged_ += changed;
}

size_t SegmentEditorLogic::endStroke() {
  if (stepOpen_) {
    scene_->undoStack().saveChange(&recorder_->node(), recorder_->finish());
    scene_->undoStack().endStep();
  }
  recorder_.reset();
  stroking_ = stepOpen_ = false;
  return strokeChanged_;
}

template <class Edit> size_t SegmentEditorLogic::recordedEdit(const std::string& label, Edit edit) {
  SegmentationNode* node = segmentation();
  if (!node) return 0;
  VoxelChangeRecorder recorder(*node);
  const size_t changed = edit(*node, &recorder).changed;
  if (changed) scene_->undoStack().saveChange(node, recorder.finish(), label);
  return changed;
}

size_t SegmentEditorLogic::cut(const std::vector<Vec3>& polygon, const Vec3& normal, PolygonRegion region,
                               PolygonExtent extent, EditAction action) {
  return recordedEdit(action == EditAction::Paint ? "Scissors fill" : "Scissors erase",
                      [&](SegmentationNode& node, VoxelChangeRecorder* recorder) {
                        return editPolygon(node, segmentId_, polygon, normal, region, extent, action, recorder);
                      });
}

size_t SegmentEditorLogic::removeIslandAt(const Vec3& lps) {
  SegmentationNode* node = segmentation();
  std::array<int, 3> ijk{};
  if (!node || !voxelAt(*node, lps, ijk)) return 0;
  return recordedEdit("Remove island", [&](SegmentationNode& n, VoxelChangeRecorder* recorder) {
    return removeIsland(n, segmentId_, ijk, recorder);
  });
}

size_t SegmentEditorLogic::keepLargestIsland() {
  return recordedEdit("Keep largest island", [&](SegmentationNode& node, VoxelChangeRecorder* recorder) {
    return hepatica::keepLargestIsland(node, segmentId_, recorder);
  });
}

PostProcessingParameters SegmentEditorLogic::defaultConstraints() {
  PostProcessingParameters p = LiverSegmentationParameters::best().postProcessing;
  p.bottleneck = false;
  return p;
}

SegmentEditorLogic::ConstraintJob SegmentEditorLogic::prepareConstraints(const VolumeNode* ct,
                                                                         const PostProcessingParameters& params) const {
  SegmentationNode* node = segmentation();
  if (!node) throw std::invalid_argument("choose a segmentation and a segment to re-apply the constraints to");
  ConstraintJob job;
  job.nodeID = node->id();
  job.segmentId = segmentId_;
  job.params = params;
  // Straight from the layer: this runs on the GUI thread, and going through
  // segmentMask + maskFromImage (a float copy) took 2.8 s on 512x512x120.
  const Segment* segment = node->segment(segmentId_);
  vtkImageData* layer = node->layer(segment->layer);
  int d[3];
  node->dimensions(d);
  job.mask = Mask(d[0], d[1], d[2], node->geometry().spacing, 0);
  const auto* v = static_cast<const unsigned char*>(layer->GetScalarPointer());
  for (size_t i = 0; i < job.mask.size(); ++i) job.mask.data[i] = v[i] == segment->labelValue;
  job.layerTime = layer->GetMTime();
  if (ct && ct->imageData()) {
    int d[3];
    ct->imageData()->GetDimensions(d);
    // The CT only informs the IVC hole rule, and only on the same grid.
    if (d[0] == job.mask.nx && d[1] == job.mask.ny && d[2] == job.mask.nz &&
        ct->geometry().approxEquals(node->geometry(), 1e-3))
      job.ct = volumeFromNode(*ct);
  }
  return job;
}

Mask SegmentEditorLogic::computeConstraints(const ConstraintJob& job, int threads, Progress& progress) {
  Mask mask = job.mask;
  hepatica::reapplyAnatomicalConstraints(mask, job.params, threads, job.ct.size() ? &job.ct : nullptr, progress);
  return mask;
}

size_t SegmentEditorLogic::applyConstraints(const ConstraintJob& job, const Mask& result) {
  auto* node = scene_ ? SegmentationNode::SafeDownCast(scene_->nodeByID(job.nodeID)) : nullptr;
  if (!node || !node->segment(job.segmentId)) throw std::invalid_argument("the segmentation was removed meanwhile");
  if (!result.sameGrid(job.mask)) throw std::invalid_argument("result grid differs from the segmentation's");
  if (node->layer(node->segment(job.segmentId)->layer)->GetMTime() != job.layerTime)
    throw std::invalid_argument("the segment was edited while the constraints ran: run them again");
  const std::string label = "Re-apply anatomical constraints";
  VoxelChangeRecorder recorder(*node);
  if (const auto written = replaceSegmentVoxels(*node, job.segmentId, result, &recorder)) {
    if (written->changed) scene_->undoStack().saveChange(node, recorder.finish(), label);
    return written->changed;
  }
  // The result covers another segment of the same layer (a filled hole
  // holding a vessel segment): setSegmentMask keeps both by moving this one
  // to a free layer, which only a snapshot can undo.
  size_t changed = 0;
  for (size_t i = 0; i < result.size(); ++i) changed += (result.data[i] != 0) != (job.mask.data[i] != 0);
  UndoStep step(scene_, label);
  step.save(node);
  node->setSegmentMask(job.segmentId, imageFromMask(result));
  return changed;
}

size_t SegmentEditorLogic::reapplyAnatomicalConstraints(const VolumeNode* ct, const PostProcessingParameters& params) {
  const ConstraintJob job = prepareConstraints(ct, params);
  return applyConstraints(job, computeConstraints(job));
}

} // namespace hepatica
