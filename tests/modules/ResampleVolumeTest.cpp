#include <cmath>

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>

#include "image/ResampleVolume.h"
#include "util/Progress.h"

using namespace hepatica;

namespace {

// A value that linear interpolation reproduces exactly.
double field(const Vec3& p) { return 2.0 * p[0] + 3.0 * p[1] - p[2] + 100.0; }

ImageGeometry obliqueGeometry() {
  ImageGeometry g;
  g.origin = {10, -20, 30};
  g.spacing = {1.5, 2.0, 2.5};
  const double a = 30.0 * M_PI / 180.0, b = 20.0 * M_PI / 180.0;
  // Rotation about z by a, then about x by b (columns are the axes).
  Mat3 rz{{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}};
  Mat3 rx{{{1, 0, 0}, {0, std::cos(b), -std::sin(b)}, {0, std::sin(b), std::cos(b)}}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      g.direction[r][c] = 0;
      for (int k = 0; k < 3; ++k) g.direction[r][c] += rx[r][k] * rz[k][c];
    }
  return g;
}

vtkSmartPointer<vtkImageData> makeImage(const int dims[3], const ImageGeometry& g) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(dims[0], dims[1], dims[2]);
  image->AllocateScalars(VTK_FLOAT, 1);
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        image->SetScalarComponentFromDouble(i, j, k, 0, field(g.indexToPhysical({double(i), double(j), double(k)})));
  return image;
}

bool inside(const Vec3& ijk, const int dims[3]) {
  for (int a = 0; a < 3; ++a)
    if (ijk[a] < -1e-9 || ijk[a] > dims[a] - 1 + 1e-9) return false;
  return true;
}

struct ResampleTest : ::testing::Test {
  int dims[3] = {20, 16, 12};
  ImageGeometry geometry = obliqueGeometry();
  vtkSmartPointer<vtkImageData> image = makeImage(dims, geometry);
};

} // namespace

TEST_F(ResampleTest, KeepsPhysicalExtentAndObliqueGeometry) {
  ResampledImage out = resampleVolume(image, geometry, {1.0, 1.0, 1.0}, Interpolation::Linear);
  int nd[3];
  out.image->GetDimensions(nd);
  EXPECT_EQ(nd[0], 30);
  EXPECT_EQ(nd[1], 32);
  EXPECT_EQ(nd[2], 30);
  EXPECT_EQ(out.image->GetScalarType(), VTK_FLOAT);
  EXPECT_DOUBLE_EQ(out.image->GetOrigin()[0], 0.0); // voxel-index image
  EXPECT_DOUBLE_EQ(out.image->GetSpacing()[2], 1.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.geometry.direction[r][c], geometry.direction[r][c], 1e-12);
  EXPECT_EQ(out.geometry.spacing, (Vec3{1.0, 1.0, 1.0}));
  // The voxel box (centres +- half a voxel) has the same corners.
  Vec3 cornerIn = geometry.indexToPhysical({-0.5, -0.5, -0.5});
  Vec3 cornerOut = out.geometry.indexToPhysical({-0.5, -0.5, -0.5});
  Vec3 farIn = geometry.indexToPhysical({dims[0] - 0.5, dims[1] - 0.5, dims[2] - 0.5});
  Vec3 farOut = out.geometry.indexToPhysical({nd[0] - 0.5, nd[1] - 0.5, nd[2] - 0.5});
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(cornerIn[a], cornerOut[a], 1e-9);
    EXPECT_NEAR(farIn[a], farOut[a], 1e-9);
  }
}

TEST_F(ResampleTest, LinearValuesMatchAtPhysicalPoints) {
  ResampledImage out = resampleVolume(image, geometry, {0.8, 1.3, 1.7}, Interpolation::Linear);
  int nd[3];
  out.image->GetDimensions(nd);
  int checked = 0;
  for (int k = 0; k < nd[2]; k += 3)
    for (int j = 0; j < nd[1]; j += 3)
      for (int i = 0; i < nd[0]; i += 3) {
        Vec3 p = out.geometry.indexToPhysical({double(i), double(j), double(k)});
        if (!inside(geometry.physicalToIndex(p), dims)) continue; // border: clamped, not linear
        EXPECT_NEAR(out.image->GetScalarComponentAsDouble(i, j, k, 0), field(p), 1e-3) << i << "," << j << "," << k;
        ++checked;
      }
  EXPECT_GT(checked, 100);
}

TEST_F(ResampleTest, NearestAndCubicKeepInputValues) {
  ResampledImage nearest = resampleVolume(image, geometry, {0.7, 0.9, 1.1}, Interpolation::Nearest);
  int nd[3];
  nearest.image->GetDimensions(nd);
  const int j = nd[1] / 2, k = nd[2] / 2;
  for (int i = 0; i < nd[0]; i += 4) {
    Vec3 p = nearest.geometry.indexToPhysical({double(i), double(j), double(k)});
    Vec3 ijk = geometry.physicalToIndex(p);
    int n[3];
    for (int a = 0; a < 3; ++a) n[a] = std::clamp(int(std::lround(ijk[a])), 0, dims[a] - 1);
    EXPECT_NEAR(nearest.image->GetScalarComponentAsDouble(i, j, k, 0),
                image->GetScalarComponentAsDouble(n[0], n[1], n[2], 0), 1e-4);
  }
  // Cubic reproduces a linear field too (away from the border).
  ResampledImage cubic = resampleVolume(image, geometry, {1.0, 1.0, 1.0}, Interpolation::Cubic);
  Vec3 centre = cubic.geometry.indexToPhysical({15, 16, 15});
  EXPECT_NEAR(cubic.image->GetScalarComponentAsDouble(15, 16, 15, 0), field(centre), 1e-2);
}

TEST_F(ResampleTest, CancelledBeforeStartThrows) {
  Progress progress;
  progress.cancel();
  EXPECT_THROW(resampleVolume(image, geometry, {1, 1, 1}, Interpolation::Linear, progress), Cancelled);
}

TEST_F(ResampleTest, CancelDuringResampleThrowsAndReportsProgress) {
  Progress* self = nullptr;
  int reports = 0;
  Progress progress([&](double, const std::string&) {
    ++reports;
    self->cancel(); // as the Cancel button would, from the first report on
  });
  self = &progress;
  EXPECT_THROW(resampleVolume(image, geometry, {0.5, 0.5, 0.5}, Interpolation::Linear, progress), Cancelled);
  EXPECT_GE(reports, 1);
}

TEST_F(ResampleTest, ProgressReachesOne) {
  double last = 0;
  Progress progress([&](double f, const std::string&) { last = f; });
  resampleVolume(image, geometry, {2, 2, 2}, Interpolation::Linear, progress);
  EXPECT_DOUBLE_EQ(last, 1.0);
}

TEST_F(ResampleTest, RejectsBadInput) {
  EXPECT_THROW(resampleVolume(image, geometry, {0, 1, 1}, Interpolation::Linear), std::invalid_argument);
  vtkNew<vtkImageData> empty;
  EXPECT_THROW(resampleVolume(empty, geometry, {1, 1, 1}, Interpolation::Linear), std::invalid_argument);
}
