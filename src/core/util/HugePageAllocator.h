#pragma once
// Memory for large per-voxel buffers, backed by transparent huge pages where
// the OS offers them: on virtual machines the first-touch page faults of
// 4 KiB pages cost more than most voxel stages themselves (a zero-filled
// 48 MB buffer: 280 ms on 4 KiB pages, 4-90 ms on 2 MiB pages here;
// docs/segmentation.md, sixth round B).
#include <cstddef>
#include <new>

namespace hepatica {

/// Buffers of 2 MiB and more are 2 MiB-aligned and madvise'd MADV_HUGEPAGE;
/// smaller ones come from malloc. Throws std::bad_alloc.
void* allocateVoxelMemory(size_t bytes);
void freeVoxelMemory(void* p) noexcept;
/// Marks the whole 2 MiB pages inside [p, p + bytes) of memory allocated
/// elsewhere (e.g. a library's malloc) for huge pages; call it before the
/// memory is first touched. A hint only.
void adviseHugePages(void* p, size_t bytes) noexcept;

template <class T> struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U> HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocateVoxelMemory(n * sizeof(T)));
  }
  void deallocate(T* p, size_t) noexcept { freeVoxelMemory(p); }
  template <class U> bool operator==(const HugePageAllocator<U>&) const { return true; }
  template <class U> bool operator!=(const HugePageAllocator<U>&) const { return false; }
};

} // namespace hepatica
