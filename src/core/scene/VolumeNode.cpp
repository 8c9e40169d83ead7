#include "scene/VolumeNode.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>

namespace hepatica {

vtkStandardNewMacro(VolumeNode);

VolumeNode::VolumeNode() : image_(vtkSmartPointer<vtkImageData>::New()) {}

void VolumeNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  DisplayableNode::copyFrom(other);
  if (auto* o = VolumeNode::SafeDownCast(const_cast<Node*>(&other))) {
    auto copy = vtkSmartPointer<vtkImageData>::New();
    copy->DeepCopy(o->image_);
    image_ = copy;
    geometry_ = o->geometry_;
    Modified();
  }
}

vtkSmartPointer<DisplayNode> VolumeNode::createDefaultDisplayNode() const {
  return vtkSmartPointer<VolumeDisplayNode>::New();
}

void VolumeNode::setImageData(vtkImageData* image, const ImageGeometry& geometry) {
  image_ = image ? image : vtkSmartPointer<vtkImageData>::New().GetPointer();
  image_->SetOrigin(0, 0, 0);
  image_->SetSpacing(1, 1, 1);
  geometry_ = geometry;
  Modified();
}

void VolumeNode::setGeometry(const ImageGeometry& g) {
  geometry_ = g;
  Modified();
}

std::array<double, 6> VolumeNode::physicalBounds() const {
  int ext[6];
  image_->GetExtent(ext);
  std::array<double, 6> b{std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                          std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                          std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
  for (int corner = 0; corner < 8; ++corner) {
    Vec3 ijk{double(ext[(corner & 1) ? 1 : 0]), double(ext[(corner & 2) ? 3 : 2]),
             double(ext[(corner & 4) ? 5 : 4])};
    Vec3 p = geometry_.indexToPhysical(ijk);
    for (int a = 0; a < 3; ++a) {
      b[2 * a] = std::min(b[2 * a], p[a]);
      b[2 * a + 1] = std::max(b[2 * a + 1], p[a]);
    }
  }
  return b;
}

bool VolumeNode::valueAt(const Vec3& lps, double& value) const {
  Vec3 ijk = geometry_.physicalToIndex(lps);
  int ext[6];
  image_->GetExtent(ext);
  int idx[3];
  for (int a = 0; a < 3; ++a) {
    idx[a] = static_cast<int>(std::lround(ijk[a]));
    if (idx[a] < ext[2 * a] || idx[a] > ext[2 * a + 1]) return false;
  }
  if (image_->GetNumberOfScalarComponents() < 1 || !image_->GetPointData()->GetScalars()) return false;
  value = image_->GetScalarComponentAsDouble(idx[0], idx[1], idx[2], 0);
  return true;
}

void VolumeNode::writeProperties(nlohmann::json& out) const {
  DisplayableNode::writeProperties(out);
  out["origin"] = geometry_.origin;
  out["spacing"] = geometry_.spacing;
  out["direction"] = geometry_.direction;
}

void VolumeNode::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  DisplayableNode::readProperties(in);
  geometry_.origin = in.value("origin", geometry_.origin);
  geometry_.spacing = in.value("spacing", geometry_.spacing);
  geometry_.direction = in.value("direction", geometry_.direction);
  Modified();
}

} // namespace hepatica
