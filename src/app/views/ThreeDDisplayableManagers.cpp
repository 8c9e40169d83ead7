#include "views/ThreeDDisplayableManagers.h"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkGlyph3DMapper.h>
#include <vtkImageData.h>
#include <vtkLabeledDataMapper.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkMatrixToLinearTransform.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkStringArray.h>
#include <vtkTextProperty.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "views/ViewUtils.h"

namespace hepatica {

namespace {
constexpr const char* kView = "3d";

// Windowed-sinc smoothing that passes an empty surface through silently
// (a new, still empty segment is normal, not an error).
class EmptySafeSmoother : public vtkWindowedSincPolyDataFilter {
public:
  static EmptySafeSmoother* New();
  vtkTypeMacro(EmptySafeSmoother, vtkWindowedSincPolyDataFilter);

protected:
  int RequestData(vtkInformation* request, vtkInformationVector** in, vtkInformationVector* out) override {
    vtkPolyData* input = vtkPolyData::GetData(in[0]);
    if (!input || input->GetNumberOfPoints() == 0) {
      vtkPolyData::GetData(out)->Initialize();
      return 1;
    }
    return Superclass::RequestData(request, in, out);
  }
};
vtkStandardNewMacro(EmptySafeSmoother);
} // namespace

// --- models -------------------------------------------------------------------

ModelDisplayableManager::~ModelDisplayableManager() {
  for (auto& [n, a] : actors_) renderer_->RemoveViewProp(a);
}

bool ModelDisplayableManager::handles(Node* node) const { return ModelNode::SafeDownCast(node); }

void ModelDisplayableManager::addNode(Node* node) {
  auto actor = vtkSmartPointer<vtkActor>::New();
  vtkNew<vtkPolyDataMapper> mapper;
  actor->SetMapper(mapper);
  vtkNew<vtkMatrix4x4> m;
  actor->SetUserMatrix(m);
  actors_[node] = actor;
  renderer_->AddViewProp(actor);
  updateNode(node);
}

void ModelDisplayableManager::removeNode(Node* node) {
  auto it = actors_.find(node);
  if (it == actors_.end()) return;
  renderer_->RemoveViewProp(it->second);
  actors_.erase(it);
}

namespace {
// Colours a mapper by the named point or cell array, or switches colouring off.
void applyScalars(vtkPolyDataMapper* mapper, vtkPolyData* mesh, const ModelDisplayNode* d) {
  const std::string& name = d->activeScalars();
  vtkDataArray* array = nullptr;
  bool pointData = true;
  if (!name.empty() && mesh) {
    array = mesh->GetPointData()->GetArray(name.c_str());
    if (!array) array = mesh->GetCellData()->GetArray(name.c_str()), pointData = false;
  }
  if (!array) {
    mapper->ScalarVisibilityOff();
    return;
  }
  auto r = d->scalarRange();
  if (r[0] > r[1]) array->GetRange(r.data(), 0);
  mapper->ScalarVisibilityOn();
  if (pointData) mapper->SetScalarModeToUsePointFieldData();
  else mapper->SetScalarModeToUseCellFieldData();
  mapper->SelectColorArray(name.c_str());
  mapper->SetLookupTable(makeColorMap(d->colorMap(), r[0], r[1]));
  mapper->UseLookupTableScalarRangeOff();
  mapper->SetScalarRange(r[0], r[1]);
}
} // namespace

void ModelDisplayableManager::updateNode(Node* node) {
  auto* model = ModelNode::SafeDownCast(node);
  vtkActor* actor = actors_.at(node);
  auto* d = model->modelDisplay();
  vtkPolyData* mesh = model->polyData();
  const bool visible = d && d->visibleIn(kView) && mesh && mesh->GetNumberOfPoints() > 0;
  actor->SetVisibility(visible);
  actor->SetPickable(visible);
  if (!visible) return;
  auto* mapper = vtkPolyDataMapper::SafeDownCast(actor->GetMapper());
  if (mapper->GetInput() != mesh) mapper->SetInputData(mesh);
  nodeToWorld(model, actor->GetUserMatrix());
  actor->GetUserMatrix()->Modified();
  const auto& c = d->color();
  vtkProperty* p = actor->GetProperty();
  p->SetColor(c[0], c[1], c[2]);
  p->SetOpacity(d->opacity());
  p->SetEdgeVisibility(d->edgesVisible());
  p->SetEdgeColor(0.2, 0.2, 0.2);
  applyScalars(mapper, mesh, d);
}

// --- segmentations --------------------------------------------------------------

struct SegmentationSurfaceDisplayableManager::Surface {
  vtkNew<vtkDiscreteFlyingEdges3D> contour;
  vtkNew<vtkTransformPolyDataFilter> toWorld;
  vtkNew<vtkMatrixToLinearTransform> transform;
  vtkNew<vtkMatrix4x4> matrix;
  vtkNew<EmptySafeSmoother> smooth;
  vtkNew<vtkPolyDataNormals> normals;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkLookupTable> lut;
  vtkNew<vtkActor> actor;
  std::vector<int> labels;

