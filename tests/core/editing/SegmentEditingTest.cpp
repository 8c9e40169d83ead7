// Brush, scissors and island operations on segmentation layers, against
// analytic volumes and areas.
#include <cmath>
#include <optional>

#include <gtest/gtest.h>
#include <vtkCallbackCommand.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include "editing/LabelRegion.h"
#include "editing/SegmentEditing.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"

using namespace hepatica;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Grid {
  int dims[3] = {64, 64, 48};
  ImageGeometry geometry;
  Grid(Vec3 spacing = {0.8, 0.8, 1.5}, Vec3 origin = {-25, -25, -35}) {
    geometry.spacing = spacing;
    geometry.origin = origin;
  }
};

struct Editing : ::testing::Test {
  vtkNew<Scene> scene;
  SegmentationNode* seg = nullptr;
  std::string id;
  void make(const Grid& g = {}) {
    seg = scene->addNew<SegmentationNode>("Seg");
    seg->setGrid(g.dims, g.geometry);
    id = seg->addSegment("Liver", {1, 0, 0});
  }
  Vec3 centreOf(int i, int j, int k) const { return seg->geometry().indexToPhysical({double(i), double(j), double(k)}); }
  unsigned char at(int i, int j, int k, int layer = 0) const {
    return *static_cast<unsigned char*>(seg->layer(layer)->GetScalarPointer(i, j, k));
  }
  // Every voxel of the segment, as LPS centres.
  std::vector<Vec3> voxels() const {
    std::vector<Vec3> out;
    int d[3];
    seg->dimensions(d);
    const Segment* s = seg->segment(id);
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i)
          if (at(i, j, k, s->layer) == s->labelValue) out.push_back(centreOf(i, j, k));
    return out;
  }
  double voxelVolume() const {
    const auto& s = seg->geometry().spacing;
    return s[0] * s[1] * s[2];
  }
};

double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
double dotv(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

int modifiedCount(SegmentationNode* node, const std::function<void()>& fn) {
  int count = 0;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetClientData(&count);
  cb->SetCallback([](vtkObject*, unsigned long, void* c, void*) { ++*static_cast<int*>(c); });
  const unsigned long tag = node->AddObserver(vtkCommand::ModifiedEvent, cb);
  fn();
  node->RemoveObserver(tag);
  return count;
}

} // namespace

TEST_F(Editing, SphereBrushHoldsTheBallVolume) {
  make();
  const Vec3 c{0.3, -0.2, 0.4};
  const double r = 8;
  EditResult res;
  EXPECT_EQ(modifiedCount(seg, [&] { res = paintBrush(*seg, id, c, r, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint); }), 1);
  const double analytic = 4.0 / 3.0 * kPi * r * r * r;
  const double painted = double(res.changed) * voxelVolume();
  EXPECT_NEAR(painted / analytic, 1.0, 0.03) << painted << " vs " << analytic;
  EXPECT_EQ(res.changed, seg->voxelCount(id));
  for (const Vec3& p : voxels()) EXPECT_LE(dist(p, c), r + 1e-9);
  // Every voxel centre in the ball was painted (no holes).
  size_t inside = 0;
  for (int k = 0; k < 48; ++k)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) inside += dist(centreOf(i, j, k), c) <= r;
  EXPECT_EQ(inside, res.changed);
  // The box bounds the change.
  EXPECT_EQ(res.box.voxels() > 0, true);
  std::printf("sphere r=%.1f mm: %zu voxels, %.1f mm^3 vs analytic %.1f mm^3\n", r, res.changed, painted, analytic);
}

TEST_F(Editing, DiscBrushPaintsOneAxialSliceWithTheDiscArea) {
  make();
  const int k = 20;
  const Vec3 c = centreOf(30, 31, k);
  const double r = 6;
  const EditResult res = paintBrush(*seg, id, c, r, BrushShape::Disc, {0, 0, 1}, EditAction::Paint);
  EXPECT_EQ(res.box.lo[2], k);
  EXPECT_EQ(res.box.hi[2], k + 1);
  const double area = double(res.changed) * 0.8 * 0.8;
  EXPECT_NEAR(area / (kPi * r * r), 1.0, 0.04) << area;
  // Painting again changes nothing and fires no event.
  EXPECT_EQ(modifiedCount(seg, [&] {
    EXPECT_EQ(paintBrush(*seg, id, c, r, BrushShape::Disc, {0, 0, 1}, EditAction::Paint).changed, 0u);
  }), 0);
}

