#include "views/SliceDisplayableManagers.h"

#include <algorithm>
#include <cmath>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkCutter.h>
#include <vtkDiscreteFlyingEdges2D.h>
#include <vtkImageData.h>
#include <vtkImageProperty.h>
#include <vtkImageReslice.h>
#include <vtkImageSlice.h>
#include <vtkImageSliceMapper.h>
#include <vtkLabeledDataMapper.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkMatrixToLinearTransform.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTextProperty.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkUnsignedCharArray.h>

#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "views/SliceView.h"
#include "views/ViewUtils.h"

namespace hepatica {

// --- ResliceLayer -------------------------------------------------------------

ResliceLayer::ResliceLayer() : reslice_(vtkSmartPointer<vtkImageReslice>::New()) {
  reslice_->SetOutputDimensionality(2);
  reslice_->SetResliceAxes(axes_);
  reslice_->AutoCropOutputOff();
  reslice_->TransformInputSamplingOff();
}

ResliceLayer::~ResliceLayer() = default;

vtkImageReslice* ResliceLayer::reslice() const { return reslice_; }


void ResliceLayer::setInput(vtkImageData* image, const vtkMatrix4x4* ijkToWorld, const SliceView& view,
                            bool nearest, double background) {
  vtkMatrix4x4::Invert(ijkToWorld, worldToIJK_);
  if (reslice_->GetInput() != image) reslice_->SetInputData(image);
  reslice_->SetInterpolationMode(nearest ? VTK_RESLICE_NEAREST : VTK_RESLICE_LINEAR);
  reslice_->SetBackgroundLevel(background);
  // A fixed in-plane grid through the voxel-centre hull, so that for
  // axis-aligned volumes output pixels fall exactly on voxel centres.
  int ext[6];
  image->GetExtent(ext);
  const Vec3 &U = view.axisU(), &V = view.axisV();
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  alongMin_ = 1e300, alongMax_ = -1e300;
  for (int c = 0; c < 8; ++c) {
    Vec3 ijk{double(ext[(c & 1) ? 1 : 0]), double(ext[(c & 2) ? 3 : 2]), double(ext[(c & 4) ? 5 : 4])};
    const Vec3 p = transformPoint(ijkToWorld, ijk);
    umin = std::min(umin, dot(p, U)), umax = std::max(umax, dot(p, U));
    vmin = std::min(vmin, dot(p, V)), vmax = std::max(vmax, dot(p, V));
    // Half a voxel beyond the centres: the slab where the image has data.
    Vec3 corner = ijk;
    for (int a = 0; a < 3; ++a) corner[a] += (c >> a & 1) ? 0.5 : -0.5;
    const double w = dot(transformPoint(ijkToWorld, corner), view.scrollAxis());
    alongMin_ = std::min(alongMin_, w), alongMax_ = std::max(alongMax_, w);
  }
  const double su = spacingAlongAxis(ijkToWorld, U), sv = spacingAlongAxis(ijkToWorld, V);
  const int nu = std::max(1, static_cast<int>(std::lround((umax - umin) / su)) + 1);
  const int nv = std::max(1, static_cast<int>(std::lround((vmax - vmin) / sv)) + 1);
  reslice_->SetOutputSpacing(su, sv, 1);
  reslice_->SetOutputOrigin(umin, vmin, 0);
  reslice_->SetOutputExtent(0, nu - 1, 0, nv - 1, 0, 0);
  updateAxes(view.sliceToLPS());
}

void ResliceLayer::updateAxes(const vtkMatrix4x4* sliceToLPS) {
  vtkNew<vtkMatrix4x4> axes;
  vtkMatrix4x4::Multiply4x4(worldToIJK_, sliceToLPS, axes);
  // Only a real change may re-run the reslice (W/L edits must not).
  for (int i = 0; i < 16; ++i)
    if (axes->GetData()[i] != axes_->GetData()[i]) {
      axes_->DeepCopy(axes);
      return;
    }
}

ImageLayerProp::ImageLayerProp()
    : mapper(vtkSmartPointer<vtkImageSliceMapper>::New()), actor(vtkSmartPointer<vtkImageSlice>::New()),
      property(vtkSmartPointer<vtkImageProperty>::New()) {
  mapper->SetInputConnection(layer.reslice()->GetOutputPort());
  mapper->BorderOn(); // pixels cover whole voxels, up to the grid's edges
  mapper->SliceAtFocalPointOff();
  mapper->SliceFacesCameraOff();
  actor->SetMapper(mapper);
  actor->SetProperty(property);
  actor->PickableOff();
}

std::unordered_map<const Node*, double> overlayZs(const Scene* scene) {
  std::unordered_map<const Node*, double> z;
  if (!scene) return z;
  int rank = 0;
  for (Node* n : scene->nodes())
    if (VolumeNode::SafeDownCast(n) || SegmentationNode::SafeDownCast(n))
      z[n] = std::min(layerZ::Foreground + 0.01 * rank++, layerZ::SegmentOutline - 0.01);
  return z;
}

// --- volumes ------------------------------------------------------------------

namespace {
// Volumes above the background blend at half their display opacity, so a
// second volume never hides the first one completely by default.
constexpr double kForegroundBlend = 0.5;
} // namespace

SliceVolumeDisplayableManager::~SliceVolumeDisplayableManager() {
  for (auto& [node, layer] : layers_) view_->renderer()->RemoveViewProp(layer->actor);
}

bool SliceVolumeDisplayableManager::handles(Node* node) const { return VolumeNode::SafeDownCast(node); }

void SliceVolumeDisplayableManager::addNode(Node* node) {
  auto* volume = VolumeNode::SafeDownCast(node);
  auto layer = std::make_unique<ImageLayerProp>();
  view_->renderer()->AddViewProp(layer->actor);
  layers_[volume] = std::move(layer);
  order_.push_back(volume);
  updateNode(node);
}

void SliceVolumeDisplayableManager::removeNode(Node* node) {
  auto it = layers_.find(VolumeNode::SafeDownCast(node));
  if (it == layers_.end()) return;
  view_->renderer()->RemoveViewProp(it->second->actor);
  layers_.erase(it);
  order_.erase(std::find(order_.begin(), order_.end(), node));
  restack();
  view_->onBackgroundMaybeChanged();
}

void SliceVolumeDisplayableManager::updateNode(Node* node) {
  auto* volume = VolumeNode::SafeDownCast(node);
  ImageLayerProp* L = layerOf(volume);
  if (!L) return;
  auto* d = volume->volumeDisplay();
  vtkImageData* image = volume->imageData();
  const bool visible = d && d->visibleIn(view_->viewName()) && image && image->GetNumberOfPoints() > 0;
  L->shown = visible;
  if (visible) {
    double range[2];
    image->GetScalarRange(range);
    L->layer.setInput(image, ijkToWorld(volume, volume->geometry()), *view_, !d->interpolate(), range[0]);
    L->property->SetColorWindow(d->window());
    L->property->SetColorLevel(d->level());
    if (d->colorMap() == "grey" || d->colorMap().empty()) {
      L->property->SetLookupTable(nullptr);
      L->colorMap.clear();
    } else if (L->colorMap != d->colorMap()) {
      auto lut = makeColorMap(d->colorMap(), 0, 1);
      L->colorMap = d->colorMap();
      L->property->SetLookupTable(lut);
      L->property->UseLookupTableScalarRangeOff(); // range follows W/L
    }
    L->property->SetInterpolationType(d->interpolate() ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
  }
  restack();
  view_->onBackgroundMaybeChanged();
}

void SliceVolumeDisplayableManager::sliceChanged() {
  for (auto& [node, layer] : layers_) layer->layer.updateAxes(view_->sliceToLPS());
  updateVisibility();
}

void SliceVolumeDisplayableManager::updateVisibility() {
  // A foreground volume the plane misses would cover the background with
  // its background level: hide it. The background stays (black outside).
  VolumeNode* bg = background();
  for (auto& [node, L] : layers_)
    L->actor->SetVisibility(L->shown && (node == bg || L->layer.intersects(view_->sliceOffset())));
}

VolumeNode* SliceVolumeDisplayableManager::background() const {
  auto shown = [&](VolumeNode* v) { return layers_.at(v)->shown; };
  for (VolumeNode* v : order_)
    if (v->id() == view_->backgroundID_ && shown(v)) return v;
  for (VolumeNode* v : order_)
    if (shown(v)) return v;
  return nullptr;
}

ImageLayerProp* SliceVolumeDisplayableManager::layerOf(VolumeNode* volume) const {
  auto it = layers_.find(volume);
  return it == layers_.end() ? nullptr : it->second.get();
}

void SliceVolumeDisplayableManager::restack() {
  // The background is opaque at the bottom; others blend above it with their
  // display opacity, in scene order.
  VolumeNode* bg = background();
  const auto z = overlayZs(view_->scene());
  for (VolumeNode* v : order_) {
    ImageLayerProp* L = layers_.at(v).get();
    const bool isBg = v == bg;
    const auto it = z.find(v);
    L->actor->SetPosition(0, 0, isBg ? layerZ::Background : it == z.end() ? layerZ::Foreground : it->second);
    auto* d = v->volumeDisplay();
    L->property->SetOpacity(isBg || !d ? 1.0 : kForegroundBlend * d->opacity());
  }
  updateVisibility();
}

// --- segmentations --------------------------------------------------------------

struct SliceSegmentationDisplayableManager::LabelLayer {
  ImageLayerProp fill;
  vtkNew<vtkLookupTable> fillLut, lineLut;
  vtkNew<vtkDiscreteFlyingEdges2D> contour;
  vtkNew<vtkPolyDataMapper> lineMapper;
  vtkNew<vtkActor> lineActor;

  LabelLayer() {
    for (vtkLookupTable* lut : {fillLut.Get(), lineLut.Get()}) {
      lut->SetNumberOfTableValues(256);
      lut->SetTableRange(0, 255);
    }
    fill.property->SetLookupTable(fillLut);
    fill.property->UseLookupTableScalarRangeOn();
    fill.property->SetInterpolationTypeToNearest();
    fill.actor->SetPosition(0, 0, layerZ::SegmentFill);
    contour->SetInputConnection(fill.layer.reslice()->GetOutputPort());
    contour->ComputeScalarsOn();
    lineMapper->SetInputConnection(contour->GetOutputPort());
    lineMapper->SetLookupTable(lineLut);
    lineMapper->SetColorModeToMapScalars(); // label scalars are uchar: not colours
    lineMapper->UseLookupTableScalarRangeOn();
    lineMapper->SetScalarModeToUsePointData();
    lineActor->SetMapper(lineMapper);
    lineActor->GetProperty()->SetLineWidth(2);
    lineActor->GetProperty()->LightingOff();
    lineActor->SetPosition(0, 0, layerZ::SegmentOutline);
    lineActor->PickableOff();
  }

  // Label -> colour tables and contour values for the segments of layer i.
  void setSegments(const SegmentationNode& seg, int i, const SegmentationDisplayNode& d) {
    for (int v = 0; v < 256; ++v) fillLut->SetTableValue(v, 0, 0, 0, 0), lineLut->SetTableValue(v, 0, 0, 0, 0);
    int labels = 0;
    contour->SetNumberOfContours(0);
    for (const Segment& s : seg.segments()) {
      if (s.layer != i || s.labelValue <= 0 || s.labelValue > 255) continue;
      const auto& c = s.color;
      fillLut->SetTableValue(s.labelValue, c[0], c[1], c[2], d.fillOpacity2D() * d.opacity());
      lineLut->SetTableValue(s.labelValue, c[0], c[1], c[2], 1.0);
      contour->SetValue(labels++, s.labelValue);
    }
    fillLut->Modified();
    lineLut->Modified();
    fill.actor->SetVisibility(d.fill2D() && labels > 0);
    lineActor->SetVisibility(d.outline2D() && labels > 0);
  }
};

SliceSegmentationDisplayableManager::SliceSegmentationDisplayableManager(SliceView* view) : view_(view) {}

SliceSegmentationDisplayableManager::~SliceSegmentationDisplayableManager() {
  for (auto& [node, e] : entries_) removeProps(e);
}

bool SliceSegmentationDisplayableManager::handles(Node* node) const {
  return SegmentationNode::SafeDownCast(node);
}

void SliceSegmentationDisplayableManager::addNode(Node* node) {
  entries_[node];
  updateNode(node);
}

void SliceSegmentationDisplayableManager::removeNode(Node* node) {
  auto it = entries_.find(node);
  if (it == entries_.end()) return;
  removeProps(it->second);
  entries_.erase(it);
}

void SliceSegmentationDisplayableManager::removeProps(Entry& e) {
  for (auto& l : e.layers) {
    view_->renderer()->RemoveViewProp(l->fill.actor);
    view_->renderer()->RemoveViewProp(l->lineActor);
  }
  e.layers.clear();
}

void SliceSegmentationDisplayableManager::updateNode(Node* node) {
  auto* seg = SegmentationNode::SafeDownCast(node);
  Entry& e = entries_[node];
  auto* d = SegmentationDisplayNode::SafeDownCast(seg->displayNode());
  const bool visible = d && d->visibleIn(view_->viewName()) && seg->hasGrid();
  const int count = visible ? seg->layerCount() : 0;
  while (static_cast<int>(e.layers.size()) > count) {
    view_->renderer()->RemoveViewProp(e.layers.back()->fill.actor);
    view_->renderer()->RemoveViewProp(e.layers.back()->lineActor);
    e.layers.pop_back();
  }
  while (static_cast<int>(e.layers.size()) < count) {
    e.layers.push_back(std::make_unique<LabelLayer>());
    view_->renderer()->AddViewProp(e.layers.back()->fill.actor);
    view_->renderer()->AddViewProp(e.layers.back()->lineActor);
  }
  auto toWorld = ijkToWorld(seg, seg->geometry());
  for (int i = 0; i < count; ++i) {
    LabelLayer& L = *e.layers[i];
    L.fill.layer.setInput(seg->layer(i), toWorld, *view_, true, 0);
    L.setSegments(*seg, i, *d);
  }
}

void SliceSegmentationDisplayableManager::prepareRender() {
  const auto zs = overlayZs(view_->scene());
  for (auto& [node, e] : entries_) {
    const auto it = zs.find(node);
    const double z = it == zs.end() ? layerZ::Foreground : it->second;
    // A segmentation's layers lie just above one another, below the next overlay.
    for (size_t i = 0; i < e.layers.size(); ++i) e.layers[i]->fill.actor->SetPosition(0, 0, z + 0.001 * double(i));
  }
}

void SliceSegmentationDisplayableManager::sliceChanged() {
  for (auto& [node, e] : entries_)
    for (auto& l : e.layers) l->fill.layer.updateAxes(view_->sliceToLPS());
}

// --- models -------------------------------------------------------------------

SliceModelDisplayableManager::SliceModelDisplayableManager(SliceView* view) : view_(view) {}

SliceModelDisplayableManager::~SliceModelDisplayableManager() {
  for (auto& [node, e] : entries_) view_->renderer()->RemoveViewProp(e.actor);
}

bool SliceModelDisplayableManager::handles(Node* node) const { return ModelNode::SafeDownCast(node); }

void SliceModelDisplayableManager::addNode(Node* node) {
  Entry& e = entries_[node];
  e.transform = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
  e.cutter = vtkSmartPointer<vtkCutter>::New();
  e.cutter->SetCutFunction(plane_);
  e.cutter->SetInputConnection(e.transform->GetOutputPort());
  e.cutter->GenerateTrianglesOff();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(e.cutter->GetOutputPort());
  mapper->ScalarVisibilityOff();
  e.actor = vtkSmartPointer<vtkActor>::New();
  e.actor->SetMapper(mapper);
  e.actor->SetUserMatrix(lpsToWorld_);
  e.actor->GetProperty()->SetLineWidth(2);
  e.actor->GetProperty()->LightingOff();
  e.actor->PickableOff();
  view_->renderer()->AddViewProp(e.actor);
  sliceChanged();
  updateNode(node);
}

void SliceModelDisplayableManager::removeNode(Node* node) {
  auto it = entries_.find(node);
  if (it == entries_.end()) return;
  view_->renderer()->RemoveViewProp(it->second.actor);
  entries_.erase(it);
}

void SliceModelDisplayableManager::updateNode(Node* node) {
  auto* model = ModelNode::SafeDownCast(node);
  Entry& e = entries_[node];
  auto* d = model->modelDisplay();
  vtkPolyData* mesh = model->polyData();
  const bool visible = d && d->visibleIn(view_->viewName()) && d->sliceIntersectionVisible() && mesh &&
                       mesh->GetNumberOfPoints() > 0;
  e.actor->SetVisibility(visible);
  if (!visible) return;
  if (e.transform->GetInput() != mesh) e.transform->SetInputData(mesh);
  vtkNew<vtkMatrix4x4> m;
  nodeToWorld(model, m);
  vtkNew<vtkMatrixToLinearTransform> t;
  t->SetInput(m);
  e.transform->SetTransform(t);
  const auto& c = d->color();
  e.actor->GetProperty()->SetColor(c[0], c[1], c[2]);
  e.actor->GetProperty()->SetOpacity(d->opacity());
}

void SliceModelDisplayableManager::sliceChanged() {
  const Vec3 &U = view_->axisU(), &V = view_->axisV();
  const Vec3 N = cross(U, V);
  const Vec3 T = scale(view_->scrollAxis(), view_->sliceOffset());
  plane_->SetOrigin(T.data());
  plane_->SetNormal(N.data());
  // Rows U, V, N: the cut lies at w = T·N, shifted to its layer depth.
  for (int c = 0; c < 3; ++c) {
    lpsToWorld_->SetElement(0, c, U[c]);
    lpsToWorld_->SetElement(1, c, V[c]);
    lpsToWorld_->SetElement(2, c, N[c]);
  }
  lpsToWorld_->SetElement(0, 3, 0);
  lpsToWorld_->SetElement(1, 3, 0);
  lpsToWorld_->SetElement(2, 3, layerZ::ModelCut - dot(T, N));
  lpsToWorld_->Modified();
}

// --- markups ------------------------------------------------------------------

SliceMarkupsDisplayableManager::~SliceMarkupsDisplayableManager() {
  for (auto& [node, e] : entries_) {
    view_->renderer()->RemoveViewProp(e.actor);
    view_->renderer()->RemoveViewProp(e.labelActor);
  }
}

bool SliceMarkupsDisplayableManager::handles(Node* node) const { return MarkupsNode::SafeDownCast(node); }

void SliceMarkupsDisplayableManager::addNode(Node* node) {
  Entry& e = entries_[node];
  e.lines = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(e.lines);
  mapper->SetScalarModeToUseCellData();
  e.actor = vtkSmartPointer<vtkActor>::New();
  e.actor->SetMapper(mapper);
  e.actor->GetProperty()->SetLineWidth(2);
  e.actor->GetProperty()->LightingOff();
  e.actor->PickableOff();
  e.labelPoints = vtkSmartPointer<vtkPolyData>::New();
  e.labelMapper = vtkSmartPointer<vtkLabeledDataMapper>::New();
  e.labelMapper->SetInputData(e.labelPoints);
  e.labelMapper->SetLabelModeToLabelFieldData();
  e.labelMapper->SetFieldDataName("labels");
  e.labelMapper->GetLabelTextProperty()->SetFontSize(13);
  e.labelMapper->GetLabelTextProperty()->ShadowOn();
  e.labelMapper->GetLabelTextProperty()->BoldOff();
  e.labelMapper->GetLabelTextProperty()->ItalicOff();
  e.labelActor = vtkSmartPointer<vtkActor2D>::New();
  e.labelActor->SetMapper(e.labelMapper);
  e.labelActor->PickableOff();
  view_->renderer()->AddViewProp(e.actor);
  view_->renderer()->AddViewProp(e.labelActor);
  updateNode(node);
}

void SliceMarkupsDisplayableManager::removeNode(Node* node) {
  auto it = entries_.find(node);
  if (it == entries_.end()) return;
  view_->renderer()->RemoveViewProp(it->second.actor);
  view_->renderer()->RemoveViewProp(it->second.labelActor);
  entries_.erase(it);
}

void SliceMarkupsDisplayableManager::updateNode(Node* node) {
  rebuild(MarkupsNode::SafeDownCast(node), entries_[node]);
}

void SliceMarkupsDisplayableManager::sliceChanged() {
  for (auto& [node, e] : entries_) rebuild(MarkupsNode::SafeDownCast(node), e);
}

// Coloured line segments in slice-world coordinates (glyphs, curves).
struct LineBuilder {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> colors;
  LineBuilder() { colors->SetNumberOfComponents(3); }
  void segment(double u0, double v0, double u1, double v1, const Color& c) {
    const vtkIdType a = points->InsertNextPoint(u0, v0, layerZ::Markups);
    const vtkIdType b = points->InsertNextPoint(u1, v1, layerZ::Markups);
    const vtkIdType ids[2] = {a, b};
    lines->InsertNextCell(2, ids);
    colors->InsertNextTuple3(c[0] * 255, c[1] * 255, c[2] * 255);
  }
  void circle(double u, double v, double r, const Color& c) {
    const int n = 24;
    for (int i = 0; i < n; ++i) {
      const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
      segment(u + r * std::cos(a0), v + r * std::sin(a0), u + r * std::cos(a1), v + r * std::sin(a1), c);
    }
    segment(u - r * 0.4, v, u + r * 0.4, v, c);
    segment(u, v - r * 0.4, u, v + r * 0.4, c);
  }
};

namespace {
// The part [lo, hi] of segment p0-p1 inside the slab |p·A - offset| <= half.
bool clipToSlab(const Vec3& p0, const Vec3& p1, const Vec3& A, double offset, double half, double& lo,
                double& hi) {
  const double d0 = dot(p0, A) - offset, d1 = dot(p1, A) - offset;
  lo = 0, hi = 1;
  if (std::abs(d1 - d0) < 1e-12) return std::abs(d0) <= half;
  const double ta = (-half - d0) / (d1 - d0), tb = (half - d0) / (d1 - d0);
  lo = std::max(0.0, std::min(ta, tb)), hi = std::min(1.0, std::max(ta, tb));
  return lo < hi;
}
} // namespace

void SliceMarkupsDisplayableManager::rebuild(MarkupsNode* node, Entry& e) {
  auto* d = MarkupsDisplayNode::SafeDownCast(node->displayNode());
  const bool visible = d && d->visibleIn(view_->viewName());
  LineBuilder lb;
  vtkNew<vtkPoints> labelPts;
  vtkNew<vtkStringArray> labels;
  labels->SetName("labels");
  if (visible) {
    addPointGlyphs(node, d, lb, labelPts, labels);
    addCurve(node, d, lb);
  }
  e.lines->SetPoints(lb.points);
  e.lines->SetLines(lb.lines);
  e.lines->GetCellData()->SetScalars(lb.colors);
  e.lines->Modified();
  e.actor->SetVisibility(visible && lb.lines->GetNumberOfCells() > 0);
  e.labelPoints->SetPoints(labelPts);
  e.labelPoints->GetPointData()->AddArray(labels);
  e.labelPoints->Modified();
  if (d) e.labelMapper->GetLabelTextProperty()->SetColor(d->color()[0], d->color()[1], d->color()[2]);
  e.labelActor->SetVisibility(visible && labels->GetNumberOfValues() > 0);
}

void SliceMarkupsDisplayableManager::addPointGlyphs(MarkupsNode* node, MarkupsDisplayNode* d, LineBuilder& lb,
                                                    vtkPoints* labelPts, vtkStringArray* labels) const {
  // Only points within half a slice spacing of the plane: full size.
  const Vec3 &U = view_->axisU(), &V = view_->axisV(), &A = view_->scrollAxis();
  const double half = view_->sliceSpacing() / 2 + 1e-6, off = view_->sliceOffset();
  const double r = d->glyphSize() / 2;
  vtkNew<vtkMatrix4x4> toWorld; // points are in the node's coordinates
  nodeToWorld(node, toWorld);
  for (const ControlPoint& p : node->points()) {
    const Vec3 w = transformPoint(toWorld, p.position);
    if (p.status == PositionStatus::Undefined || !p.visible || std::abs(dot(w, A) - off) > half) continue;
    const double u = dot(w, U), v = dot(w, V);
    lb.circle(u, v, r, p.selected ? d->selectedColor() : d->color());
    if (d->labelsVisible() && !p.label.empty()) {
      labelPts->InsertNextPoint(u + r * 1.2, v + r * 0.6, layerZ::Markups);
      labels->InsertNextValue(p.label);
    }
  }
}

void SliceMarkupsDisplayableManager::addCurve(MarkupsNode* node, MarkupsDisplayNode* d, LineBuilder& lb) const {
  const bool closed = node->type() == MarkupsNode::Type::ClosedCurve;
  if (!closed && node->type() != MarkupsNode::Type::OpenCurve) return;
  std::vector<Vec3> curve;
  vtkNew<vtkMatrix4x4> toWorld;
  nodeToWorld(node, toWorld);
  for (const ControlPoint& p : node->points())
    if (p.status != PositionStatus::Undefined) curve.push_back(transformPoint(toWorld, p.position));
  if (closed && curve.size() > 2) curve.push_back(curve.front());
  const Vec3 &U = view_->axisU(), &V = view_->axisV(), &A = view_->scrollAxis();
  const double half = view_->sliceSpacing() / 2 + 1e-6, off = view_->sliceOffset();
  for (size_t i = 0; i + 1 < curve.size(); ++i) {
    double lo, hi;
    if (!clipToSlab(curve[i], curve[i + 1], A, off, half, lo, hi)) continue;
    const Vec3 step = sub(curve[i + 1], curve[i]);
    const Vec3 p0 = add(curve[i], scale(step, lo)), p1 = add(curve[i], scale(step, hi));
    lb.segment(dot(p0, U), dot(p0, V), dot(p1, U), dot(p1, V), d->color());
  }
}

bool SliceMarkupsDisplayableManager::pick(double u, double v, double tolerance, MarkupsNode*& node,
                                          int& index) const {
  double best = 1e300;
  const Vec3 &U = view_->axisU(), &V = view_->axisV(), &A = view_->scrollAxis();
  const double half = view_->sliceSpacing() / 2 + 1e-6;
  for (const auto& [n, e] : entries_) {
    auto* m = MarkupsNode::SafeDownCast(n);
    auto* d = m->displayNode();
    if (!d || !d->visibleIn(view_->viewName()) || m->locked()) continue;
    const double r = std::max(tolerance, MarkupsDisplayNode::SafeDownCast(d)->glyphSize() / 2);
    vtkNew<vtkMatrix4x4> toWorld;
    nodeToWorld(m, toWorld);
    for (int i = 0; i < m->pointCount(); ++i) {
      const ControlPoint& p = m->point(i);
      const Vec3 w = transformPoint(toWorld, p.position);
      if (p.status == PositionStatus::Undefined || !p.visible || p.locked ||
          std::abs(dot(w, A) - view_->sliceOffset()) > half)
        continue;
      const double du = dot(w, U) - u, dv = dot(w, V) - v;
      const double dist = std::sqrt(du * du + dv * dv);
      if (dist <= r && dist < best) best = dist, node = m, index = i;
    }
  }
  return best < 1e300;
}

} // namespace hepatica
