#include "ModelsLogic.h"

#include <algorithm>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFeatureEdges.h>
#include <vtkMassProperties.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>

#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/UndoStack.h"

namespace hepatica {

namespace {

bool isClosed(vtkPolyData* mesh) {
  vtkNew<vtkFeatureEdges> edges;
  edges->SetInputData(mesh);
  edges->BoundaryEdgesOn();
  edges->NonManifoldEdgesOn();
  edges->FeatureEdgesOff();
  edges->ManifoldEdgesOff();
  edges->Update();
  return edges->GetOutput()->GetNumberOfCells() == 0;
}

void addArrays(vtkFieldData* data, bool pointData, std::vector<ScalarArray>& out) {
  for (int i = 0; i < data->GetNumberOfArrays(); ++i) {
    vtkDataArray* a = vtkDataArray::SafeDownCast(data->GetAbstractArray(i));
    if (!a || !a->GetName()) continue;
    ScalarArray s;
    s.name = a->GetName();
    s.pointData = pointData;
    s.components = a->GetNumberOfComponents();
    a->GetRange(s.range, s.components == 1 ? 0 : -1); // -1: vector magnitude
    out.push_back(s);
  }
}

} // namespace

ModelInfo ModelsLogic::info(const ModelNode* model) {
  ModelInfo out;
  vtkPolyData* mesh = model ? model->polyData() : nullptr;
  if (!mesh) return out;
  out.valid = true;
  out.points = mesh->GetNumberOfPoints();
  out.cells = mesh->GetNumberOfCells();
  if (out.points > 0) mesh->GetBounds(out.bounds.data());
  if (mesh->GetNumberOfPolys() == 0) return out;
  // vtkMassProperties needs triangles; strips and quads are split first.
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputData(mesh);
  triangles->PassVertsOff();
  triangles->PassLinesOff();
  triangles->Update();
  vtkNew<vtkMassProperties> mass;
  mass->SetInputConnection(triangles->GetOutputPort());
  mass->Update();
  out.surfaceArea = mass->GetSurfaceArea();
  out.closed = isClosed(triangles->GetOutput());
  if (out.closed) out.volume = mass->GetVolume();
  return out;
}

std::vector<ScalarArray> ModelsLogic::scalarArrays(const ModelNode* model) {
  std::vector<ScalarArray> out;
  vtkPolyData* mesh = model ? model->polyData() : nullptr;
  if (!mesh) return out;
  addArrays(mesh->GetPointData(), true, out);
  addArrays(mesh->GetCellData(), false, out);
  return out;
}

const std::vector<std::string>& ModelsLogic::colorMaps() {
  static const std::vector<std::string> maps{"rainbow", "viridis", "hot", "grey"};
  return maps;
}

// One undoable display edit: skips no-ops (so no empty steps), creates the
// display node when missing (undone together with the change).
template <class Change>
bool ModelsLogic::edit(ModelNode* model, const std::string& label, Change change) {
  if (!model || !model->scene()) return false;
  ModelDisplayNode* d = model->modelDisplay();
  if (d && !change(d, /*dryRun=*/true)) return false;
  UndoStep step(model->scene(), label);
  if (d) {
    step.save(d);
  } else {
    step.save(model);
    d = ModelDisplayNode::SafeDownCast(model->ensureDisplayNode());
    if (!d) return false;
  }
  change(d, false);
  return true;
}

bool ModelsLogic::setColor(ModelNode* model, const Color& color) {
  return edit(model, "Model colour", [&](ModelDisplayNode* d, bool dry) {
    if (dry) return d->color() != color;
    d->setColor(color);
    return true;
  });
}

bool ModelsLogic::setOpacity(ModelNode* model, double opacity) {
  opacity = std::clamp(opacity, 0.0, 1.0);
  return edit(model, "Model opacity", [&](ModelDisplayNode* d, bool dry) {
    if (dry) return d->opacity() != opacity;
    d->setOpacity(opacity);
    return true;
  });
}

bool ModelsLogic::setVisible(ModelNode* model, bool visible) {
  return edit(model, visible ? "Show model" : "Hide model", [&](ModelDisplayNode* d, bool dry) {
    if (dry) return d->visible() != visible;
    d->setVisible(visible);
    return true;
  });
}

bool ModelsLogic::setEdgesVisible(ModelNode* model, bool on) {
  return edit(model, "Model edges", [&](ModelDisplayNode* d, bool dry) {
    if (dry) return d->edgesVisible() != on;
    d->setEdgesVisible(on);
    return true;
  });
}

bool ModelsLogic::setSliceIntersectionVisible(ModelNode* model, bool on) {
  return edit(model, "Slice intersection", [&](ModelDisplayNode* d, bool dry) {
    if (dry) return d->sliceIntersectionVisible() != on;
    d->setSliceIntersectionVisible(on);
    return true;
  });
}

bool ModelsLogic::setScalarColoring(ModelNode* model, const std::string& array, const std::string& colorMap,
                                    double lo, double hi) {
  return edit(model, "Model scalars", [&](ModelDisplayNode* d, bool dry) {
    if (dry)
      return d->activeScalars() != array || d->colorMap() != colorMap || d->scalarRange()[0] != lo ||
             d->scalarRange()[1] != hi;
    ModifyScope batch(d);
    d->setActiveScalars(array);
    d->setColorMap(colorMap);
    d->setScalarRange(lo, hi);
    return true;
  });
}

void ModelsLogic::beginInteraction(ModelNode* model, const std::string& label) {
  if (!scene_) return;
  ++interactionDepth_;
  scene_->undoStack().beginStep(label);
  if (model && model->displayNode()) scene_->undoStack().saveState(model->displayNode());
}

void ModelsLogic::endInteraction() {
  if (!scene_ || interactionDepth_ == 0) return;
  --interactionDepth_;
  scene_->undoStack().endStep();
}

} // namespace hepatica
