#pragma once
// Helpers shared by the io tests: small synthetic volumes with oblique
// geometry, voxel comparison, and an IOError expectation that also checks
// that the message names the file.
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>

#include "TestData.h"
#include "io/IOCommon.h"
#include "scene/ImageGeometry.h"
#include "scene/VolumeNode.h"

namespace hepatica::test {

/// Rotation about (1,2,3) by 30 degrees, non-unit spacing, odd origin.
inline ImageGeometry obliqueGeometry() {
  const double a = 30.0 * M_PI / 180.0, n = std::sqrt(14.0);
  const double x = 1 / n, y = 2 / n, z = 3 / n, c = std::cos(a), s = std::sin(a), t = 1 - c;
  ImageGeometry g;
  g.direction = {{{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
                  {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
                  {t * x * z - s * y, t * y * z + s * x, t * z * z + c}}};
  g.spacing = {0.7, 1.3, 2.5};
  g.origin = {-12.5, 34.25, -100.125};
  return g;
}

inline vtkSmartPointer<vtkImageData> patternImage(int type, int nx = 6, int ny = 5, int nz = 4, int comps = 1) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(nx, ny, nz);
  img->AllocateScalars(type, comps);
  const vtkIdType n = img->GetNumberOfPoints();
  for (vtkIdType i = 0; i < n; ++i)
    for (int c = 0; c < comps; ++c) img->GetPointData()->GetScalars()->SetComponent(i, c, double((i * 7 + c * 3) % 120) - (type == VTK_UNSIGNED_CHAR || type == VTK_UNSIGNED_SHORT ? 0 : 40));
  return img;
}

inline vtkSmartPointer<VolumeNode> patternVolume(int type, const ImageGeometry& g = obliqueGeometry()) {
  auto v = vtkSmartPointer<VolumeNode>::New();
  v->setName("pattern");
  v->setImageData(patternImage(type), g);
  return v;
}

inline ::testing::AssertionResult sameVoxels(vtkImageData* a, vtkImageData* b) {
  int da[3], db[3];
  a->GetDimensions(da);
  b->GetDimensions(db);
  if (!std::equal(da, da + 3, db)) return ::testing::AssertionFailure() << "dimensions differ";
  if (a->GetScalarType() != b->GetScalarType())
    return ::testing::AssertionFailure() << "type " << a->GetScalarTypeAsString() << " vs " << b->GetScalarTypeAsString();
  if (a->GetNumberOfScalarComponents() != b->GetNumberOfScalarComponents()) return ::testing::AssertionFailure() << "components differ";
  const size_t bytes = size_t(a->GetNumberOfPoints()) * a->GetNumberOfScalarComponents() * a->GetScalarSize();
  if (std::memcmp(a->GetScalarPointer(), b->GetScalarPointer(), bytes) != 0) return ::testing::AssertionFailure() << "voxels differ";
  return ::testing::AssertionSuccess();
}

inline void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// `fn` must throw io::IOError whose message names `path` and contains `part`.
inline void expectIOError(const std::function<void()>& fn, const std::string& path, const std::string& part = {}) {
  try {
    fn();
    ADD_FAILURE() << "no IOError for " << path;
  } catch (const io::IOError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    if (!part.empty()) EXPECT_NE(what.find(part), std::string::npos) << "expected '" << part << "' in: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type for " << path << ": " << e.what();
  }
}

} // namespace hepatica::test
