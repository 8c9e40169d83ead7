#include "ResectionProjectionLogic.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "plot/FigureFile.h"
#include "plot/PngWriter.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "util/TextList.h"

namespace hepatica {

namespace {

TriMesh meshOf(const ModelNode* model, const std::string& role) {
  if (!model) throw std::invalid_argument("no " + role + " liver selected");
  if (!model->polyData() || model->polyData()->GetNumberOfPolys() == 0)
    throw std::invalid_argument(role + " liver '" + model->name() + "' has no surface triangles");
  TriMesh m = fromPolyData(model->polyData());
  try {
    requireGenusZero(m, role + " liver '" + model->name() + "'");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " - prepare it in the Surface module (repair + remesh) first");
  }
  return m;
}

LabeledPoints landmarksOf(const MarkupsNode* node, const ModelNode* liver, const std::string& role) {
  const std::string what = role + " liver '" + (liver ? liver->name() : std::string("?")) + "'";
  if (!node) throw std::invalid_argument(what + " has no landmarks selected: place them in the Landmarks module first");
  LabeledPoints p = labeledPoints({node});
  if (p.labels.empty())
    throw std::invalid_argument(what + ": landmarks '" + node->name() +
                                "' have no placed point: place them in the Landmarks module first");
  return p;
}

std::vector<vtkSmartPointer<MarkupsNode>> curveCopies(Scene* scene, const std::vector<std::string>& ids) {
  std::vector<vtkSmartPointer<MarkupsNode>> out;
  for (const std::string& id : ids) {
    auto* n = MarkupsNode::SafeDownCast(scene->nodeByID(id));
    if (!n) throw std::invalid_argument("curve " + id + " is not in the scene");
    auto copy = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
    copy->copyFrom(*n);
    out.push_back(copy);
  }
  return out;
}

/// Counts that differ make "all" impossible; say so before matching labels does less clearly.
void checkCounts(const LabeledPoints& a, const std::string& aName, const LabeledPoints& b, const std::string& bName,
                 const std::vector<LandmarkSubset>& subsets) {
  if (a.labels.size() == b.labels.size()) return;
  for (const LandmarkSubset& s : subsets)
    if (s.entries.empty())
      throw std::invalid_argument("landmark counts differ: " + aName + " has " + std::to_string(a.labels.size()) + ", " +
                                  bName + " has " + std::to_string(b.labels.size()) +
                                  " - finish placing them in the Landmarks module, or compare a subset such as 1,2,3,4,10");
}

} // namespace

std::vector<LandmarkSubset> ResectionProjectionLogic::parseSubsets(const std::string& text) {
  std::vector<LandmarkSubset> out;
  for (const std::string& part : splitList(text, ';')) {
    LandmarkSubset s;
    s.name = part;
    if (part != "all") s.entries = splitList(part, ',');
    out.push_back(s);
  }
  if (out.empty()) out.push_back(LandmarkSubset{});
  return out;
}

