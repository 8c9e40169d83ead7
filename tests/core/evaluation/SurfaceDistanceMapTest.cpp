// Signed surface distances between balls with analytically known offsets.
#include <cmath>

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "evaluation/SurfaceDistanceMap.h"

using namespace hepatica;

namespace {

struct Ball {
  Vec3 centre;
  double radius;
};

// A label image of a ball (label value `label`) on a 0.8 x 0.8 x 1.2 mm grid.
vtkSmartPointer<vtkImageData> ballImage(const Ball& b, const ImageGeometry& g, int label = 1) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(70, 70, 50);
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(img->GetScalarPointer());
  for (int k = 0; k < 50; ++k)
    for (int j = 0; j < 70; ++j)
      for (int i = 0; i < 70; ++i) {
        const Vec3 x = g.indexToPhysical({double(i), double(j), double(k)});
        const double dx = x[0] - b.centre[0], dy = x[1] - b.centre[1], dz = x[2] - b.centre[2];
        *p++ = dx * dx + dy * dy + dz * dz <= b.radius * b.radius ? label : 0;
      }
  return img;
}

ImageGeometry grid() {
  ImageGeometry g;
  g.spacing = {0.8, 0.8, 1.2};
  g.origin = {-28, -28, -30};
  return g;
}

vtkDataArray* distances(const SurfaceDistanceMap& m) {
  return m.surface->GetPointData()->GetArray(kSignedDistanceArray);
}

} // namespace

TEST(SurfaceDistanceMap, SmallerConcentricBallIsInsideByTheRadiusDifference) {
  const ImageGeometry g = grid();
  auto seg = ballImage({{0, 0, 0}, 12}, g), ref = ballImage({{0, 0, 0}, 15}, g, 3);
  const SurfaceDistanceMap m = surfaceDistanceMap(seg, g, 0, ref, g, 3);
  vtkDataArray* d = distances(m);
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->GetNumberOfTuples(), m.surface->GetNumberOfPoints());
  ASSERT_GT(m.surface->GetNumberOfPoints(), 500);
  double sum = 0;
  for (vtkIdType i = 0; i < d->GetNumberOfTuples(); ++i) {
    // Each ball's voxelisation is exact to half a voxel (0.6 mm along z).
    EXPECT_NEAR(d->GetTuple1(i), -3.0, 0.7) << i;
    sum += d->GetTuple1(i);
  }
  const double mean = sum / d->GetNumberOfTuples();
  EXPECT_NEAR(mean, -3.0, 0.2);
  EXPECT_NEAR(m.meanAbsolute, 3.0, 0.2);
  EXPECT_LT(m.maximum, 0);
  std::printf("concentric r=12 vs 15: mean signed %.3f mm (analytic -3), range [%.3f, %.3f]\n", mean, m.minimum,
              m.maximum);

  // The other way round: outside by +3 mm.
  const SurfaceDistanceMap out = surfaceDistanceMap(ref, g, 3, seg, g, 1);
  EXPECT_NEAR(out.meanAbsolute, 3.0, 0.2);
  EXPECT_GT(out.minimum, 0);
}

TEST(SurfaceDistanceMap, ShiftedBallHasItsLargestErrorAtThePoles) {
  const ImageGeometry g = grid();
  const double shift = 4;
  auto seg = ballImage({{shift, 0, 0}, 12}, g), ref = ballImage({{0, 0, 0}, 12}, g);
  const SurfaceDistanceMap m = surfaceDistanceMap(seg, g, 1, ref, g, 1);
  // Analytically the signed distance of a point on the shifted sphere is
  // |p| - 12: +4 at the +x pole, -4 at the -x pole.
  EXPECT_NEAR(m.maximum, shift, 0.5);
  EXPECT_NEAR(m.minimum, -shift, 0.5);
  EXPECT_NEAR(std::abs(m.largestError), shift, 0.5);
  EXPECT_NEAR(std::abs(m.largestErrorPoint[0] - shift), 12, 1.5); // at a pole of the x axis
  EXPECT_LT(std::abs(m.largestErrorPoint[1]), 3);
  EXPECT_LT(std::abs(m.largestErrorPoint[2]), 3);
  vtkDataArray* d = distances(m);
  for (vtkIdType i = 0; i < m.surface->GetNumberOfPoints(); i += 7) {
    double p[3];
    m.surface->GetPoint(i, p);
    const double analytic = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 12;
    EXPECT_NEAR(d->GetTuple1(i), analytic, 0.7) << p[0] << " " << p[1] << " " << p[2];
  }
}

TEST(SurfaceDistanceMap, DifferentGridsMeetInLPS) {
  ImageGeometry g = grid(), h = grid();
  h.origin = {-27.6, -28.4, -29.4}; // half-voxel offsets: another grid
  auto seg = ballImage({{0, 0, 0}, 10}, g), ref = ballImage({{0, 0, 0}, 10}, h);
  const SurfaceDistanceMap m = surfaceDistanceMap(seg, g, 1, ref, h, 1);
  EXPECT_LT(m.meanAbsolute, 0.3);
}

TEST(SurfaceDistanceMap, EmptyMasksAreNamed) {
  const ImageGeometry g = grid();
  auto ball = ballImage({{0, 0, 0}, 10}, g), empty = ballImage({{500, 0, 0}, 1}, g);
  try {
    surfaceDistanceMap(empty, g, 1, ball, g, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("segmentation"), std::string::npos) << e.what();
  }
  try {
    surfaceDistanceMap(ball, g, 1, ball, g, 7);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reference"), std::string::npos) << e.what();
  }
}
