#include "phantom/LiverShape.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <vtkFeatureEdges.h>
#include <vtkImageStencilData.h>
#include <vtkPolyDataToImageStencil.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkReverseSense.h>
#include <vtkTriangleFilter.h>

#include "phantom/PhantomLayout.h"

namespace hepatica::phantom {

namespace {

/// Lobes of the procedural liver in the body frame. Sizes give ~1500 ml
/// after the dome and wall cuts (see docs/phantom.md).
ImplicitPtr proceduralLobes(std::mt19937_64& rng) {
  auto j = [&](double s) { return s * uniform(rng, -1.0, 1.0); };
  // Right lobe: the bulk, filling the right hypochondrium up to the dome.
  auto right = makeEllipsoid({-62 + j(3), 8 + j(3), -2 + j(3)}, {63 + j(2), 78 + j(3), 92 + j(3)},
                             rotationZYX(-12 + j(4), 10 + j(3), 0));
  // Medial segment (IV) in front, bridging to the left lobe.
  auto medial = makeEllipsoid({-18 + j(3), -30 + j(2), 14 + j(3)}, {48, 38 + j(2), 50 + j(2)},
                              rotationZYX(10, 0, 0));
  // Left lobe: a wedge thinning towards the patient's left, anterior to the stomach.
  auto left = makeTaperedEllipsoid({30 + j(3), -38 + j(2), 32 + j(2)}, {62 + j(3), 31, 27}, 0.6,
                                   rotationZYX(18 + j(4), 12, 0));
  // Caudate lobe: posterior, beside the vena cava.
  auto caudate = makeEllipsoid({-8, 24 + j(2), 16 + j(3)}, {16, 17, 30}, rotationZYX(0, 0, 0));
  // Inferior tip of the right lobe (Riedel-like extension).
  auto tip = makeEllipsoid({-78 + j(3), -8, -46 + j(4)}, {34, 38, 42}, rotationZYX(0, -15, 0));
  return makeSmoothUnion({right, medial, left, caudate, tip}, 18.0);
}

Box tightBox(const Lattice& l) {
  Box b{{1e9, 1e9, 1e9}, {-1e9, -1e9, -1e9}};
  const auto& n = l.dims();
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        if (l.values()[(size_t(k) * n[1] + j) * n[0] + i] < 0) {
          const Vec3 p = l.position(i, j, k);
          for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], p[a]);
            b.hi[a] = std::max(b.hi[a], p[a]);
          }
        }
  return b.inflated(l.spacing());
}

double latticeVolumeML(const Lattice& l) {
  size_t n = 0;
  for (float v : l.values()) n += v < 0;
  return double(n) * l.spacing() * l.spacing() * l.spacing() / 1000.0;
}

void fillHints(LiverModel& m) {
  const Box& b = m.box;
  m.rightLobe = deepPointNear(m.sdf, {{b.lo[0], b.lo[1], b.lo[2]}, {-45, b.hi[1], b.hi[2]}}, {-65, 5, 0}, 0.3);
  m.leftLobe = deepPointNear(m.sdf, {{18, b.lo[1], b.lo[2]}, {b.hi[0], b.hi[1], b.hi[2]}}, {30, -40, 30}, 0.3);
  m.hilum = deepPointNear(m.sdf, b, {-20, 0, -28}, 1.0, 14.0);
}

} // namespace

LiverModel makeProceduralLiver(uint64_t seed) {
  std::mt19937_64 rng(mixSeed(seed, 101));
  const ImplicitPtr lobes = proceduralLobes(rng);
  const FourierNoise coarse(rng, 8, 60.0, 140.0, 3.0), fine(rng, 6, 25.0, 45.0, 0.8);
  LiverModel m;
  // Generous box: the left lobe's tip may reach far to the patient's left.
  m.sdf = Lattice({{-130, -90, -105}, {110, 90, 90}}, 2.0);
  m.sdf.fill([&](const Vec3& p) {
    const double body = lobes->eval(p) + coarse(p) + fine(p);
    const double dome = layout::belowDome(p, layout::kDiaphragmThickness);
    const double wall = layout::cavityDistance(p) + 1.0;
    // Keep 3 mm off the vertebral column (drawn over the liver otherwise).
    const double spine = std::min({ellipseDistance(p[0], p[1] - 50, 25, 19), ellipseDistance(p[0], p[1] - 77, 20, 14),
                                   ellipseDistance(std::abs(p[0]) - 29, p[1] - 72, 16, 7)});
    return std::max({body, dome, wall, 3.0 - spine});
  });
  m.box = tightBox(m.sdf);
  m.volumeML = latticeVolumeML(m.sdf);
  fillHints(m);
  return m;
}

