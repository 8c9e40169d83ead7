#include "ReviewLogic.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkTemplateAliasMacro.h>

#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace hepatica {

namespace {

std::string inQuotes(const std::string& s) { return "\"" + s + "\""; }

// A 0/1 unsigned char copy of a mask given as a std::vector.
vtkSmartPointer<vtkImageData> maskImage(const std::vector<std::uint8_t>& m, const int dims[3]) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(dims[0], dims[1], dims[2]);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  std::copy(m.begin(), m.end(), static_cast<unsigned char*>(img->GetScalarPointer()));
  return img;
}

bool anyNonZero(vtkImageData* img) {
  const auto* p = static_cast<const unsigned char*>(img->GetScalarPointer());
  return std::any_of(p, p + img->GetNumberOfPoints(), [](unsigned char v) { return v != 0; });
}

template <class T> void collect(const T* p, vtkIdType n, std::set<int>& out) {
  for (vtkIdType i = 0; i < n && out.size() <= 256; ++i)
    if (p[i] != T(0)) out.insert(static_cast<int>(p[i]));
}

} // namespace

ReviewLogic::Job ReviewLogic::prepare(const Inputs& in) const {
  auto* seg = scene_ ? SegmentationNode::SafeDownCast(scene_->nodeByID(in.segmentationID)) : nullptr;
  if (!seg || !seg->hasGrid()) throw std::invalid_argument("choose the segmentation to review");
  const Segment* s = seg->segment(in.segmentId);
  if (!s) throw std::invalid_argument("segmentation " + inQuotes(seg->name()) + " has no segment " + inQuotes(in.segmentId));
  Node* refNode = scene_->nodeByID(in.referenceID);
  if (!refNode) throw std::invalid_argument("choose a reference (a segmentation or a label map)");
  if (refNode == seg && in.referenceSegmentId == in.segmentId)
    throw std::invalid_argument("the reference is the segmentation itself");

  Job job;
  job.inputs = in;
  job.segmentation = seg->segmentMask(in.segmentId);
  job.segmentationGeometry = seg->geometry();
  std::string refName;
  int refDims[3];
  if (auto* ref = SegmentationNode::SafeDownCast(refNode)) {
    const Segment* rs = ref->segment(in.referenceSegmentId);
    if (!rs) throw std::invalid_argument("reference " + inQuotes(ref->name()) + " has no segment " + inQuotes(in.referenceSegmentId));
    job.reference = ref->segmentMask(in.referenceSegmentId);
    job.referenceGeometry = ref->geometry();
    ref->dimensions(refDims);
    refName = ref->name() + " / " + rs->name;
  } else if (auto* vol = VolumeNode::SafeDownCast(refNode); vol && vol->imageData()) {
    vol->imageData()->GetDimensions(refDims);
    job.reference = maskImage(labelMask(vol->imageData(), in.referenceLabel), refDims);
    job.referenceGeometry = vol->geometry();
    refName = vol->name() + (in.referenceLabel ? " label " + std::to_string(in.referenceLabel) : std::string());
  } else {
    throw std::invalid_argument(inQuotes(refNode->name()) + " is neither a segmentation nor a label map");
  }
  int segDims[3];
  seg->dimensions(segDims);
  requireSameGrid({segDims[0], segDims[1], segDims[2]}, job.segmentationGeometry, {refDims[0], refDims[1], refDims[2]},
                  job.referenceGeometry);
  if (!anyNonZero(job.segmentation)) throw std::invalid_argument("segment " + inQuotes(s->name) + " is empty");
  if (!anyNonZero(job.reference)) throw std::invalid_argument("reference " + inQuotes(refName) + " is empty");
  job.description = seg->name() + " / " + s->name + " vs " + refName;
  return job;
}

ReviewLogic::Result ReviewLogic::compute(const Job& job, Progress& progress) {
  Result r;
  Progress metrics = progress.sub(0.0, 0.4), distance = progress.sub(0.4, 1.0);
  r.metrics = evaluateMasks(job.segmentation, job.segmentationGeometry, job.reference, job.referenceGeometry,
                            EvaluationOptions{}, metrics);
  r.distance = surfaceDistanceMap(job.segmentation, job.segmentationGeometry, 1, job.reference, job.referenceGeometry,
                                  1, SurfaceDistanceOptions{}, distance);
  r.colourRangeMM = colourRange(r.distance);
  return r;
}