  Surface() {
    contour->ComputeScalarsOn();
    contour->ComputeNormalsOff();
    contour->ComputeGradientsOff();
    transform->SetInput(matrix);
    toWorld->SetTransform(transform);
    toWorld->SetInputConnection(contour->GetOutputPort());
    // Smoothing in mm (after the IJK->LPS transform) treats anisotropic
    // voxels correctly.
    smooth->SetInputConnection(toWorld->GetOutputPort());
    smooth->SetNumberOfIterations(15);
    smooth->SetPassBand(0.1);
    smooth->NormalizeCoordinatesOn();
    smooth->BoundarySmoothingOff();
    smooth->NonManifoldSmoothingOn();
    normals->SetInputConnection(smooth->GetOutputPort());
    normals->SplittingOff();
    normals->ConsistencyOn();
    mapper->SetInputConnection(normals->GetOutputPort());
    lut->SetNumberOfTableValues(256);
    lut->SetTableRange(0, 255);
    mapper->SetLookupTable(lut);
    mapper->SetColorModeToMapScalars(); // label scalars are uchar: not colours
    mapper->UseLookupTableScalarRangeOn();
    mapper->SetScalarModeToUsePointData();
    mapper->InterpolateScalarsBeforeMappingOff();
    actor->SetMapper(mapper);
  }
};

SegmentationSurfaceDisplayableManager::SegmentationSurfaceDisplayableManager(vtkRenderer* renderer) : renderer_(renderer) {}

SegmentationSurfaceDisplayableManager::~SegmentationSurfaceDisplayableManager() {
  for (auto& [n, list] : surfaces_)
    for (auto& s : list) renderer_->RemoveViewProp(s->actor);
}

bool SegmentationSurfaceDisplayableManager::handles(Node* node) const {
  return SegmentationNode::SafeDownCast(node);
}

void SegmentationSurfaceDisplayableManager::addNode(Node* node) {
  surfaces_[node];
  updateNode(node);
}

void SegmentationSurfaceDisplayableManager::removeNode(Node* node) {
  auto it = surfaces_.find(node);
  if (it == surfaces_.end()) return;
  for (auto& s : it->second) renderer_->RemoveViewProp(s->actor);
  surfaces_.erase(it);
}

void SegmentationSurfaceDisplayableManager::updateNode(Node* node) {
  auto* seg = SegmentationNode::SafeDownCast(node);
  auto& list = surfaces_[node];
  auto* d = SegmentationDisplayNode::SafeDownCast(seg->displayNode());
  const bool visible = d && d->visibleIn(kView) && d->visible3D() && seg->hasGrid();
  const int count = visible ? seg->layerCount() : 0;
  while (static_cast<int>(list.size()) > count) {
    renderer_->RemoveViewProp(list.back()->actor);
    list.pop_back();
  }
  while (static_cast<int>(list.size()) < count) {
    list.push_back(std::make_unique<Surface>());
    renderer_->AddViewProp(list.back()->actor);
  }
  auto toWorld = ijkToWorld(seg, seg->geometry());
  for (int i = 0; i < count; ++i) {
    Surface& s = *list[i];
    if (s.contour->GetInput() != seg->layer(i)) s.contour->SetInputData(seg->layer(i));
    std::vector<int> labels;
    for (int v = 0; v < 256; ++v) s.lut->SetTableValue(v, 0.5, 0.5, 0.5, 1);
    for (const Segment& sg : seg->segments()) {
      if (sg.layer != i || sg.labelValue <= 0 || sg.labelValue > 255) continue;
      labels.push_back(sg.labelValue);
      s.lut->SetTableValue(sg.labelValue, sg.color[0], sg.color[1], sg.color[2], 1);
    }
    s.lut->Modified();
    // Touch the contour values only when the labels changed, so a colour
    // edit does not re-extract the surfaces.
    if (labels != s.labels) {
      s.labels = labels;
      s.contour->SetNumberOfContours(static_cast<int>(labels.size()));
      for (size_t k = 0; k < labels.size(); ++k) s.contour->SetValue(static_cast<int>(k), labels[k]);
    }
    bool same = true;
    for (int k = 0; k < 16; ++k) same &= s.matrix->GetData()[k] == toWorld->GetData()[k];
    if (!same) s.matrix->DeepCopy(toWorld);
    s.actor->SetVisibility(!labels.empty());
    s.actor->GetProperty()->SetOpacity(d->opacity());
  }
}

// --- markups ------------------------------------------------------------------

struct MarkupsDisplayableManager::Entry {
  vtkNew<vtkPolyData> points;
  vtkNew<vtkSphereSource> sphere;
  vtkNew<vtkGlyph3DMapper> glyphs;
  vtkNew<vtkActor> glyphActor;
  vtkNew<vtkLabeledDataMapper> labelMapper;
  vtkNew<vtkActor2D> labelActor;
  vtkNew<vtkPolyData> curve;
  vtkNew<vtkTubeFilter> tube;
  vtkNew<vtkPolyDataMapper> curveMapper;
  vtkNew<vtkActor> curveActor;

