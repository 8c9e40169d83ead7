#pragma once
// Exact Euclidean distance transform on anisotropic voxel grids
// (Felzenszwalb & Huttenlocher, "Distance transforms of sampled functions",
// Theory of Computing 2012): one 1D lower envelope of parabolas per grid line
// and axis, so the cost is linear in the voxel count and the result is the
// exact minimum over all feature voxels of sum_c (s_c * d_c)^2.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <thread>
#include <vector>

#include "scene/ImageGeometry.h"
#include "util/HugePageAllocator.h"

namespace hepatica {

/// Runs fn(lo, hi) on `threads` contiguous chunks of [begin, end), the first
/// on the calling thread. Callers write disjoint outputs per index, so
/// results do not depend on the split. Rethrows a worker's exception.
template <class F> void parallelFor(int begin, int end, int threads, F&& fn) {
  const int n = end - begin;
  if (n <= 0) return;
  const int t = std::max(1, std::min(threads, n));
  if (t == 1) {
    fn(begin, end);
    return;
  }
  std::vector<std::thread> workers;
  std::vector<std::exception_ptr> errors(t);
  auto chunk = [&](int c) { return begin + int((long long)n * c / t); };
  for (int c = 1; c < t; ++c)
    workers.emplace_back([&, c] {
      try {
        fn(chunk(c), chunk(c + 1));
      } catch (...) {
        errors[c] = std::current_exception();
      }
    });
  try {
    fn(chunk(0), chunk(1));
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& w : workers) w.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

using VoxelBuffer = std::vector<double, HugePageAllocator<double>>;
using ByteMask = std::vector<std::uint8_t, HugePageAllocator<std::uint8_t>>;

/// Squared distance [mm^2] from the centre of every voxel of an n[0] x n[1] x
/// n[2] grid (i fastest) to the centre of the nearest nonzero voxel of
/// `features`; +inf everywhere when there is none. `out` is resized.
void squaredDistanceTransform(const ByteMask& features, const std::array<int, 3>& n,
                              const Vec3& spacing, int threads, VoxelBuffer& out);

} // namespace hepatica