double ReviewLogic::colourRange(const SurfaceDistanceMap& distance) {
  vtkDataArray* d = distance.surface ? distance.surface->GetPointData()->GetArray(kSignedDistanceArray) : nullptr;
  if (!d || d->GetNumberOfTuples() == 0) return 1.0;
  std::vector<double> a(d->GetNumberOfTuples());
  for (vtkIdType i = 0; i < d->GetNumberOfTuples(); ++i) a[i] = std::abs(d->GetTuple1(i));
  auto p95 = a.begin() + static_cast<long>(0.95 * (a.size() - 1));
  std::nth_element(a.begin(), p95, a.end());
  return std::max(1.0, std::ceil(*p95 * 2) / 2);
}

void ReviewLogic::hide(Node* data) {
  auto* d = data ? DisplayableNode::SafeDownCast(data) : nullptr;
  DisplayNode* display = d ? d->displayNode() : nullptr;
  if (!display) return;
  for (const Hidden& h : hidden_)
    if (h.displayID == display->id()) return;
  hidden_.push_back({display->id(), display->visible()});
  display->setVisible(false);
}

void ReviewLogic::show(const Job& job, const Result& result) {
  clear();
  auto* seg = SegmentationNode::SafeDownCast(scene_->nodeByID(job.inputs.segmentationID));
  if (!seg) throw std::invalid_argument("the segmentation was removed meanwhile");
  // Contours: both masks as segments of one helper segmentation (they
  // overlap, so they land on two layers), outlines only.
  auto contours = vtkSmartPointer<SegmentationNode>::New();
  contours->setName(scene_->uniqueName("Review contours"));
  contours->setHideFromEditors(true);
  int dims[3];
  seg->dimensions(dims);
  contours->setGrid(dims, job.segmentationGeometry);
  scene_->addNode(contours);
  auto* cd = SegmentationDisplayNode::SafeDownCast(contours->ensureDisplayNode());
  cd->setFill2D(false);
  cd->setOutline2D(true);
  cd->setVisible3D(false);
  const std::string ref = contours->addSegment("Reference", kReferenceColor);
  const std::string mine = contours->addSegment("Segmentation", kSegmentationColor);
  contours->setSegmentMask(ref, job.reference);
  contours->setSegmentMask(mine, job.segmentation);
  contoursID_ = contours->id();

  // The distance map in place of the segmentation's own surface.
  auto model = vtkSmartPointer<ModelNode>::New();
  model->setName(scene_->uniqueName("Distance map " + seg->name()));
  model->setPolyData(result.distance.surface);
  scene_->addNode(model);
  auto* md = ModelDisplayNode::SafeDownCast(model->ensureDisplayNode());
  md->setColorMap("diverging");
  md->setActiveScalars(kSignedDistanceArray);
  md->setScalarRange(-result.colourRangeMM, result.colourRangeMM);
  md->setScalarBarVisible(true);
  md->setScalarBarTitle("Signed distance (mm)");
  md->setSliceIntersectionVisible(false);
  modelID_ = model->id();

  hide(seg);
  hide(scene_->nodeByID(job.inputs.referenceID));
}

void ReviewLogic::clear() {
  for (const std::string& id : {contoursID_, modelID_})
    if (Node* n = scene_->nodeByID(id)) scene_->removeNodeAndDisplays(n);
  contoursID_.clear();
  modelID_.clear();
  for (const Hidden& h : hidden_)
    if (auto* d = DisplayNode::SafeDownCast(scene_->nodeByID(h.displayID))) d->setVisible(h.visible);
  hidden_.clear();
}

SegmentationNode* ReviewLogic::contours() const {
  return SegmentationNode::SafeDownCast(scene_->nodeByID(contoursID_));
}

ModelNode* ReviewLogic::distanceModel() const { return ModelNode::SafeDownCast(scene_->nodeByID(modelID_)); }

bool ReviewLogic::largestErrorPoint(const Result& result, const ImageGeometry& g, Vec3& lps) {
  if (result.distance.largestErrorVertex >= 0) {
    lps = result.distance.largestErrorPoint;
    return true;
  }
  const auto& v = result.metrics.msdVoxel;
  if (v[0] < 0) return false;
  lps = g.indexToPhysical({double(v[0]), double(v[1]), double(v[2])});
  return true;
}

std::vector<int> ReviewLogic::labelValues(const VolumeNode& volume) {
  vtkImageData* img = volume.imageData();
  if (!img || img->GetNumberOfScalarComponents() != 1) return {};
  const int type = img->GetScalarType();
  if (type == VTK_FLOAT || type == VTK_DOUBLE) return {};
  std::set<int> values;
  switch (type) {
    vtkTemplateAliasMacro(collect(static_cast<const VTK_TT*>(img->GetScalarPointer()), img->GetNumberOfPoints(), values));
    default: return {};
  }
  if (values.size() > 256) return {};
  return {values.begin(), values.end()};
}

} // namespace hepatica
