#pragma once
// Displayable managers of the slice views (internal header): volumes,
// segmentations, models (plane intersections) and markups.
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "scene/ImageGeometry.h"
#include "views/DisplayableManager.h"

class vtkActor;
class vtkActor2D;
class vtkCutter;
class vtkDiscreteFlyingEdges2D;
class vtkImageData;
class vtkImageProperty;
class vtkImageReslice;
class vtkImageSlice;
class vtkImageSliceMapper;
class vtkLabeledDataMapper;
class vtkLookupTable;
class vtkMatrix4x4;
class vtkPlane;
class vtkPolyData;
class vtkPoints;
class vtkPolyDataMapper;
class vtkStringArray;
class vtkRenderer;
class vtkTransformPolyDataFilter;

namespace hepatica {

class DisplayableNode;
class MarkupsDisplayNode;
class MarkupsNode;
struct LineBuilder;
class SliceView;
class VolumeNode;

// Z order of the slice views' layers (world z; the camera looks down −z).
// Foreground volumes and segmentation fills share [Foreground, SegmentOutline)
// in scene order (overlayZ): a node added later draws over one added earlier.
namespace layerZ {
inline constexpr double Background = 0.0, Foreground = 0.05, SegmentFill = 0.2,
                        SegmentOutline = 0.3, ModelCut = 0.4, Markups = 0.5, Crosshair = 0.6;
}

/// World z of every foreground volume and segmentation fill: its rank among
/// the scene's volumes and segmentations, in scene order. One walk over the
/// scene, so a render computes it once, not once per overlay.
std::unordered_map<const Node*, double> overlayZs(const Scene* scene);

/// One image resliced through the slice plane onto a fixed in-plane grid
/// that covers the image; scrolling only changes ResliceAxes' translation.
class ResliceLayer {
public:
  ResliceLayer();
  ~ResliceLayer();
  /// (Re)binds the image; recomputes the output grid when geometry changed.
  void setInput(vtkImageData* image, const vtkMatrix4x4* ijkToWorld, const SliceView& view,
                bool nearest, double background);
  void updateAxes(const vtkMatrix4x4* sliceToLPS);
  vtkImageReslice* reslice() const; // out of line: vtkImageReslice is only declared here
  /// Whether a plane at this offset along the scroll axis cuts the image.
  bool intersects(double offset) const { return offset >= alongMin_ && offset <= alongMax_; }

private:
  vtkSmartPointer<vtkImageReslice> reslice_;
  vtkNew<vtkMatrix4x4> worldToIJK_;
  vtkNew<vtkMatrix4x4> axes_;
  double alongMin_ = 0, alongMax_ = 0; // voxel hull along the scroll axis
};

/// An image layer drawn as a textured quad with an image property.
struct ImageLayerProp {
  ImageLayerProp();
  ResliceLayer layer;
  vtkSmartPointer<vtkImageSliceMapper> mapper;
  vtkSmartPointer<vtkImageSlice> actor;
  vtkSmartPointer<vtkImageProperty> property;
  std::string colorMap; // name of the property's lookup table
  bool shown = false;   // visible in this view per its display node
};

class SliceVolumeDisplayableManager : public DisplayableManager {
public:
  explicit SliceVolumeDisplayableManager(SliceView* view) : view_(view) {}
  ~SliceVolumeDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;
  void sliceChanged() override;

  VolumeNode* background() const;
  ImageLayerProp* layerOf(VolumeNode* volume) const;
  /// Segmentations added or removed change the volumes' ranks too.
  void prepareRender() override { restack(); }

private:
  void restack();
  void updateVisibility();
  SliceView* view_;
  std::map<VolumeNode*, std::unique_ptr<ImageLayerProp>> layers_;
  std::vector<VolumeNode*> order_;
};

class SliceSegmentationDisplayableManager : public DisplayableManager {
public:
  explicit SliceSegmentationDisplayableManager(SliceView* view);
  ~SliceSegmentationDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;
  void sliceChanged() override;
  /// Places the fills in the scene order of the overlays (overlayZ).
  void prepareRender() override;

private:
  struct LabelLayer;
  struct Entry {
    std::vector<std::unique_ptr<LabelLayer>> layers;
  };
  void removeProps(Entry& e);
  SliceView* view_;
  std::map<Node*, Entry> entries_;
};

class SliceModelDisplayableManager : public DisplayableManager {
public:
  explicit SliceModelDisplayableManager(SliceView* view);
  ~SliceModelDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;
  void sliceChanged() override;

private:
  struct Entry {
    vtkSmartPointer<vtkTransformPolyDataFilter> transform;
    vtkSmartPointer<vtkCutter> cutter;
    vtkSmartPointer<vtkActor> actor;
  };
  SliceView* view_;
  vtkNew<vtkPlane> plane_;
  vtkNew<vtkMatrix4x4> lpsToWorld_; // LPS -> slice world, z = layer
  std::map<Node*, Entry> entries_;
};

class SliceMarkupsDisplayableManager : public DisplayableManager {
public:
  explicit SliceMarkupsDisplayableManager(SliceView* view) : view_(view) {}
  ~SliceMarkupsDisplayableManager() override;
  bool handles(Node* node) const override;
  void addNode(Node* node) override;
  void removeNode(Node* node) override;
  void updateNode(Node* node) override;
  void sliceChanged() override;

  /// The visible control point nearest to a widget position within
  /// `tolerancePx`; false when none.
  bool pick(double u, double v, double tolerance, MarkupsNode*& node, int& index) const;

private:
  struct Entry {
    vtkSmartPointer<vtkPolyData> lines;
    vtkSmartPointer<vtkActor> actor;
    vtkSmartPointer<vtkPolyData> labelPoints;
    vtkSmartPointer<vtkLabeledDataMapper> labelMapper;
    vtkSmartPointer<vtkActor2D> labelActor;
  };
  void rebuild(MarkupsNode* node, Entry& e);
  void addPointGlyphs(MarkupsNode* node, MarkupsDisplayNode* d, LineBuilder& lb, vtkPoints* labelPts,
                      vtkStringArray* labels) const;
  void addCurve(MarkupsNode* node, MarkupsDisplayNode* d, LineBuilder& lb) const;
  SliceView* view_;
  std::map<Node*, Entry> entries_;
};

} // namespace hepatica