ResectionProjectionInput ResectionProjectionLogic::gather(const ResectionProjectionParameters& p) const {
  if (!scene_) throw std::invalid_argument("no scene");
  auto model = [&](const std::string& id) { return ModelNode::SafeDownCast(scene_->nodeByID(id)); };
  auto markups = [&](const std::string& id) { return MarkupsNode::SafeDownCast(scene_->nodeByID(id)); };
  const ModelNode *sm = model(p.sourceModelID), *tm = model(p.targetModelID), *rm = model(p.referenceModelID);
  if (sm && sm == tm) throw std::invalid_argument("source and target are the same liver");
  if (!(p.gamma > 0) || !std::isfinite(p.gamma)) throw std::invalid_argument("gamma must be a positive number");
  if (p.targetCurveIDs.empty() && p.targetSegmentsID.empty())
    throw std::invalid_argument("select at least one target curve (a resection curve on the target liver) or the target's segments");
  ResectionProjectionInput in;
  in.parameters = p;
  in.source = meshOf(sm, "source");
  in.target = meshOf(tm, "target");
  in.sourceName = sm->name();
  in.targetName = tm->name();
  ProjectionStudyInput& s = in.study;
  s.subsets = parseSubsets(p.subsets);
  s.sourceLandmarks = landmarksOf(markups(p.sourceLandmarksID), sm, "source");
  s.targetLandmarks = landmarksOf(markups(p.targetLandmarksID), tm, "target");
  s.sourceLandmarksName = "source landmarks '" + markups(p.sourceLandmarksID)->name() + "'";
  s.targetLandmarksName = "target landmarks '" + markups(p.targetLandmarksID)->name() + "'";
  checkCounts(s.sourceLandmarks, s.sourceLandmarksName, s.targetLandmarks, s.targetLandmarksName, s.subsets);
  for (const LandmarkSubset& subset : s.subsets) {
    try {
      matchLandmarks(s.sourceLandmarks, s.targetLandmarks, subset.entries);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("subset " + subset.name + ": " + e.what());
    }
  }
  if (!p.referenceModelID.empty()) {
    if (rm == sm || rm == tm) throw std::invalid_argument("the reference liver must differ from the source and the target");
    in.reference = meshOf(rm, "reference");
    in.referenceName = rm->name();
    s.referenceLandmarks = landmarksOf(markups(p.referenceLandmarksID), rm, "reference");
    s.referenceLandmarksName = "reference landmarks '" + markups(p.referenceLandmarksID)->name() + "'";
    checkCounts(s.referenceLandmarks, s.referenceLandmarksName, s.targetLandmarks, s.targetLandmarksName, s.subsets);
  }
  if (p.targetSegmentsID.empty() != p.sourceLabelID.empty())
    throw std::invalid_argument("segment projection needs both the target's segments and the source liver's label");
  if (!p.targetSegmentsID.empty()) {
    auto* segments = SegmentationNode::SafeDownCast(scene_->nodeByID(p.targetSegmentsID));
    auto* label = SegmentationNode::SafeDownCast(scene_->nodeByID(p.sourceLabelID));
    if (!segments || !label) throw std::invalid_argument("the selected segmentations are not in the scene");
    if (segments == label) throw std::invalid_argument("the target's segments and the source liver's label are the same node");
    if (segments->segments().empty())
      throw std::invalid_argument("segmentation '" + segments->name() + "' has no segments: compute them in the Resection module first");
    in.targetSegments = vtkSmartPointer<SegmentationNode>::Take(SegmentationNode::New());
    in.targetSegments->copyFrom(*segments);
    in.sourceLiver = maskFromSegmentation(*label, 0, "source liver label '" + label->name() + "'");
    in.sourceLabelName = label->name();
  }
  s.targetCurves = curveCopies(scene_, p.targetCurveIDs);
  s.sourceCurves = curveCopies(scene_, p.sourceCurveIDs);
  s.alignment.gamma = p.gamma;
  s.alignment.refineByShape = p.refineByShape;
  s.notchAnchoredCurves = splitList(p.notchAnchoredCurves, ',');
  s.anchorSuperiorEnd = p.anchorSuperiorEnd;
  if (s.anchorSuperiorEnd && s.notchAnchoredCurves.empty())
    throw std::invalid_argument("anchoring the superior end needs the curves to anchor on the notch (their names)");
  for (const std::string& name : s.notchAnchoredCurves)
    if (std::none_of(s.targetCurves.begin(), s.targetCurves.end(), [&](const auto& c) { return c->name() == name; }))
      throw std::invalid_argument("notch anchor: no selected target curve is named '" + name + "'");
  return in;
}

