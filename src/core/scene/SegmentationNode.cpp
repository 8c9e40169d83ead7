#include "scene/SegmentationNode.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>
#include <vtkObjectFactory.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>

#include "util/HugePageAllocator.h"

namespace hepatica {

vtkStandardNewMacro(SegmentationNode);

Color segmentPaletteColor(int index) {
  static const Color palette[] = {
      {0.86, 0.55, 0.42}, {0.50, 0.68, 0.50}, {0.95, 0.84, 0.57}, {0.44, 0.72, 0.82},
      {0.85, 0.40, 0.40}, {0.55, 0.42, 0.75}, {0.90, 0.65, 0.20}, {0.35, 0.55, 0.85},
      {0.70, 0.85, 0.35}, {0.95, 0.50, 0.75}, {0.40, 0.80, 0.70}, {0.75, 0.60, 0.45}};
  constexpr int n = sizeof(palette) / sizeof(palette[0]);
  return palette[((index % n) + n) % n];
}

void SegmentationNode::copyFrom(const Node& other) {
  ModifyScope batch(this);
  DisplayableNode::copyFrom(other);
  auto* o = SegmentationNode::SafeDownCast(const_cast<Node*>(&other));
  if (!o) return;
  layers_.clear();
  for (auto& l : o->layers_) {
    auto copy = vtkSmartPointer<vtkImageData>::New();
    copy->DeepCopy(l);
    layers_.push_back(copy);
  }
  segments_ = o->segments_;
  geometry_ = o->geometry_;
  std::copy(o->dims_, o->dims_ + 3, dims_);
  nextSegmentNumber_ = o->nextSegmentNumber_;
  Modified();
}

vtkSmartPointer<DisplayNode> SegmentationNode::createDefaultDisplayNode() const {
  return vtkSmartPointer<SegmentationDisplayNode>::New();
}

vtkSmartPointer<vtkImageData> SegmentationNode::newLayer() const {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(dims_);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(img->GetScalarPointer());
  adviseHugePages(p, size_t(img->GetNumberOfPoints()));  // a CT-sized layer: fewer first-touch faults
  std::fill(p, p + img->GetNumberOfPoints(), 0);
  return img;
}

void SegmentationNode::setGrid(const int dims[3], const ImageGeometry& geometry) {
  std::copy(dims, dims + 3, dims_);
  geometry_ = geometry;
  layers_.clear();
  layers_.push_back(newLayer());
  for (auto& s : segments_) s.layer = 0;
  // Labels of the old grid are gone, so renumber to keep labels unique.
  int label = 1;
  for (auto& s : segments_) s.labelValue = label++;
  Modified();
}

void SegmentationNode::setGeometry(const ImageGeometry& g) {
  geometry_ = g;
  Modified();
}

void SegmentationNode::dimensions(int dims[3]) const { std::copy(dims_, dims_ + 3, dims); }

void SegmentationNode::setContent(std::vector<vtkSmartPointer<vtkImageData>> layers,
                                  std::vector<Segment> segments, const ImageGeometry& geometry) {
  if (layers.empty()) throw std::invalid_argument("segmentation needs at least one layer");
  int d[3];
  layers.front()->GetDimensions(d);
  for (auto& l : layers) {
    int e[3];
    l->GetDimensions(e);
    if (!std::equal(d, d + 3, e) || l->GetScalarType() != VTK_UNSIGNED_CHAR)
      throw std::invalid_argument("segmentation layers must be unsigned char on one grid");
    l->SetOrigin(0, 0, 0);
    l->SetSpacing(1, 1, 1);
  }
  for (auto& s : segments)
    if (s.layer < 0 || s.layer >= int(layers.size()))
      throw std::invalid_argument("segment '" + s.name + "' refers to a missing layer");
  std::copy(d, d + 3, dims_);
  layers_ = std::move(layers);
  segments_ = std::move(segments);
  geometry_ = geometry;
  nextSegmentNumber_ = int(segments_.size()) + 1;
  Modified();
}

const Segment* SegmentationNode::segment(const std::string& id) const {
  for (auto& s : segments_)
    if (s.id == id) return &s;
  return nullptr;
}

const Segment* SegmentationNode::segmentByName(const std::string& name) const {
  for (auto& s : segments_)
    if (s.name == name) return &s;
  return nullptr;
}

Segment* SegmentationNode::find(const std::string& id) {
  return const_cast<Segment*>(static_cast<const SegmentationNode*>(this)->segment(id));
}

int SegmentationNode::freeLabel(int layer) const {
  std::set<int> used;
  for (auto& s : segments_)
    if (s.layer == layer) used.insert(s.labelValue);
  int label = 1;
  while (used.count(label)) ++label;
  return label;
}

std::string SegmentationNode::addSegment(const std::string& name, const Color& color) {
  if (!hasGrid()) throw std::logic_error("segmentation '" + this->name() + "' has no grid");
  Segment s;
  do {
    s.id = "Segment_" + std::to_string(nextSegmentNumber_++);
  } while (segment(s.id));
  s.name = name;
  s.color = color;
  s.layer = 0;
  s.labelValue = freeLabel(0);
  if (s.labelValue > 255) {
    layers_.push_back(newLayer());
    s.layer = layerCount() - 1;
    s.labelValue = 1;
  }
  segments_.push_back(s);
  Modified();
  return s.id;
}

void SegmentationNode::removeSegment(const std::string& id) {
  Segment* s = find(id);
  if (!s) return;
  auto* p = static_cast<unsigned char*>(layers_[s->layer]->GetScalarPointer());
  const size_t n = layers_[s->layer]->GetNumberOfPoints();
  const unsigned char label = static_cast<unsigned char>(s->labelValue);
  for (size_t i = 0; i < n; ++i)
    if (p[i] == label) p[i] = 0;
  layers_[s->layer]->Modified();
  segments_.erase(segments_.begin() + (s - segments_.data()));
  Modified();
}

void SegmentationNode::setSegmentName(const std::string& id, const std::string& name) {
  if (Segment* s = find(id); s && s->name != name) {
    s->name = name;
    s->nameAutoGenerated = false;
    Modified();
  }
}

void SegmentationNode::setSegmentColor(const std::string& id, const Color& color) {
  if (Segment* s = find(id); s && s->color != color) {
    s->color = color;
    s->colorAutoGenerated = false;
    Modified();
  }
}

vtkSmartPointer<vtkImageData> SegmentationNode::segmentMask(const std::string& id) const {
  const Segment* s = segment(id);
  if (!s) return nullptr;
  auto mask = newLayer();
  auto* out = static_cast<unsigned char*>(mask->GetScalarPointer());
  auto* in = static_cast<const unsigned char*>(layers_[s->layer]->GetScalarPointer());
  const size_t n = mask->GetNumberOfPoints();
  const unsigned char label = static_cast<unsigned char>(s->labelValue);
  for (size_t i = 0; i < n; ++i) out[i] = in[i] == label;
  return mask;
}

namespace {
/// The mask's first component as bytes, nonzero = inside: an unsigned char
/// mask is read in place (a virtual call per voxel was most of the time of
/// setting a CT-sized mask), any other type is converted into `storage`.
const unsigned char* nonzeroBytes(vtkImageData* mask, std::vector<unsigned char>& storage) {
  vtkDataArray* a = mask->GetPointData()->GetScalars();
  if (!a) throw std::invalid_argument("the mask has no voxel data");
  if (a->GetDataType() == VTK_UNSIGNED_CHAR && a->GetNumberOfComponents() == 1)
    return static_cast<const unsigned char*>(a->GetVoidPointer(0));
  storage.resize(size_t(mask->GetNumberOfPoints()));
  for (size_t i = 0; i < storage.size(); ++i) storage[i] = a->GetComponent(vtkIdType(i), 0) != 0;
  return storage.data();
}
} // namespace

void SegmentationNode::setSegmentMask(const std::string& id, vtkImageData* mask) {
  Segment* s = find(id);
  if (!s) throw std::invalid_argument("no segment '" + id + "' in " + name());
  int md[3];
  mask->GetDimensions(md);
  if (!std::equal(md, md + 3, dims_)) throw std::invalid_argument("mask grid differs from segmentation grid");
  std::vector<unsigned char> converted;
  const unsigned char* m = nonzeroBytes(mask, converted);
  const size_t n = mask->GetNumberOfPoints();
  const unsigned char label = static_cast<unsigned char>(s->labelValue);

  auto overlaps = [&](int layerIndex) {
    auto* p = static_cast<const unsigned char*>(layers_[layerIndex]->GetScalarPointer());
    for (size_t i = 0; i < n; ++i)
      if (p[i] != 0 && p[i] != (layerIndex == s->layer ? label : 0) && m[i] != 0) return true;
    return false;
  };
  int target = s->layer;
  if (overlaps(target)) {
    // Keep other segments intact: move this one to a layer where it fits.
    target = -1;
    for (int l = 0; l < layerCount() && target < 0; ++l)
      if (l != s->layer && freeLabel(l) <= 255 && !overlaps(l)) target = l;
    if (target < 0) {
      layers_.push_back(newLayer());
      target = layerCount() - 1;
    }
  }
  // Clear the old voxels, then write the new ones.
  auto* old = static_cast<unsigned char*>(layers_[s->layer]->GetScalarPointer());
  for (size_t i = 0; i < n; ++i)
    if (old[i] == label) old[i] = 0;
  layers_[s->layer]->Modified();
  if (target != s->layer) {
    s->layer = target;
    s->labelValue = freeLabel(target);
  }
  auto* dst = static_cast<unsigned char*>(layers_[target]->GetScalarPointer());
  const unsigned char newLabel = static_cast<unsigned char>(s->labelValue);
  for (size_t i = 0; i < n; ++i)
    if (m[i] != 0) dst[i] = newLabel;
  layers_[target]->Modified();
  Modified();
}

size_t SegmentationNode::voxelCount(const std::string& id) const {
  const Segment* s = segment(id);
  if (!s) return 0;
  auto* p = static_cast<const unsigned char*>(layers_[s->layer]->GetScalarPointer());
  const size_t n = layers_[s->layer]->GetNumberOfPoints();
  const unsigned char label = static_cast<unsigned char>(s->labelValue);
  return static_cast<size_t>(std::count(p, p + n, label));
}

double SegmentationNode::volumeML(const std::string& id) const {
  const auto& sp = geometry_.spacing;
  return voxelCount(id) * sp[0] * sp[1] * sp[2] / 1000.0;
}

void SegmentationNode::writeProperties(nlohmann::json& out) const {
  DisplayableNode::writeProperties(out);
  out["origin"] = geometry_.origin;
  out["spacing"] = geometry_.spacing;
  out["direction"] = geometry_.direction;
  nlohmann::json segs = nlohmann::json::array();
  for (auto& s : segments_)
    segs.push_back({{"id", s.id}, {"name", s.name}, {"color", s.color}, {"labelValue", s.labelValue},
                    {"layer", s.layer}, {"tags", s.tags}});
  out["segments"] = segs;
}

void SegmentationNode::readProperties(const nlohmann::json& in) {
  ModifyScope batch(this);
  DisplayableNode::readProperties(in);
  geometry_.origin = in.value("origin", geometry_.origin);
  geometry_.spacing = in.value("spacing", geometry_.spacing);
  geometry_.direction = in.value("direction", geometry_.direction);
  // Segment list and voxels come from the .seg.nrrd file; the scene file's
  // copy only restores what that format cannot hold (tags).
  if (in.contains("segments")) {
    for (auto& js : in["segments"]) {
      if (Segment* s = find(js.value("id", std::string()))) s->tags = js.value("tags", s->tags);
    }
  }
  Modified();
}

} // namespace hepatica
