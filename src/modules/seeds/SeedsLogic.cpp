#include "SeedsLogic.h"

#include "io/MarkupsIO.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/Scene.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"

namespace hepatica {

namespace {
// Green, apart from the yellow of other markups and the orange of segmentations.
constexpr Color kSeedColor{0.2, 0.85, 0.3};
} // namespace

bool SeedsLogic::isSeedList(const MarkupsNode* node) {
  if (!node || node->type() != MarkupsNode::Type::PointList) return false;
  return node->attribute(kSeedsAttribute) == "true" || !node->referenceID(role::ReferenceVolume).empty();
}

std::vector<MarkupsNode*> SeedsLogic::seedLists(const VolumeNode* ct) const {
  std::vector<MarkupsNode*> out;
  if (!scene_) return out;
  for (MarkupsNode* m : scene_->nodesOfType<MarkupsNode>())
    if (isSeedList(m) && (!ct || m->referenceID(role::ReferenceVolume) == ct->id())) out.push_back(m);
  return out;
}

void SeedsLogic::mark(MarkupsNode* node, VolumeNode* ct) {
  node->setAttribute(kSeedsAttribute, "true");
  if (ct) node->setReference(role::ReferenceVolume, ct->id());
}

MarkupsNode* SeedsLogic::createSeedList(VolumeNode* ct) {
  if (!scene_) return nullptr;
  UndoStep step(scene_, "New seed list");
  MarkupsNode* node = markups_.createMarkups(MarkupsNode::Type::PointList, scene_->uniqueName("Seeds"));
  ModifyScope batch(node);
  node->setLabelFormat("seed-%d");
  mark(node, ct);
  if (auto* d = MarkupsDisplayNode::SafeDownCast(node->displayNode())) d->setColor(kSeedColor);
  return node;
}

bool SeedsLogic::adopt(MarkupsNode* node, VolumeNode* ct) {
  if (!node || node->type() != MarkupsNode::Type::PointList) return false;
  if (node->attribute(kSeedsAttribute) == "true" && (!ct || node->referenceID(role::ReferenceVolume) == ct->id()))
    return false;
  UndoStep step(scene_, "Use as seeds");
  step.save(node);
  mark(node, ct);
  return true;
}

int SeedsLogic::addSeed(MarkupsNode* seeds, const Vec3& world) {
  return markups_.addPoint(seeds, worldPointToNode(seeds, world));
}

bool SeedsLogic::moveSeed(MarkupsNode* seeds, int index, const Vec3& world) {
  return markups_.movePoint(seeds, index, worldPointToNode(seeds, world));
}

int SeedsLogic::removeSeeds(MarkupsNode* seeds, const std::vector<int>& indices) {
  return markups_.removePoints(seeds, indices);
}

bool SeedsLogic::beginDrag(MarkupsNode* seeds, int index) {
  if (!seeds || seeds->locked() || index < 0 || index >= seeds->pointCount() || seeds->point(index).locked)
    return false;
  dragNode_ = seeds;
  dragIndex_ = index;
  dragStart_ = seeds->point(index).position;
  return true;
}

void SeedsLogic::dragTo(const Vec3& world) {
  if (dragNode_ && dragIndex_ < dragNode_->pointCount())
    dragNode_->setPointPosition(dragIndex_, worldPointToNode(dragNode_, world));
}

bool SeedsLogic::endDrag() {
  MarkupsNode* node = dragNode_;
  dragNode_ = nullptr;
  if (!node || dragIndex_ >= node->pointCount()) return false;
  const Vec3 end = node->point(dragIndex_).position;
  if (end == dragStart_) return false;
  // Back to where the drag started (no step), then one undoable move.
  node->setPointPosition(dragIndex_, dragStart_);
  return markups_.movePoint(node, dragIndex_, end);
}

Vec3 SeedsLogic::positionInVolume(const MarkupsNode& seeds, int index, const VolumeNode& ct) {
  return worldPointToNode(&ct, nodePointToWorld(&seeds, seeds.point(index).position));
}

std::vector<SeedCheck> SeedsLogic::check(const MarkupsNode& seeds, const VolumeNode& ct,
                                         const LiverSegmentationParameters& params) {
  std::vector<SeedCheck> out;
  int index = 0;
  for (int i = 0; i < seeds.pointCount(); ++i)
    if (seeds.point(i).status == PositionStatus::Defined)
      out.push_back(checkSeed(ct, index++, positionInVolume(seeds, i, ct), params));
  return out;
}

std::string SeedsLogic::problems(const MarkupsNode& seeds, const VolumeNode& ct,
                                 const LiverSegmentationParameters& params) {
  std::string text;
  for (const SeedCheck& c : check(seeds, ct, params))
    if (!c.ok()) text += (text.empty() ? "" : "\n") + c.message;
  return text;
}

void SeedsLogic::save(MarkupsNode* seeds, const std::string& path) {
  io::writeMarkups(std::vector<MarkupsNode*>{seeds}, path);
}

std::vector<MarkupsNode*> SeedsLogic::load(const std::string& path, VolumeNode* ct) {
  std::vector<vtkSmartPointer<MarkupsNode>> read = io::readMarkups(path);
  std::vector<MarkupsNode*> out;
  for (const auto& node : read)
    if (node->type() == MarkupsNode::Type::PointList) out.push_back(node);
  if (out.empty()) throw io::IOError(path, "contains no point list to use as seeds");
  UndoStep step(scene_, "Load seeds");
  for (MarkupsNode* node : out) {
    node->setName(scene_->uniqueName(node->name()));
    mark(node, ct);
    scene_->addNode(node);
    auto* d = MarkupsDisplayNode::SafeDownCast(node->ensureDisplayNode());
    if (d && node->hasAttribute(io::kDisplayAttribute)) io::applyStoredDisplay(*node, *d);
    else if (d) d->setColor(kSeedColor);
  }
  return out;
}

} // namespace hepatica
