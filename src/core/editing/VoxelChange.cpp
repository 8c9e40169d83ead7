#include "editing/VoxelChange.h"

#include <algorithm>
#include <cstring>

#include <vtkImageData.h>

#include "scene/SegmentationNode.h"

namespace hepatica {

size_t VoxelChange::voxels() const {
  size_t n = 0;
  for (const Run& r : runs_) n += r.length;
  return n;
}

bool VoxelChange::write(Node& node, bool after) const {
  auto* seg = SegmentationNode::SafeDownCast(&node);
  if (!seg || !seg->hasGrid()) return false;
  int d[3];
  seg->dimensions(d);
  if (d[0] != dims_[0] || d[1] != dims_[1] || d[2] != dims_[2]) return false;
  for (const Run& r : runs_)
    if (r.layer >= seg->layerCount()) return false;
  if (runs_.empty()) return true;
  std::vector<bool> touched(seg->layerCount(), false);
  for (const Run& r : runs_) {
    auto* p = static_cast<unsigned char*>(seg->layer(r.layer)->GetScalarPointer());
    std::fill_n(p + r.start, r.length, after ? r.after : r.before);
    touched[r.layer] = true;
  }
  ModifyScope scope(seg);
  for (int l = 0; l < seg->layerCount(); ++l)
    if (touched[l]) seg->layer(l)->Modified();
  seg->Modified();
  return true;
}

VoxelChangeRecorder::VoxelChangeRecorder(SegmentationNode& node) : node_(&node) {
  int d[3];
  node.dimensions(d);
  dims_ = {d[0], d[1], d[2]};
  voxelCount_ = node.hasGrid() ? size_t(d[0]) * d[1] * d[2] : 0;
}

VoxelChangeRecorder::~VoxelChangeRecorder() = default;

SegmentationNode& VoxelChangeRecorder::node() const { return *node_; }

void VoxelChangeRecorder::saveChunk(uint64_t key, int layer, size_t index) {
  lastKey_ = key;
  if (size_t(layer) >= layers_.size()) layers_.resize(layer + 1);
  if (!layers_[layer]) layers_[layer] = node_->layer(layer);
  if (chunks_.count(key)) return;
  const size_t first = index & ~(kChunk - 1);
  const size_t n = std::min(kChunk, voxelCount_ - first);
  const size_t offset = pool_.size();
  pool_.resize(offset + kChunk);
  const auto* p = static_cast<const uint8_t*>(layers_[layer]->GetScalarPointer());
  std::memcpy(pool_.data() + offset, p + first, n);
  chunks_.emplace(key, offset);
}

std::shared_ptr<VoxelChange> VoxelChangeRecorder::finish() {
  std::vector<uint64_t> keys;
  keys.reserve(chunks_.size());
  for (const auto& kv : chunks_) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end()); // by layer, then raster order: runs come out sorted
  bool replaced = false;
  for (size_t l = 0; l < layers_.size(); ++l)
    replaced |= layers_[l] && (int(l) >= node_->layerCount() || node_->layer(int(l)) != layers_[l]);
  int d[3];
  node_->dimensions(d);
  replaced |= d[0] != dims_[0] || d[1] != dims_[1] || d[2] != dims_[2];

  std::vector<VoxelChange::Run> runs;
  if (!replaced) {
    for (uint64_t key : keys) {
      const int layer = int(key >> 48);
      const size_t first = size_t(key & ((uint64_t(1) << 48) - 1)) << kChunkBits;
      const size_t n = std::min(kChunk, voxelCount_ - first);
      const uint8_t* before = pool_.data() + chunks_[key];
      const auto* now = static_cast<const uint8_t*>(layers_[layer]->GetScalarPointer()) + first;
      for (size_t i = 0; i < n; ++i) {
        if (before[i] == now[i]) continue;
        VoxelChange::Run* last = runs.empty() ? nullptr : &runs.back();
        if (last && last->layer == layer && last->start + last->length == first + i && last->before == before[i] &&
            last->after == now[i] && last->length < UINT32_MAX) {
          ++last->length;
        } else {
          runs.push_back({first + i, 1, uint16_t(layer), before[i], now[i]});
        }
      }
    }
  }
  chunks_.clear();
  pool_ = {};
  layers_.clear();
  lastKey_ = ~uint64_t(0);
  if (runs.empty()) return nullptr;
  runs.shrink_to_fit();
  return std::make_shared<VoxelChange>(dims_, std::move(runs));
}

} // namespace hepatica
