#include "SurfaceLogic.h"

#include <cstdint>
#include <sstream>

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "mesh/LabelSurface.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"

namespace hepatica {

namespace {

void requireValidRemeshing(const SurfaceParameters& p) {
  if (p.targetVertices < 0) throw std::invalid_argument("target vertex count must be >= 0 (0 = keep the resolution)");
  if (p.targetVertices > 0 && p.targetVertices < 100) throw std::invalid_argument("target vertex count must be at least 100");
  if (p.targetEdgeLength < 0) throw std::invalid_argument("target edge length must be > 0 mm");
  if (p.smoothingIterations < 0) throw std::invalid_argument("smoothing iterations must be >= 0");
}

/// The segment's mask, or the union of every segment's (a copy either way).
vtkSmartPointer<vtkImageData> maskOf(const SegmentationNode& seg, const std::string& segmentID) {
  if (!seg.hasGrid() || seg.segments().empty())
    throw std::invalid_argument("segmentation '" + seg.name() + "' has no segments");
  if (!segmentID.empty()) {
    if (!seg.segment(segmentID))
      throw std::invalid_argument("segmentation '" + seg.name() + "' has no segment '" + segmentID + "'");
    return seg.segmentMask(segmentID);
  }
  vtkSmartPointer<vtkImageData> mask;
  for (const Segment& s : seg.segments()) {
    auto m = seg.segmentMask(s.id);
    if (!mask) {
      mask = vtkSmartPointer<vtkImageData>::New();
      mask->DeepCopy(m);
      continue;
    }
    auto* out = static_cast<std::uint8_t*>(mask->GetScalarPointer());
    const auto* in = static_cast<const std::uint8_t*>(m->GetScalarPointer());
    for (vtkIdType i = 0; i < mask->GetNumberOfPoints(); ++i) out[i] |= in[i];
  }
  return mask;
}

bool anyInside(vtkImageData* mask) {
  const auto* v = static_cast<const std::uint8_t*>(mask->GetScalarPointer());
  for (vtkIdType i = 0; i < mask->GetNumberOfPoints(); ++i)
    if (v[i]) return true;
  return false;
}

/// What the user can do about a refusal, by its reason.
std::string adviceFor(const std::string& reason, const SurfaceInput& in) {
  if (reason.find("repair it first") != std::string::npos) return "tick 'Repair defects' and run again";
  if (reason.find("genus") != std::string::npos)
    return in.mask ? "close the tunnel in the segment (Segment Editor) and prepare the segment again"
                   : "make the surface from the liver's segmentation instead (Segment Editor, then this module), "
                     "or re-export the mesh without the tunnel";
  if (reason.find("self-intersecting") != std::string::npos)
    return "tick 'Voxel rebuild for large folds', or make the surface from the liver's segmentation";
  return "check the input in the Models module or make the surface from the liver's segmentation";
}

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

} // namespace

SurfaceInput SurfaceLogic::gather(const SurfaceParameters& p) const {
  requireValidRemeshing(p);
  Node* node = scene_->nodeByID(p.inputID);
  if (!node) throw std::invalid_argument("no input selected: pick a model or a segmentation");
  SurfaceInput in;
  in.parameters = p;
  in.transformID = node->referenceID(role::Transform);
  if (auto* model = ModelNode::SafeDownCast(node)) {
    if (!model->polyData() || model->polyData()->GetNumberOfPolys() == 0)
      throw std::invalid_argument("model '" + model->name() + "' has no surface triangles");
    in.name = model->name();
    in.mesh = vtkSmartPointer<vtkPolyData>::New();
    in.mesh->DeepCopy(model->polyData());
    if (model->displayNode()) in.color = model->displayNode()->color();
    return in;
  }
  auto* seg = SegmentationNode::SafeDownCast(node);
  if (!seg) throw std::invalid_argument("'" + node->name() + "' is neither a model nor a segmentation");
  in.mask = maskOf(*seg, p.segmentID);
  if (!anyInside(in.mask)) throw std::invalid_argument("the segment of '" + seg->name() + "' is empty: no surface to make");
  in.geometry = seg->geometry();
  const Segment* s = p.segmentID.empty() ? nullptr : seg->segment(p.segmentID);
  in.name = s ? seg->name() + " " + s->name : seg->name();
  if (s) in.color = s->color;
  return in;
}

SurfaceResult SurfaceLogic::compute(const SurfaceInput& in, Progress& progress) {
  SurfaceResult r;
  vtkSmartPointer<vtkPolyData> mesh = in.mesh;
  double start = 0;
  if (in.mask) {
    Progress sub = progress.sub(0.0, 0.3);
    mesh = surfaceFromMask(in.mask, in.geometry, {}, sub);
    r.fromLabel = true;
    r.labelSurfaceVertices = int(mesh->GetNumberOfPoints());
    start = 0.3;
  }
  const SurfaceParameters& p = in.parameters;
  MeshRepairOptions repair;
  repair.volumetricFallback = p.volumetric;
  repair.cutHandles = p.cutHandles;
  repair.maxHandleLoopLength = p.maxHandleLoop;
  const SurfacePreparationOptions o =
      surfacePreparationOptions(p.repair, repair, p.smoothingIterations, p.targetVertices, p.targetEdgeLength);
  Progress sub = progress.sub(start, 1.0);
  try {
    r.preparation = prepareSurface(mesh, o, sub);
  } catch (const MeshRepairRefused& e) {
    throw MeshRepairRefused(in.name + ": " + e.what() + " - " + adviceFor(e.what(), in), e.report);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(in.name + ": " + e.what() + " - " + adviceFor(e.what(), in));
  }
  return r;
}

std::string SurfaceLogic::apply(const SurfaceInput& in, const SurfaceResult& r) {
  UndoStep step(scene_, "Prepare surface");
  auto* model = scene_->addNew<ModelNode>(scene_->uniqueName(in.name + " prepared"));
  model->setPolyData(r.preparation.mesh);
  model->setAttribute("surface.preparedFrom", in.name);
  if (!in.transformID.empty()) model->setReference(role::Transform, in.transformID);
  model->ensureDisplayNode()->setColor(in.color);
  if (in.parameters.hideInput)
    if (auto* input = DisplayableNode::SafeDownCast(scene_->nodeByID(in.parameters.inputID)))
      if (DisplayNode* d = input->displayNode()) {
        step.save(d);
        d->setVisible(false);
      }
  return model->id();
}

std::string SurfaceLogic::run(const SurfaceParameters& p, SurfaceResult* result, Progress& progress) {
  const SurfaceInput in = gather(p);
  const SurfaceResult r = compute(in, progress);
  if (result) *result = r;
  return apply(in, r);
}

std::vector<std::string> SurfaceLogic::check(const SurfaceParameters& p) const {
  SurfaceInput in = gather(p);
  if (in.mask) return {}; // a label surface is closed and outward by construction
  return findSurfaceDefects(in.mesh, true).list();
}

std::vector<std::pair<std::string, std::string>> SurfaceLogic::reportRows(const SurfaceResult& r) {
  const SurfacePreparationResult& s = r.preparation;
  std::vector<std::pair<std::string, std::string>> rows;
  if (r.fromLabel) rows.push_back({"surface from the segment", std::to_string(r.labelSurfaceVertices) + " vertices"});
  if (s.repaired) {
    const auto fixes = s.repair.fixes();
    if (fixes.empty()) rows.push_back({"repair", "nothing to repair"});
    for (const auto& f : fixes) rows.push_back({"repair", f});
    for (const auto& n : s.repair.notes) rows.push_back({"note", n});
  } else {
    rows.push_back({"repair", "off (the input had no defects)"});
  }
  if (s.smoothed) rows.push_back({"smoothing", std::to_string(s.smoothing.iterations) + " iterations, volume kept"});
  if (s.remeshed)
    rows.push_back({"remeshing", std::to_string(s.remesh.vertices) + " vertices, edge " + fmt(s.remesh.edgeLength, 3) +
                                     " mm, " + std::to_string(s.remesh.attempts) + " attempt(s)" +
                                     (s.remesh.withinTolerance ? "" : " (outside ±5 % of the target)")});
  rows.push_back({"vertices / faces", std::to_string(s.topology.vertices) + " / " + std::to_string(s.topology.faces)});
  rows.push_back({"genus, Euler characteristic", std::to_string(s.topology.genus()) + ", " +
                                                      std::to_string(s.topology.eulerCharacteristic)});
  rows.push_back({"closed", s.topology.closed() ? "yes" : "no"});
  rows.push_back({"volume, mL", fmt(s.volume / 1000.0)});
  rows.push_back({"area, cm²", fmt(s.area / 100.0)});
  rows.push_back({"seconds", fmt(s.seconds, 3)});
  return rows;
}

} // namespace hepatica
