#include <cmath>

#include <gtest/gtest.h>
#include <vtkFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkImageCast.h>
#include <vtkImageConstantPad.h>
#include <vtkImageData.h>
#include <vtkImageGaussianSmooth.h>
#include <vtkMassProperties.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include "mesh/LabelSurface.h"
#include "mesh/MeshTopology.h"

using namespace hepatica;

namespace {
// A ball of radius r mm on a grid with the given geometry.
vtkSmartPointer<vtkImageData> ballMask(const ImageGeometry& g, int n, const Vec3& centre, double r) {
  auto m = vtkSmartPointer<vtkImageData>::New();
  m->SetDimensions(n, n, n);
  m->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(m->GetScalarPointer());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        Vec3 x = g.indexToPhysical({double(i), double(j), double(k)});
        double d2 = 0;
        for (int a = 0; a < 3; ++a) d2 += (x[a] - centre[a]) * (x[a] - centre[a]);
        *p++ = d2 <= r * r ? 3 : 0; // any nonzero label value is inside
      }
  return m;
}

double signedVolume(vtkPolyData* mesh) {
  // Divergence theorem: positive when the triangles face outward.
  double v = 0;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c) {
    vtkCell* cell = mesh->GetCell(c);
    double a[3], b[3], d[3];
    mesh->GetPoint(cell->GetPointId(0), a);
    mesh->GetPoint(cell->GetPointId(1), b);
    mesh->GetPoint(cell->GetPointId(2), d);
    v += (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) + a[2] * (b[0] * d[1] - b[1] * d[0])) / 6.0;
  }
  return v;
}
} // namespace

TEST(LabelSurface, BallGivesAClosedOutwardSurfaceOfTheRightVolume) {
  ImageGeometry g;
  g.spacing = {0.8, 0.8, 2.0};
  g.origin = {-20, -20, -50};
  g.direction = {{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; // a flipped axis: IJK->LPS has negative determinant
  const Vec3 centre = g.indexToPhysical({25, 25, 25});
  const double r = 15;
  auto mask = ballMask(g, 50, centre, r);
  auto surface = surfaceFromMask(mask, g);
  MeshTopology t = analyzeTopology(surface);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus(), 0);
  EXPECT_EQ(t.components, 1u);
  const double expected = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_GT(signedVolume(surface), 0.0) << "triangles must face outward";
  EXPECT_NEAR(std::abs(signedVolume(surface)), expected, 0.04 * expected);
  double b[6];
  surface->GetBounds(b);
  EXPECT_NEAR(0.5 * (b[0] + b[1]), centre[0], 0.5);
  EXPECT_NEAR(0.5 * (b[4] + b[5]), centre[2], 1.0);
}

TEST(LabelSurface, ClosesAtTheImageBorderAndDecimates) {
  ImageGeometry g;
  auto mask = ballMask(g, 30, {15, 15, 29}, 10); // cut by the top face of the grid
  LabelSurfaceOptions options;
  options.targetVertices = 300;
  auto surface = surfaceFromMask(mask, g, options);
  EXPECT_TRUE(analyzeTopology(surface).closed());
  EXPECT_LE(surface->GetNumberOfPoints(), 330);
  EXPECT_GT(surface->GetNumberOfPoints(), 200);
}

TEST(LabelSurface, EmptyMaskGivesEmptySurface) {
  vtkNew<vtkImageData> m;
  m->SetDimensions(5, 5, 5);
  m->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  std::fill_n(static_cast<unsigned char*>(m->GetScalarPointer()), 125, 0);
  EXPECT_EQ(surfaceFromMask(m, ImageGeometry{})->GetNumberOfPoints(), 0);
}

namespace {
// The field as the first version built it: the whole image cast to float,
// padded by two voxels, binarised and smoothed, then the iso-surface.
vtkSmartPointer<vtkPolyData> wholeImageIsoSurface(vtkImageData* mask, double sigma) {
  vtkNew<vtkImageCast> cast;
  cast->SetInputData(mask);
  cast->SetOutputScalarTypeToFloat();
  vtkNew<vtkImageConstantPad> pad;
  pad->SetInputConnection(cast->GetOutputPort());
  int e[6];
  mask->GetExtent(e);
  pad->SetOutputWholeExtent(e[0] - 2, e[1] + 2, e[2] - 2, e[3] + 2, e[4] - 2, e[5] + 2);
  pad->Update();
  vtkSmartPointer<vtkImageData> field = pad->GetOutput();
  auto* f = static_cast<float*>(field->GetScalarPointer());
  for (vtkIdType i = 0; i < field->GetNumberOfPoints(); ++i) f[i] = f[i] != 0.0f ? 1.0f : 0.0f;
  vtkNew<vtkImageGaussianSmooth> smooth;
  smooth->SetInputData(field);
  smooth->SetStandardDeviations(sigma, sigma, sigma);
  smooth->SetRadiusFactors(2.5, 2.5, 2.5);
  smooth->Update();
  vtkNew<vtkFlyingEdges3D> iso;
  iso->SetInputData(smooth->GetOutput());
  iso->SetValue(0, 0.5);
  iso->ComputeNormalsOff();
  iso->ComputeGradientsOff();
  iso->ComputeScalarsOff();
  iso->Update();
  return iso->GetOutput();
}

void expectSameMesh(vtkPolyData* a, vtkPolyData* b) {
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  ASSERT_EQ(a->GetNumberOfCells(), b->GetNumberOfCells());
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i) {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    ASSERT_TRUE(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) << "point " << i;
  }
  vtkNew<vtkIdList> ca, cb;
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c) {
    a->GetCellPoints(c, ca);
    b->GetCellPoints(c, cb);
    ASSERT_EQ(ca->GetNumberOfIds(), cb->GetNumberOfIds());
    for (vtkIdType k = 0; k < ca->GetNumberOfIds(); ++k) ASSERT_EQ(ca->GetId(k), cb->GetId(k)) << "cell " << c;
  }
}
} // namespace

// surfaceFromMask smooths only the object's box (plus twice the kernel radius):
// the iso-surface must be exactly the one of the whole padded image, for an
// object far from the border, one cut by it, another label type and sigma.
TEST(LabelSurface, BoxAroundTheObjectGivesTheWholeImageSurfaceExactly) {
  ImageGeometry g;
  struct Case { int n; Vec3 centre; double r, sigma; int type; };
  for (const Case& c : {Case{60, {20, 24, 30}, 8, 0.8, VTK_UNSIGNED_CHAR}, Case{40, {20, 20, 38}, 9, 0.8, VTK_UNSIGNED_CHAR},
                        Case{50, {30, 12, 20}, 7, 1.5, VTK_UNSIGNED_CHAR}, Case{40, {3, 20, 20}, 8, 0.8, VTK_SHORT}}) {
    SCOPED_TRACE(c.n);
    vtkSmartPointer<vtkImageData> mask = ballMask(g, c.n, c.centre, c.r);
    if (c.type != VTK_UNSIGNED_CHAR) {
      vtkNew<vtkImageCast> cast;
      cast->SetInputData(mask);
      cast->SetOutputScalarType(c.type);
      cast->Update();
      mask = cast->GetOutput();
    }
    LabelSurfaceOptions o;
    o.maskSmoothingVoxels = c.sigma;
    o.smoothingIterations = 0;
    o.computeNormals = false;
    vtkSmartPointer<vtkPolyData> surface = surfaceFromMask(mask, g, o);
    EXPECT_GT(surface->GetNumberOfPoints(), 100);
    expectSameMesh(surface, wholeImageIsoSurface(mask, c.sigma));
  }
}
