#include "segmentation/Volume.h"

#include <algorithm>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include "scene/VolumeNode.h"

namespace hepatica {

Volume<float> volumeFromImage(vtkImageData* image, const std::array<double, 3>& spacing) {
  if (!image || !image->GetPointData() || !image->GetPointData()->GetScalars())
    throw std::invalid_argument("volume has no image data");
  int d[3];
  image->GetDimensions(d);
  vtkDataArray* s = image->GetPointData()->GetScalars();
  if (s->GetNumberOfComponents() != 1)
    throw std::invalid_argument("volume must have one scalar component (a CT), it has " +
                                std::to_string(s->GetNumberOfComponents()));
  // Filled straight from the image: zero-filling the (CT-sized) buffer first
  // would write it twice.
  Volume<float> v;
  v.nx = d[0], v.ny = d[1], v.nz = d[2];
  v.spacing = spacing;
  const vtkIdType n = vtkIdType(d[0]) * d[1] * d[2];
  switch (s->GetDataType()) {
  case VTK_SHORT: {
    auto* p = static_cast<const short*>(s->GetVoidPointer(0));
    v.data.assign(p, p + n);
    break;
  }
  case VTK_FLOAT: {
    auto* p = static_cast<const float*>(s->GetVoidPointer(0));
    v.data.assign(p, p + n);
    break;
  }
  default:
    v.data.resize(size_t(n));
    for (vtkIdType i = 0; i < n; ++i) v.data[i] = static_cast<float>(s->GetComponent(i, 0));
  }
  return v;
}

Volume<float> volumeFromNode(const VolumeNode& node) {
  const auto& sp = node.geometry().spacing;
  return volumeFromImage(node.imageData(), {sp[0], sp[1], sp[2]});
}

Mask maskFromImage(vtkImageData* image, const std::array<double, 3>& spacing) {
  Volume<float> f = volumeFromImage(image, spacing);
  Mask m(f.nx, f.ny, f.nz, spacing);
  for (size_t i = 0; i < f.size(); ++i) m.data[i] = f.data[i] != 0.f ? 1 : 0;
  return m;
}

vtkSmartPointer<vtkImageData> imageFromMask(const Mask& mask) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(mask.nx, mask.ny, mask.nz);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  adviseHugePages(img->GetScalarPointer(), mask.size());
  std::copy(mask.data.begin(), mask.data.end(), static_cast<uint8_t*>(img->GetScalarPointer()));
  return img;
}

vtkSmartPointer<vtkImageData> imageFromFloat(const Volume<float>& v) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(v.nx, v.ny, v.nz);
  img->AllocateScalars(VTK_FLOAT, 1);
  adviseHugePages(img->GetScalarPointer(), v.size() * sizeof(float));
  std::copy(v.data.begin(), v.data.end(), static_cast<float*>(img->GetScalarPointer()));
  return img;
}

int resolveThreads(int requested) {
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

void parallelFor(int begin, int end, int threads, const std::function<void(int)>& fn) {
  const int n = end - begin;
  if (n <= 0) return;
  threads = std::clamp(resolveThreads(threads), 1, n);
  if (threads == 1) {
    for (int i = begin; i < end; ++i) fn(i);
    return;
  }
  std::exception_ptr error;
  std::mutex m;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    const int b = begin + int(int64_t(n) * t / threads), e = begin + int(int64_t(n) * (t + 1) / threads);
    pool.emplace_back([&, b, e] {
      try {
        for (int i = b; i < e; ++i) fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

size_t countNonZero(const Mask& m) {
  return size_t(std::count_if(m.data.begin(), m.data.end(), [](uint8_t v) { return v != 0; }));
}

} // namespace hepatica
