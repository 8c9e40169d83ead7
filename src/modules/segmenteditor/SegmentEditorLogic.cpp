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

EditResult SegmentEditorLogic::dab(const Vec3& from, const Vec3& to, bool dryRun) {
  return paintBrush(*segmentation(), segmentId_, from, to, diameter_ / 2, shape_, normal_, action_, dryRun);
}

void SegmentEditorLogic::beginStroke(EditAction action, const Vec3& lps, const Vec3& normal) {
  if (stroking_) endStroke();
  if (!segmentation()) return;
  stroking_ = true;
  stepOpen_ = false;
  strokeChanged_ = 0;
  action_ = action;
  normal_ = normal;
  last_ = lps;
  continueStroke(lps);
}

void SegmentEditorLogic::continueStroke(const Vec3& lps) {
  SegmentationNode* node = segmentation();
  if (!stroking_ || !node) return;
  if (!stepOpen_) {
    // The step opens with the first dab that changes something.
    if (dab(last_, lps, true).changed == 0) {
      last_ = lps;
      return;
    }
    scene_->undoStack().beginStep(action_ == EditAction::Paint ? "Paint" : "Erase");
    if (spare_ && spareKey_ == stateKey(*node) && spare_->id() == node->id())
      scene_->undoStack().saveState(node, spare_);
    else
      scene_->undoStack().saveState(node);
    spare_ = nullptr;
    stepOpen_ = true;
  }
  strokeChanged_ += dab(last_, lps, false).changed;
  last_ = lps;
}

std::string SegmentEditorLogic::stateKey(const SegmentationNode& node) {
  std::string key = node.id() + ':' + std::to_string(const_cast<SegmentationNode&>(node).GetMTime());
  for (int i = 0; i < node.layerCount(); ++i) key += ':' + std::to_string(node.layer(i)->GetMTime());
  return key;
}

void SegmentEditorLogic::prepareSnapshot() {
  SegmentationNode* node = segmentation();
  if (!node || stroking_ || snapshotReady()) return;
  spare_ = node->clone();
  spareKey_ = stateKey(*node);
}

bool SegmentEditorLogic::snapshotReady() const {
  SegmentationNode* node = segmentation();
  return node && spare_ && spareKey_ == stateKey(*node);
}

size_t SegmentEditorLogic::endStroke() {
  if (stepOpen_) scene_->undoStack().endStep();
  stroking_ = stepOpen_ = false;
  return strokeChanged_;
}

size_t SegmentEditorLogic::cut(const std::vector<Vec3>& polygon, const Vec3& normal, PolygonRegion region,
                               PolygonExtent extent, EditAction action) {
  SegmentationNode* node = segmentation();
  if (!node || editPolygon(*node, segmentId_, polygon, normal, region, extent, action, true).changed == 0) return 0;
  UndoStep step(scene_, action == EditAction::Paint ? "Scissors fill" : "Scissors erase");
  step.save(node);
  return editPolygon(*node, segmentId_, polygon, normal, region, extent, action).changed;
}

size_t SegmentEditorLogic::removeIslandAt(const Vec3& lps) {
  SegmentationNode* node = segmentation();
  std::array<int, 3> ijk{};
  if (!node || !voxelAt(*node, lps, ijk)) return 0;
  const Segment* s = node->segment(segmentId_);
  if (*static_cast<unsigned char*>(node->layer(s->layer)->GetScalarPointer(ijk[0], ijk[1], ijk[2])) != s->labelValue)
    return 0;
  UndoStep step(scene_, "Remove island");
  step.save(node);
  return removeIsland(*node, segmentId_, ijk).changed;
}

size_t SegmentEditorLogic::keepLargestIsland() {
  SegmentationNode* node = segmentation();
  if (!node || countIslands(*node, segmentId_) < 2) return 0;
  UndoStep step(scene_, "Keep largest island");
  step.save(node);
  return hepatica::keepLargestIsland(*node, segmentId_).changed;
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
  job.mask = maskFromImage(node->segmentMask(segmentId_), node->geometry().spacing);
  job.layerTime = node->layer(node->segment(segmentId_)->layer)->GetMTime();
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

Mask SegmentEditorLogic::computeConstraints(const ConstraintJob& job, int threads) {
  Mask mask = job.mask;
  hepatica::reapplyAnatomicalConstraints(mask, job.params, threads, job.ct.size() ? &job.ct : nullptr);
  return mask;
}

size_t SegmentEditorLogic::applyConstraints(const ConstraintJob& job, const Mask& result) {
  auto* node = scene_ ? SegmentationNode::SafeDownCast(scene_->nodeByID(job.nodeID)) : nullptr;
  if (!node || !node->segment(job.segmentId)) throw std::invalid_argument("the segmentation was removed meanwhile");
  if (!result.sameGrid(job.mask)) throw std::invalid_argument("result grid differs from the segmentation's");
  if (node->layer(node->segment(job.segmentId)->layer)->GetMTime() != job.layerTime)
    throw std::invalid_argument("the segment was edited while the constraints ran: run them again");
  size_t changed = 0;
  for (size_t i = 0; i < result.size(); ++i) changed += (result.data[i] != 0) != (job.mask.data[i] != 0);
  if (changed == 0) return 0;
  UndoStep step(scene_, "Re-apply anatomical constraints");
  step.save(node);
  node->setSegmentMask(job.segmentId, imageFromMask(result));
  return changed;
}

size_t SegmentEditorLogic::reapplyAnatomicalConstraints(const VolumeNode* ct, const PostProcessingParameters& params) {
  const ConstraintJob job = prepareConstraints(ct, params);
  return applyConstraints(job, computeConstraints(job));
}

} // namespace hepatica