ResectionProjectionResult ResectionProjectionLogic::compute(const ResectionProjectionInput& in, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const bool viaReference = in.reference.vertexCount() > 0;
  const int livers = viaReference ? 3 : 2;
  auto share = [&](int k) { return progress.sub(0.5 * k / livers, 0.5 * (k + 1) / livers); };
  Progress ps = share(0), pt = share(1), pr = share(2);
  const MappedLiver source = mapLiver(in.source, ps, "source liver '" + in.sourceName + "'");
  const MappedLiver target = mapLiver(in.target, pt, "target liver '" + in.targetName + "'");
  MappedLiver reference;
  ProjectionStudyInput study = in.study;
  study.source = &source;
  study.target = &target;
  if (viaReference) {
    reference = mapLiver(in.reference, pr, "reference liver '" + in.referenceName + "'");
    study.reference = &reference;
  }
  Progress align = progress.sub(0.5, in.targetSegments ? 0.8 : 0.95);
  ResectionProjectionResult r;
  r.study = runProjectionStudy(study, align);
  for (const SubsetProjection& s : r.study.subsets) {
    for (const NamedDistance& d : s.distances) r.table.push_back({s.subset, d.curve, d.distance});
    if (!s.distances.empty()) r.table.push_back({s.subset, "Average", s.average});
  }
  if (in.targetSegments) {
    Progress segments = progress.sub(0.8, 0.99);
    r.segments = projectSegments(r.study.subsets.front().route, *in.targetSegments, in.sourceLiver, {}, segments);
  }
  r.chart = subsetChart(r.study);
  if (!r.table.empty()) r.chartPng = plot::encodePng(r.chart);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.report(1.0, "projection done");
  return r;
}

ResectionProjectionNodes ResectionProjectionLogic::apply(const ResectionProjectionInput& in,
                                                         const ResectionProjectionResult& r) {
  ResectionProjectionNodes ids;
  UndoStep step(scene_, "Resection projection");
  const std::string route = r.study.throughReference ? "through " + in.referenceName : std::string("direct");
  // Colours of successive subsets (as in the chart: its "mean" bars), no point labels on outputs.
  static const Color colours[] = {{0.0, 0.45, 0.70}, {0.0, 0.62, 0.45}, {0.80, 0.47, 0.65}, {0.84, 0.37, 0.0}};
  for (size_t k = 0; k < r.study.subsets.size(); ++k)
    for (const auto& curve : r.study.subsets[k].projected) {
      const SubsetProjection& s = r.study.subsets[k];
      auto* n = scene_->addNew<MarkupsNode>(curve->name());
      n->setType(curve->type());
      for (const ControlPoint& p : curve->points()) n->addControlPoint(p);
      n->setAttribute("projection.subset", s.subset);
      n->setAttribute("projection.onto", in.sourceName);
      n->setAttribute("projection.route", route);
      if (auto* d = MarkupsDisplayNode::SafeDownCast(n->ensureDisplayNode())) {
        d->setColor(colours[k % 4]);
        d->setLabelsVisible(false);
      }
      ids.curveIDs.push_back(n->id());
    }
  if (r.segments.segments) {
    const SegmentationNode& out = *r.segments.segments;
    auto* seg = scene_->addNew<SegmentationNode>(scene_->uniqueName(out.name()));
    std::vector<vtkSmartPointer<vtkImageData>> layers;
    for (int l = 0; l < out.layerCount(); ++l) {
      layers.push_back(vtkSmartPointer<vtkImageData>::New());
      layers.back()->DeepCopy(out.layer(l));
    }
    seg->setContent(layers, out.segments(), out.geometry());
    const std::string id = seg->id();
    seg->setAttribute("projection.onto", in.sourceName);
    seg->setAttribute("projection.route", route);
    seg->ensureDisplayNode();
    ids.segmentsID = id;
  }
  return ids;
}

ResectionProjectionNodes ResectionProjectionLogic::run(const ResectionProjectionParameters& p,
                                                       ResectionProjectionResult* result, Progress& progress) {
  const ResectionProjectionInput in = gather(p);
  ResectionProjectionResult r = compute(in, progress);
  const ResectionProjectionNodes ids = apply(in, r);
  if (result) *result = std::move(r);
  return ids;
}

void ResectionProjectionLogic::saveChart(const ResectionProjectionResult& r, const std::string& path) {
  if (r.table.empty()) throw std::invalid_argument("no chart: select the source's own curves to compare with");
  plot::writeFigure(r.chart, path);
}

} // namespace hepatica
