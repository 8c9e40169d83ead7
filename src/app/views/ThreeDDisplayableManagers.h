#pragma once
// Displayable managers of the 3D view (internal header).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <QObject>
#include <vtkSmartPointer.h>

#include "util/Progress.h"
#include "views/DisplayableManager.h"

class vtkActor;
class vtkActor2D;
class vtkDiscreteFlyingEdges3D;
class vtkLabeledDataMapper;
class vtkLookupTable;
class vtkPolyData;
class vtkRenderer;
class vtkScalarBarActor;
class vtkTransformPolyDataFilter;
class vtkTubeFilter;

namespace hepatica {

class MarkupsNode;

class ModelDisplayableManager : public DisplayableManager {
public:
  /// `view`: the name display nodes use for this 3D view ("3d", "3d2").
  explicit ModelDisplayableManager(vtkRenderer* renderer, std::string view = "3d")
      : renderer_(renderer), view_(std::move(view)) {}
  ~ModelDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;

private:
  struct Entry {
    vtkSmartPointer<vtkActor> actor;
    vtkSmartPointer<vtkScalarBarActor> scalarBar; // of the active scalars, when asked for
  };
  vtkRenderer* renderer_;
  std::string view_;
  std::map<Node*, Entry> actors_;
};

/// Segment surfaces: one closed surface per segment from core's
/// surfaceFromMask (mesh/LabelSurface.h) on the segment's bounding box,
/// coloured by the segment. Surfaces are rebuilt only when the label
/// layers, the segment list or the geometry change. Label maps larger than
/// kBackgroundVoxels are meshed on a worker thread (after a short pause in
/// the edits, so painting does not remesh at every dab) and shown when
/// ready; smaller ones at once (see kInstantVoxels).
class SegmentationSurfaceDisplayableManager : public DisplayableManager {
public:
  /// `arrived(firstTime)` runs on the GUI thread when surfaces built in the
  /// background are shown; firstTime: the node had none before.
  explicit SegmentationSurfaceDisplayableManager(vtkRenderer* renderer,
                                                 std::function<void(bool firstTime)> arrived = {},
                                                 std::string view = "3d");
  ~SegmentationSurfaceDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;

  /// Grids up to kInstantVoxels are meshed at every change on the GUI
  /// thread; up to kBackgroundVoxels their first surfaces too.
  static constexpr size_t kInstantVoxels = size_t(1) << 18;
  static constexpr size_t kBackgroundVoxels = size_t(1) << 21;
  static constexpr int kDebounceMs = 250;
  /// Blocks until no surface is being built and shows the results (tests).
  void waitForSurfaces();

private:
  struct Entry;
  struct Snapshot;
  using Surfaces = std::vector<std::pair<std::string, vtkSmartPointer<vtkPolyData>>>;
  static Surfaces build(const Snapshot& snapshot, Progress& progress);
  void schedule(Node* node, Entry& e);
  void launch(Node* node, Entry& e);
  void onBuilt(Node* node);
  void show(Node* node, Entry& e, const Surfaces& surfaces);
  void updateActors(Node* node, Entry& e);

  vtkRenderer* renderer_;
  std::function<void(bool)> arrived_;
  std::string view_;
  std::map<Node*, std::unique_ptr<Entry>> entries_;
  std::unique_ptr<QObject> guard_; // parent of timers and watchers; receives worker results
};

class MarkupsDisplayableManager : public DisplayableManager {
public:
  explicit MarkupsDisplayableManager(vtkRenderer* renderer, std::string view = "3d");
  ~MarkupsDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;

  /// The glyph actor of a node's control points (tests: its bounds are the
  /// displayed, i.e. transformed, positions); null when not shown here.
  vtkActor* glyphActor(Node* node) const;
  /// The shown, unlocked control point nearest to a display position
  /// (VTK pixels) within `tolerance` pixels; false when none.
  bool pick(double x, double y, double tolerance, MarkupsNode*& node, int& index) const;

private:
  struct Entry;
  vtkRenderer* renderer_;
  std::string view_;
  std::map<Node*, std::unique_ptr<Entry>> entries_;
};

} // namespace hepatica
