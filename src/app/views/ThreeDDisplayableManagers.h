#pragma once
// Displayable managers of the 3D view (internal header).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "views/DisplayableManager.h"

class vtkActor;
class vtkActor2D;
class vtkDiscreteFlyingEdges3D;
class vtkLabeledDataMapper;
class vtkLookupTable;
class vtkPolyData;
class vtkRenderer;
class vtkTransformPolyDataFilter;
class vtkTubeFilter;

namespace hepatica {

class ModelDisplayableManager : public DisplayableManager {
public:
  explicit ModelDisplayableManager(vtkRenderer* renderer) : renderer_(renderer) {}
  ~ModelDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;

private:
  vtkRenderer* renderer_;
  std::map<Node*, vtkSmartPointer<vtkActor>> actors_;
};

/// Segment surfaces: one discrete flying-edges pass per label layer (all its
/// labels at once), smoothed in mm, coloured per label. The pipeline only
/// re-executes when the layer images, labels or geometry change.
class SegmentationSurfaceDisplayableManager : public DisplayableManager {
public:
  explicit SegmentationSurfaceDisplayableManager(vtkRenderer* renderer);
  ~SegmentationSurfaceDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;

private:
  struct Surface;
  vtkRenderer* renderer_;
  std::map<Node*, std::vector<std::unique_ptr<Surface>>> surfaces_;
};

class MarkupsDisplayableManager : public DisplayableManager {
public:
  explicit MarkupsDisplayableManager(vtkRenderer* renderer);
  ~MarkupsDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;

private:
  struct Entry;
  vtkRenderer* renderer_;
  std::map<Node*, std::unique_ptr<Entry>> entries_;
};

} // namespace hepatica
