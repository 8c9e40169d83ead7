#pragma once
// The voxels an edit changed in a segmentation's layers, before and after,
// as an undo entry (UndoChange) whose size follows the edit, not the grid:
// a brush stroke on a 512x512x300 segmentation keeps a few kilobytes where
// a snapshot of the node keeps 78.6 MB.
//
// The change is a sparse run-length diff: runs of consecutive voxels (in
// raster order, on one layer) whose value before and after the edit are the
// same for the whole run. Undo writes the runs' old values, redo the new
// ones; voxels outside the runs are never touched.
//
// VoxelChangeRecorder builds one: the edit functions of SegmentEditing.h
// tell it which voxels they are about to write (it copies their 256-voxel
// chunk once, before the first write), and finish() compares those copies
// with the layers as the edit left them.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include <vtkSmartPointer.h>

#include "scene/UndoStack.h"

class vtkImageData;

namespace hepatica {

class SegmentationNode;

class VoxelChange : public UndoChange {
public:
  struct Run {
    uint64_t start = 0;  ///< raster index of the first voxel
    uint32_t length = 0;
    uint16_t layer = 0;
    uint8_t before = 0, after = 0;
  };
  VoxelChange(const std::array<int, 3>& dims, std::vector<Run> runs) : dims_(dims), runs_(std::move(runs)) {}

  bool revert(Node& node) const override { return write(node, false); }
  bool reapply(Node& node) const override { return write(node, true); }
  size_t byteSize() const override { return sizeof(*this) + runs_.capacity() * sizeof(Run); }

  const std::vector<Run>& runs() const { return runs_; }
  bool empty() const { return runs_.empty(); }
  /// Number of voxels that changed.
  size_t voxels() const;

private:
  /// False, writing nothing, unless `node` is a segmentation on this grid
  /// with every layer the runs name.
  bool write(Node& node, bool after) const;
  std::array<int, 3> dims_;
  std::vector<Run> runs_;
};

class VoxelChangeRecorder {
public:
  /// Records edits of `node`'s layers from now on.
  explicit VoxelChangeRecorder(SegmentationNode& node);
  ~VoxelChangeRecorder();

  /// Call before writing voxel `index` (raster order) of layer `layer`.
  void aboutToWrite(int layer, size_t index) {
    const uint64_t key = (uint64_t(layer) << 48) | (index >> kChunkBits);
    if (key != lastKey_) saveChunk(key, layer, index);
  }
  /// The change from the state at construction to the layers now; null when
  /// no voxel differs, or when a layer written to was replaced meanwhile
  /// (setContent, copyFrom: its old values are no longer comparable).
  /// The recorder then starts over from the current state.
  std::shared_ptr<VoxelChange> finish();
  /// Bytes of chunk copies held until finish().
  size_t pendingBytes() const { return pool_.capacity(); }
  SegmentationNode& node() const;

private:
  static constexpr int kChunkBits = 8;
  static constexpr size_t kChunk = size_t(1) << kChunkBits;
  void saveChunk(uint64_t key, int layer, size_t index);

  vtkSmartPointer<SegmentationNode> node_;
  std::array<int, 3> dims_{0, 0, 0};
  size_t voxelCount_ = 0;
  std::vector<vtkSmartPointer<vtkImageData>> layers_;  // as first written, by layer index
  std::unordered_map<uint64_t, size_t> chunks_;        // key -> offset in pool_
  std::vector<uint8_t> pool_;
  uint64_t lastKey_ = ~uint64_t(0);
};

} // namespace hepatica
