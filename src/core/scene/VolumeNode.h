#pragma once
#include <vtkImageData.h>
#include <vtkSmartPointer.h>

#include "scene/DisplayableNode.h"
#include "scene/ImageGeometry.h"

namespace hepatica {

/// A scalar volume (CT in HU). The image data is indexed by voxel (origin 0,
/// spacing 1); geometry() places it in LPS mm.
class VolumeNode : public DisplayableNode {
  HEPATICA_NODE(VolumeNode, DisplayableNode, "Volume")
  void copyFrom(const Node& other) override;
  void writeProperties(nlohmann::json& out) const override;
  void readProperties(const nlohmann::json& in) override;
  vtkSmartPointer<DisplayNode> createDefaultDisplayNode() const override;

  vtkImageData* imageData() const { return image_; }
  /// Takes the image (its origin/spacing are reset to voxel indices; pass
  /// the physical placement as `geometry`).
  void setImageData(vtkImageData* image, const ImageGeometry& geometry);
  const ImageGeometry& geometry() const { return geometry_; }
  void setGeometry(const ImageGeometry& g);
  VolumeDisplayNode* volumeDisplay() const { return VolumeDisplayNode::SafeDownCast(displayNode()); }

  /// Physical bounds of the voxel centres' hull, [xmin,xmax,ymin,ymax,zmin,zmax].
  std::array<double, 6> physicalBounds() const;
  /// Voxel value nearest to a physical point; false outside the grid.
  bool valueAt(const Vec3& lps, double& value) const;

protected:
  VolumeNode();

private:
  vtkSmartPointer<vtkImageData> image_;
  ImageGeometry geometry_;
};

} // namespace hepatica