TEST_F(Editing, DiscBrushOnAnObliquePlaneStaysOnTheSlab) {
  make(Grid({1, 1, 1}));
  const Vec3 n{1 / std::sqrt(3.0), 1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
  const Vec3 c = centreOf(32, 32, 24);
  const double r = 10;
  const EditResult res = paintBrush(*seg, id, c, r, BrushShape::Disc, n, EditAction::Paint);
  const double half = 0.5 * std::sqrt(3.0); // half a unit voxel's extent along (1,1,1)/sqrt(3)
  for (const Vec3& p : voxels()) {
    const Vec3 d{p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    const double off = dotv(d, n);
    EXPECT_LE(std::abs(off), half + 1e-6);
    EXPECT_LE(dotv(d, d) - off * off, r * r + 1e-6);
  }
  // Volume of the disc-shaped slab: pi r^2 times the voxel's extent along n.
  const double analytic = kPi * r * r * 2 * half;
  EXPECT_NEAR(double(res.changed) / analytic, 1.0, 0.05) << res.changed << " vs " << analytic;
}

TEST_F(Editing, StrokeFromOneDabToTheNextLeavesNoGap) {
  make();
  const Vec3 a{-10, 0, 0}, b{10, 0, 0};
  const double r = 4;
  const EditResult res = paintBrush(*seg, id, a, b, r, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  const double analytic = kPi * r * r * dist(a, b) + 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(double(res.changed) * voxelVolume() / analytic, 1.0, 0.04);
}

TEST_F(Editing, EraseClearsOnlyTheSegmentAndPaintRespectsOtherLayers) {
  make();
  const std::string other = seg->addSegment("Other", {0, 1, 0});
  const Vec3 c{0, 0, 0};
  paintBrush(*seg, other, c, 5, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  const size_t otherBefore = seg->voxelCount(other);
  // Erasing the (empty) liver leaves the other segment alone.
  EXPECT_EQ(paintBrush(*seg, id, c, 5, BrushShape::Sphere, {0, 0, 1}, EditAction::Erase).changed, 0u);
  EXPECT_EQ(seg->voxelCount(other), otherBefore);
  // Painting the liver on the shared layer takes those voxels over.
  paintBrush(*seg, id, c, 3, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  EXPECT_LT(seg->voxelCount(other), otherBefore);
  EXPECT_EQ(seg->voxelCount(other) + seg->voxelCount(id), otherBefore);
  // Erasing the liver clears exactly its voxels.
  const size_t liver = seg->voxelCount(id);
  EXPECT_EQ(paintBrush(*seg, id, c, 10, BrushShape::Sphere, {0, 0, 1}, EditAction::Erase).changed, liver);
  EXPECT_EQ(seg->voxelCount(id), 0u);
}

TEST_F(Editing, AxialPolygonInsideOutsideSliceAndAllSlices) {
  make();
  const int k = 10;
  const double z = centreOf(0, 0, k)[2];
  // A 16 x 12 mm rectangle on the axial plane through slice k.
  const std::vector<Vec3> rect{{-8, -6, z}, {8, -6, z}, {8, 6, z}, {-8, 6, z}};
  EditResult res = editPolygon(*seg, id, rect, {0, 0, 1}, PolygonRegion::Inside, PolygonExtent::Slice, EditAction::Paint);
  EXPECT_EQ(res.box.lo[2], k);
  EXPECT_EQ(res.box.hi[2], k + 1);
  // Voxel centres at -25 + 0.8 i: those in [-8, 8] x [-6, 6].
  auto countIn = [](double lo, double hi) {
    int n = 0;
    for (int i = 0; i < 64; ++i) n += (-25 + 0.8 * i >= lo && -25 + 0.8 * i <= hi);
    return n;
  };
  const size_t expected = size_t(countIn(-8, 8)) * countIn(-6, 6);
  EXPECT_NEAR(double(res.changed), double(expected), 0.05 * expected);
  // Outside on the slice: the rest of the slice.
  res = editPolygon(*seg, id, rect, {0, 0, 1}, PolygonRegion::Outside, PolygonExtent::Slice, EditAction::Paint);
  EXPECT_EQ(seg->voxelCount(id), 64u * 64u);
  // Erase inside through all slices: a hole through the whole slice.
  const size_t insideCount = size_t(64 * 64) - res.changed;
  res = editPolygon(*seg, id, rect, {0, 0, 1}, PolygonRegion::Inside, PolygonExtent::AllSlices, EditAction::Erase);
  EXPECT_EQ(res.changed, insideCount); // only slice k held voxels
  EXPECT_EQ(seg->voxelCount(id), 64u * 64u - insideCount);
  // Paint inside through all slices: a prism of nz slices.
  res = editPolygon(*seg, id, rect, {0, 0, 1}, PolygonRegion::Inside, PolygonExtent::AllSlices, EditAction::Paint);
  EXPECT_EQ(res.box.lo[2], 0);
  EXPECT_EQ(res.box.hi[2], 48);
  EXPECT_NEAR(double(seg->voxelCount(id)), double(64 * 64 - expected + 48 * expected), 0.05 * 48 * expected);
}

TEST_F(Editing, TrianglePolygonInAnObliquePlaneOnARotatedGrid) {
  Grid g({1, 1, 1}, {-30, -30, -20});
  // The grid's axes rotated by 30 degrees about z.
  const double a = kPi / 6;
  g.geometry.direction = {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}};
  make(g);
  // A plane tilted 40 degrees about x; a triangle on it.
  const double t = 40 * kPi / 180;
  const Vec3 n{0, -std::sin(t), std::cos(t)}, u{1, 0, 0}, v{0, std::cos(t), std::sin(t)};
  const Vec3 o = seg->geometry().indexToPhysical({32, 32, 20});
  auto onPlane = [&](double x, double y) {
    return Vec3{o[0] + x * u[0] + y * v[0], o[1] + x * u[1] + y * v[1], o[2] + x * u[2] + y * v[2]};
  };
  const std::vector<std::array<double, 2>> tri2{{-12, -8}, {14, -6}, {0, 13}};
  std::vector<Vec3> tri;
  for (auto& p : tri2) tri.push_back(onPlane(p[0], p[1]));
  const EditResult res = editPolygon(*seg, id, tri, n, PolygonRegion::Inside, PolygonExtent::Slice, EditAction::Paint);
  ASSERT_GT(res.changed, 0u);
  // Grid axes are rotated about z: the voxel's extent along n is its projection.
  const Mat3& D = seg->geometry().direction;
  double half = 0;
  for (int c = 0; c < 3; ++c) half += 0.5 * std::abs(D[0][c] * n[0] + D[1][c] * n[1] + D[2][c] * n[2]);
  auto insideTri = [&](double x, double y) {
    // Signed distance (mm) to each edge's line; the raster is exact to 0.2 mm.
    auto side = [&](const std::array<double, 2>& p, const std::array<double, 2>& q) {
      return ((q[0] - p[0]) * (y - p[1]) - (q[1] - p[1]) * (x - p[0])) / std::hypot(q[0] - p[0], q[1] - p[1]);
    };
    const double s0 = side(tri2[0], tri2[1]), s1 = side(tri2[1], tri2[2]), s2 = side(tri2[2], tri2[0]);
    return (s0 >= -0.2 && s1 >= -0.2 && s2 >= -0.2) || (s0 <= 0.2 && s1 <= 0.2 && s2 <= 0.2);
  };
  for (const Vec3& p : voxels()) {
    const Vec3 d{p[0] - o[0], p[1] - o[1], p[2] - o[2]};
    EXPECT_LE(std::abs(dotv(d, n)), half + 1e-6);
    EXPECT_TRUE(insideTri(dotv(d, u), dotv(d, v))) << dotv(d, u) << ", " << dotv(d, v);
  }
  const double area = 0.5 * std::abs((tri2[1][0] - tri2[0][0]) * (tri2[2][1] - tri2[0][1]) -
                                     (tri2[2][0] - tri2[0][0]) * (tri2[1][1] - tri2[0][1]));
  const double analytic = area * 2 * half; // unit voxels
  EXPECT_NEAR(double(res.changed) / analytic, 1.0, 0.06) << res.changed << " vs " << analytic;
}

TEST_F(Editing, IslandsAreFaceConnectedAndRemovable) {
  make();
  paintBrush(*seg, id, {-12, 0, 0}, 5, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint); // large
  paintBrush(*seg, id, {10, 0, 0}, 3, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);  // small
  // Two voxels touching only along an edge are two islands.
  auto* p = static_cast<unsigned char*>(seg->layer(0)->GetScalarPointer());
  const int label = seg->segment(id)->labelValue;
  auto set = [&](int i, int j, int k) { p[(size_t(k) * 64 + j) * 64 + i] = label; };
  set(5, 60, 40);
  set(6, 61, 40);
  seg->layer(0)->Modified();
  EXPECT_EQ(countIslands(*seg, id), 4);

  const size_t before = seg->voxelCount(id);
  std::array<int, 3> small{};
  ASSERT_TRUE(voxelAt(*seg, {10, 0, 0}, small));
  EditResult res = removeIsland(*seg, id, small);
  EXPECT_GT(res.changed, 50u);
  EXPECT_EQ(seg->voxelCount(id), before - res.changed);
  EXPECT_EQ(countIslands(*seg, id), 3);
  // A click outside the segment removes nothing.
  EXPECT_EQ(removeIsland(*seg, id, small).changed, 0u);

  res = keepLargestIsland(*seg, id);
  EXPECT_EQ(res.changed, 2u);
  EXPECT_EQ(countIslands(*seg, id), 1);
  std::array<int, 3> big{};
  ASSERT_TRUE(voxelAt(*seg, {-12, 0, 0}, big));
  EXPECT_EQ(at(big[0], big[1], big[2]), label);
}

TEST_F(Editing, OneUndoStepPerStrokeRestoresTheVoxels) {
  make();
  paintBrush(*seg, id, {0, 0, 0}, 4, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  const size_t before = seg->voxelCount(id);
  {
    UndoStep stroke(scene, "Paint");
    stroke.save(seg);
    for (int s = 0; s < 5; ++s)
      paintBrush(*seg, id, {double(s * 2), 5, 0}, {double(s * 2 + 2), 5, 0}, 3, BrushShape::Disc, {0, 0, 1},
                 EditAction::Paint);
  }
  const size_t after = seg->voxelCount(id);
  EXPECT_GT(after, before);
  EXPECT_EQ(scene->undoStack().size(), 1u);
  ASSERT_TRUE(scene->undoStack().undo());
  EXPECT_EQ(seg->voxelCount(id), before);
  ASSERT_TRUE(scene->undoStack().redo());
  EXPECT_EQ(seg->voxelCount(id), after);
}

TEST_F(Editing, BadInputIsRefusedClearly) {
  make();
  EXPECT_THROW(paintBrush(*seg, "nope", {0, 0, 0}, 3, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint),
               std::invalid_argument);
  EXPECT_THROW(paintBrush(*seg, id, {0, 0, 0}, 3, BrushShape::Disc, {0, 0, 0}, EditAction::Paint),
               std::invalid_argument);
  // A brush entirely outside the grid changes nothing.
  EXPECT_EQ(paintBrush(*seg, id, {500, 0, 0}, 3, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint).changed, 0u);
  EXPECT_EQ(editPolygon(*seg, id, {{0, 0, 0}, {1, 0, 0}}, {0, 0, 1}, PolygonRegion::Inside, PolygonExtent::Slice,
                        EditAction::Paint).changed, 0u);
}

TEST_F(Editing, ReplaceSegmentVoxelsWritesOnlyTheDifferenceAndSparesOtherSegments) {
  make();
  paintBrush(*seg, id, {0, 0, 0}, 6, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  const int label = seg->segment(id)->labelValue;
  Mask target(64, 64, 48, seg->geometry().spacing, 0);
  for (int k = 20; k < 28; ++k)
    for (int j = 30; j < 34; ++j)
      for (int i = 30; i < 34; ++i) target.at(i, j, k) = 1;
  size_t differ = 0, inTarget = 0;
  for (int k = 0; k < 48; ++k)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        differ += (at(i, j, k) == label) != (target.at(i, j, k) != 0);
        inTarget += target.at(i, j, k);
      }
  std::optional<EditResult> r;
  EXPECT_EQ(modifiedCount(seg, [&] { r = replaceSegmentVoxels(*seg, id, target); }), 1);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->changed, differ);
  EXPECT_EQ(seg->voxelCount(id), inTarget);
  EXPECT_EQ(at(31, 31, 24), label);
  // The same mask again changes nothing and fires nothing.
  EXPECT_EQ(modifiedCount(seg, [&] { r = replaceSegmentVoxels(*seg, id, target); }), 0);
  EXPECT_EQ(r->changed, 0u);
  // A mask over another segment of the layer: refused, nothing written.
  const std::string other = seg->addSegment("Vessel", {0, 0, 1});
  ASSERT_EQ(seg->segment(other)->layer, 0);
  paintBrush(*seg, other, centreOf(10, 10, 10), 2, BrushShape::Sphere, {0, 0, 1}, EditAction::Paint);
  target.at(10, 10, 10) = 1;
  const size_t vessel = seg->voxelCount(other);
  EXPECT_FALSE(replaceSegmentVoxels(*seg, id, target).has_value());
  EXPECT_EQ(seg->voxelCount(other), vessel);
  EXPECT_EQ(seg->voxelCount(id), inTarget);
  EXPECT_THROW(replaceSegmentVoxels(*seg, id, Mask(8, 8, 8, {1, 1, 1}, 0)), std::invalid_argument);
}

TEST(LabelRegion, CropHoldsTheLabelAndPlacesIt) {
  vtkNew<vtkImageData> img;
  img->SetDimensions(20, 10, 8);
  img->AllocateScalars(VTK_SHORT, 1);
  auto* p = static_cast<short*>(img->GetScalarPointer());
  std::fill(p, p + 20 * 10 * 8, short(0));
  p[(3 * 10 + 4) * 20 + 7] = 5;
  p[(5 * 10 + 6) * 20 + 9] = 5;
  p[(1 * 10 + 1) * 20 + 1] = 2;
  Box b = labelBounds(img, 5);
  EXPECT_EQ(b.lo, (std::array<int, 3>{7, 4, 3}));
  EXPECT_EQ(b.hi, (std::array<int, 3>{10, 7, 6}));
  EXPECT_EQ(labelBounds(img, 0).lo, (std::array<int, 3>{1, 1, 1}));
  EXPECT_TRUE(labelBounds(img, 9).empty());
  ImageGeometry g;
  g.origin = {10, 20, 30};
  g.spacing = {0.5, 2, 3};
  CroppedMask c = cropLabel(img, g, 5, 1);
  ASSERT_TRUE(c.mask);
  EXPECT_EQ(c.box.lo, (std::array<int, 3>{6, 3, 2}));
  EXPECT_EQ(c.geometry.origin, (Vec3{13, 26, 36}));
  int d[3];
  c.mask->GetDimensions(d);
  EXPECT_EQ(d[0] * d[1] * d[2], 5 * 5 * 5);
  EXPECT_EQ(*static_cast<unsigned char*>(c.mask->GetScalarPointer(7 - 6, 4 - 3, 3 - 2)), 1);
  EXPECT_FALSE(cropLabel(img, g, 9).mask);
}
