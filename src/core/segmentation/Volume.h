#pragma once
// Plain typed voxel buffers for the segmentation stages: x fastest, then y,
// then z (the vtkImageData order), physical spacing in mm. Stages work on
// these instead of vtkImageData so the per-voxel loops stay simple and
// vectorisable; conversion to/from the scene happens once in the pipeline.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <vtkSmartPointer.h>

#include "util/HugePageAllocator.h"

class vtkImageData;

namespace hepatica {

class VolumeNode;

/// Voxel storage of a Volume: large buffers on huge pages (every stage
/// allocates VOI-sized volumes, and their page faults dominated the stage times).
template <class T>
using VoxelStorage = std::vector<T, HugePageAllocator<T>>;

template <class T>
struct Volume {
  int nx = 0, ny = 0, nz = 0;
  std::array<double, 3> spacing{1, 1, 1};
  VoxelStorage<T> data;

  Volume() = default;
  Volume(int x, int y, int z, std::array<double, 3> sp = {1, 1, 1}, T fill = T())
      : nx(x), ny(y), nz(z), spacing(sp), data(size_t(x) * size_t(y) * size_t(z), fill) {}

  size_t size() const { return data.size(); }
  size_t sliceSize() const { return size_t(nx) * size_t(ny); }
  size_t index(int x, int y, int z) const { return (size_t(z) * ny + y) * nx + x; }
  bool contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz;
  }
  T& at(int x, int y, int z) { return data[index(x, y, z)]; }
  const T& at(int x, int y, int z) const { return data[index(x, y, z)]; }
  T* slice(int z) { return data.data() + size_t(z) * sliceSize(); }
  const T* slice(int z) const { return data.data() + size_t(z) * sliceSize(); }
  template <class U>
  bool sameGrid(const Volume<U>& o) const { return nx == o.nx && ny == o.ny && nz == o.nz; }
};

using Mask = Volume<uint8_t>;

/// A half-open voxel box [lo, hi) (the volume of interest).
struct Box {
  std::array<int, 3> lo{0, 0, 0};
  std::array<int, 3> hi{0, 0, 0};
  int size(int axis) const { return hi[axis] - lo[axis]; }
  bool empty() const { return size(0) <= 0 || size(1) <= 0 || size(2) <= 0; }
  size_t voxels() const { return empty() ? 0 : size_t(size(0)) * size(1) * size(2); }
  template <class T>
  static Box whole(const Volume<T>& v) { return Box{{0, 0, 0}, {v.nx, v.ny, v.nz}}; }
};

template <class T>
Volume<T> crop(const Volume<T>& v, const Box& b) {
  Volume<T> out(b.size(0), b.size(1), b.size(2), v.spacing);
  for (int z = 0; z < out.nz; ++z)
    for (int y = 0; y < out.ny; ++y) {
      const T* src = &v.at(b.lo[0], b.lo[1] + y, b.lo[2] + z);
      std::copy(src, src + out.nx, &out.at(0, y, z));
    }
  return out;
}

/// Writes `part` (the size of `b`) into `whole` at the box.
template <class T>
void paste(const Volume<T>& part, const Box& b, Volume<T>& whole) {
  for (int z = 0; z < part.nz; ++z)
    for (int y = 0; y < part.ny; ++y) {
      const T* src = &part.at(0, y, z);
      std::copy(src, src + part.nx, &whole.at(b.lo[0], b.lo[1] + y, b.lo[2] + z));
    }
}

/// Any single-component scalar image -> float (voxel order kept).
Volume<float> volumeFromImage(vtkImageData* image, const std::array<double, 3>& spacing);
/// The CT of a volume node as float HU with the node's physical spacing.
Volume<float> volumeFromNode(const VolumeNode& node);
/// Nonzero -> 1.
Mask maskFromImage(vtkImageData* image, const std::array<double, 3>& spacing);
/// unsigned char image in voxel indices (origin 0, spacing 1), as the scene wants.
vtkSmartPointer<vtkImageData> imageFromMask(const Mask& mask);
vtkSmartPointer<vtkImageData> imageFromFloat(const Volume<float>& v);

/// Worker count: `requested` > 0 as given, else the hardware's (at least 1).
int resolveThreads(int requested);

/// Runs fn(i) for i in [begin, end) on `threads` threads, each taking a
/// contiguous block. Results are deterministic whenever fn(i) only writes
/// its own outputs. Exceptions from workers are rethrown on the caller.
void parallelFor(int begin, int end, int threads, const std::function<void(int)>& fn);

/// Voxel count of nonzero entries.
size_t countNonZero(const Mask& m);

} // namespace hepatica