  Entry() {
    sphere->SetThetaResolution(16);
    sphere->SetPhiResolution(12);
    glyphs->SetSourceConnection(sphere->GetOutputPort());
    glyphs->SetInputData(points);
    glyphs->ScalingOff();
    glyphs->SetScalarModeToUsePointData();
    glyphActor->SetMapper(glyphs);
    glyphActor->PickableOff();
    labelMapper->SetInputData(points);
    labelMapper->SetLabelModeToLabelFieldData();
    labelMapper->SetFieldDataName("labels");
    labelMapper->GetLabelTextProperty()->SetFontSize(14);
    labelMapper->GetLabelTextProperty()->ShadowOn();
    labelMapper->GetLabelTextProperty()->BoldOff();
    labelMapper->GetLabelTextProperty()->ItalicOff();
    labelActor->SetMapper(labelMapper);
    labelActor->PickableOff();
    tube->SetInputData(curve);
    tube->SetNumberOfSides(8);
    tube->CappingOn();
    curveMapper->SetInputConnection(tube->GetOutputPort());
    curveMapper->ScalarVisibilityOff();
    curveActor->SetMapper(curveMapper);
    curveActor->PickableOff();
  }
};

MarkupsDisplayableManager::MarkupsDisplayableManager(vtkRenderer* renderer) : renderer_(renderer) {}

MarkupsDisplayableManager::~MarkupsDisplayableManager() {
  for (auto& [n, e] : entries_) {
    renderer_->RemoveViewProp(e->glyphActor);
    renderer_->RemoveViewProp(e->labelActor);
    renderer_->RemoveViewProp(e->curveActor);
  }
}

bool MarkupsDisplayableManager::handles(Node* node) const { return MarkupsNode::SafeDownCast(node); }

void MarkupsDisplayableManager::addNode(Node* node) {
  auto e = std::make_unique<Entry>();
  renderer_->AddViewProp(e->glyphActor);
  renderer_->AddViewProp(e->labelActor);
  renderer_->AddViewProp(e->curveActor);
  entries_[node] = std::move(e);
  updateNode(node);
}

void MarkupsDisplayableManager::removeNode(Node* node) {
  auto it = entries_.find(node);
  if (it == entries_.end()) return;
  renderer_->RemoveViewProp(it->second->glyphActor);
  renderer_->RemoveViewProp(it->second->labelActor);
  renderer_->RemoveViewProp(it->second->curveActor);
  entries_.erase(it);
}

void MarkupsDisplayableManager::updateNode(Node* node) {
  auto* m = MarkupsNode::SafeDownCast(node);
  Entry& e = *entries_.at(node);
  auto* d = MarkupsDisplayNode::SafeDownCast(m->displayNode());
  const bool visible = d && d->visibleIn(kView);
  vtkNew<vtkPoints> pts;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  colors->SetName("colors");
  vtkNew<vtkStringArray> labels;
  labels->SetName("labels");
  vtkNew<vtkPoints> curvePts;
  for (const ControlPoint& p : m->points()) {
    if (p.status == PositionStatus::Undefined) continue;
    curvePts->InsertNextPoint(p.position.data());
    if (!p.visible || !d) continue;
    pts->InsertNextPoint(p.position.data());
    const Color& c = p.selected ? d->selectedColor() : d->color();
    colors->InsertNextTuple3(c[0] * 255, c[1] * 255, c[2] * 255);
    labels->InsertNextValue(p.label);
  }
  e.points->SetPoints(pts);
  e.points->GetPointData()->SetScalars(colors);
  e.points->GetPointData()->AddArray(labels);
  e.points->Modified();
  const double size = d ? d->glyphSize() : 4.0;
  e.sphere->SetRadius(size / 2);
  e.glyphActor->SetVisibility(visible && pts->GetNumberOfPoints() > 0);
  e.labelActor->SetVisibility(visible && d->labelsVisible() && pts->GetNumberOfPoints() > 0);
  if (d) e.labelMapper->GetLabelTextProperty()->SetColor(d->color()[0], d->color()[1], d->color()[2]);

  const bool closed = m->type() == MarkupsNode::Type::ClosedCurve;
  const bool isCurve = closed || m->type() == MarkupsNode::Type::OpenCurve;
  const vtkIdType n = curvePts->GetNumberOfPoints();
  vtkNew<vtkCellArray> line;
  if (isCurve && n >= 2) {
    line->InsertNextCell(static_cast<int>(n + (closed && n > 2 ? 1 : 0)));
    for (vtkIdType i = 0; i < n; ++i) line->InsertCellPoint(i);
    if (closed && n > 2) line->InsertCellPoint(0);
  }
  e.curve->SetPoints(curvePts);
  e.curve->SetLines(line);
  e.curve->Modified();
  e.tube->SetRadius(size / 6);
  e.curveActor->SetVisibility(visible && line->GetNumberOfCells() > 0);
  if (d) e.curveActor->GetProperty()->SetColor(d->color()[0], d->color()[1], d->color()[2]);
}

} // namespace hepatica