namespace {

vtkSmartPointer<vtkPolyData> placeMesh(vtkPolyData* mesh, bool mirrorX) {
  double b[6];
  mesh->GetBounds(b);
  const Box t = layout::liverTargetBox();
  auto xf = vtkSmartPointer<vtkTransform>::New();
  xf->PostMultiply();
  xf->Translate(-(b[0] + b[1]) / 2, -(b[2] + b[3]) / 2, -(b[4] + b[5]) / 2);
  double s[3];
  for (int a = 0; a < 3; ++a) {
    const double extent = b[2 * a + 1] - b[2 * a];
    if (!(extent > 1e-9)) throw std::invalid_argument("liver mesh is flat along axis " + std::to_string(a));
    s[a] = (t.hi[a] - t.lo[a]) / extent;
  }
  if (mirrorX) s[0] = -s[0];
  xf->Scale(s);
  xf->Translate((t.lo[0] + t.hi[0]) / 2, (t.lo[1] + t.hi[1]) / 2, (t.lo[2] + t.hi[2]) / 2);
  auto tri = vtkSmartPointer<vtkTriangleFilter>::New();
  tri->SetInputData(mesh);
  auto f = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
  f->SetInputConnection(tri->GetOutputPort());
  f->SetTransform(xf);
  // A mirror turns the surface inside out: restore the winding.
  auto reverse = vtkSmartPointer<vtkReverseSense>::New();
  reverse->SetInputConnection(f->GetOutputPort());
  reverse->ReverseCellsOn();
  reverse->ReverseNormalsOn();
  vtkAlgorithm* last = mirrorX ? static_cast<vtkAlgorithm*>(reverse) : static_cast<vtkAlgorithm*>(f);
  last->Update();
  vtkSmartPointer<vtkPolyData> out = vtkPolyData::SafeDownCast(last->GetOutputDataObject(0));
  return out;
}

void checkClosed(vtkPolyData* mesh) {
  auto fe = vtkSmartPointer<vtkFeatureEdges>::New();
  fe->SetInputData(mesh);
  fe->BoundaryEdgesOn();
  fe->NonManifoldEdgesOff();
  fe->FeatureEdgesOff();
  fe->ManifoldEdgesOff();
  fe->Update();
  const vtkIdType open = fe->GetOutput()->GetNumberOfCells();
  // A few open edges (degenerate triangles) still voxelise fine; a real hole does not.
  if (open > 0.01 * mesh->GetNumberOfCells() + 8)
    throw std::invalid_argument("liver mesh is not closed (" + std::to_string(open) + " boundary edges)");
}

std::vector<uint8_t> voxelise(vtkPolyData* mesh, const Lattice& l) {
  const auto& n = l.dims();
  auto st = vtkSmartPointer<vtkPolyDataToImageStencil>::New();
  st->SetInputData(mesh);
  st->SetOutputOrigin(l.origin()[0], l.origin()[1], l.origin()[2]);
  st->SetOutputSpacing(l.spacing(), l.spacing(), l.spacing());
  st->SetOutputWholeExtent(0, n[0] - 1, 0, n[1] - 1, 0, n[2] - 1);
  st->Update();
  vtkImageStencilData* data = st->GetOutput();
  std::vector<uint8_t> mask(size_t(n[0]) * n[1] * n[2], 0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j) {
      int iter = 0, r1, r2;
      while (data->GetNextExtent(r1, r2, 0, n[0] - 1, j, k, iter))
        for (int i = r1; i <= r2; ++i) mask[(size_t(k) * n[1] + j) * n[0] + i] = 1;
    }
  return mask;
}

double centroidX(const std::vector<uint8_t>& mask, const Lattice& l) {
  const auto& n = l.dims();
  double sum = 0, count = 0;
  for (size_t v = 0; v < mask.size(); ++v)
    if (mask[v]) sum += l.origin()[0] + double(v % size_t(n[0])) * l.spacing(), ++count;
  return count > 0 ? sum / count : 0.0;
}

} // namespace

LiverModel makeMeshLiver(vtkPolyData* mesh) {
  if (!mesh || mesh->GetNumberOfPoints() < 4 || mesh->GetNumberOfPolys() < 4)
    throw std::invalid_argument("liver mesh is empty (needs a closed surface of polygons)");
  LiverModel m;
  m.fromMesh = true;
  m.placedMesh = placeMesh(mesh, false);
  checkClosed(m.placedMesh);
  // 1 mm lattice: fine enough for <1% volume error, coarse enough to be fast.
  m.sdf = Lattice(layout::liverTargetBox().inflated(8.0), 1.0);
  std::vector<uint8_t> mask = voxelise(m.placedMesh, m.sdf);
  // The right lobe holds most of a liver's volume: a mesh whose volume lies
  // mostly towards +x (patient's left) is mirrored (RAS or flipped image
  // axes), so turn it back.
  if (centroidX(mask, m.sdf) > 0.5 * (layout::liverTargetBox().lo[0] + layout::liverTargetBox().hi[0])) {
    m.placedMesh = placeMesh(mesh, true);
    mask = voxelise(m.placedMesh, m.sdf);
  }
  signedDistanceFromMask(mask, m.sdf);
  m.box = tightBox(m.sdf);
  m.volumeML = latticeVolumeML(m.sdf);
  if (m.volumeML <= 0) throw std::invalid_argument("liver mesh encloses no volume");
  fillHints(m);
  return m;
}

Vec3 deepPointNear(const Lattice& sdf, const Box& region, const Vec3& target, double weight, double maxDepth) {
  const auto& n = sdf.dims();
  double best = -1e18;
  Vec3 bestP = target;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const float v = sdf.values()[(size_t(k) * n[1] + j) * n[0] + i];
        if (v >= 0) continue;
        const Vec3 p = sdf.position(i, j, k);
        if (!region.contains(p)) continue;
        const double score = std::min(-double(v), maxDepth) - weight * norm(sub(p, target));
        if (score > best) best = score, bestP = p;
      }
  return bestP;
}

} // namespace hepatica::phantom
