#include "phantom/AbdominalPhantom.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <vtkImageData.h>

#include "phantom/PhantomAnatomy.h"
#include "phantom/PhantomRasterizer.h"

namespace hepatica {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("phantom: " + what);
}

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

ImageGeometry gridGeometry(const PhantomOptions& o) {
  ImageGeometry g;
  g.spacing = o.spacing;
  const Vec3 c = phantomGridCentre();
  for (int a = 0; a < 3; ++a) g.origin[a] = c[a] - 0.5 * (o.size[a] - 1) * o.spacing[a];
  return g;
}

vtkSmartPointer<vtkImageData> newImage(const std::array<int, 3>& size, int type) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(size[0], size[1], size[2]);
  img->AllocateScalars(type, 1);
  return img;
}

vtkSmartPointer<SegmentationNode> liverSegmentation(const std::array<int, 3>& size, const ImageGeometry& g) {
  auto seg = vtkSmartPointer<SegmentationNode>::New();
  seg->setName("Phantom liver (ground truth)");
  seg->setGrid(size.data(), g);
  seg->addSegment("Liver", {0.86, 0.55, 0.42});
  return seg;
}

vtkSmartPointer<SegmentationNode> organSegmentation(const std::array<int, 3>& size, const ImageGeometry& g) {
  auto seg = vtkSmartPointer<SegmentationNode>::New();
  seg->setName("Phantom organs");
  seg->setGrid(size.data(), g);
  // Added in id order so that label value == Organ id.
  for (int o = 1; o < int(phantom::Organ::Count); ++o) {
    const std::string id = seg->addSegment(phantom::organName(phantom::Organ(o)), segmentPaletteColor(o - 1));
    if (seg->segment(id)->labelValue != o) throw std::logic_error("phantom: organ label numbering");
  }
  return seg;
}

phantom::Box gridBox(const ImageGeometry& g, const std::array<int, 3>& size) {
  phantom::Box b;
  for (int a = 0; a < 3; ++a) b.lo[a] = g.origin[a], b.hi[a] = g.origin[a] + (size[a] - 1) * g.spacing[a];
  return b;
}

/// Whether every voxel centre within r mm of p is labelled liver.
bool deepInLabel(const Vec3& p, double r, const ImageGeometry& g, const std::array<int, 3>& size,
                 const uint8_t* label) {
  const Vec3 c = g.physicalToIndex(p);
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = int(std::floor(c[a] - r / g.spacing[a])), hi[a] = int(std::ceil(c[a] + r / g.spacing[a]));
    if (lo[a] < 0 || hi[a] >= size[a]) return false;
  }
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const Vec3 q = g.indexToPhysical({double(i), double(j), double(k)});
        const double d2 = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]);
        if (d2 <= r * r && !label[(size_t(k) * size[1] + j) * size[0] + i]) return false;
      }
  return true;
}

/// The best candidate of each lobe that is confirmed on the voxelised label
/// to lie >= 10 mm (plus a voxel of slack) inside it.
void chooseSeeds(const phantom::Anatomy& anatomy, const ImageGeometry& g, const std::array<int, 3>& size,
                 const uint8_t* label, Phantom& ph) {
  const auto candidates = phantom::liverSeedCandidates(anatomy, gridBox(g, size).inflated(-12.0));
  double worst = 1e9;
  for (const auto& lobe : candidates)
    for (const auto& c : lobe)
      if (deepInLabel(c.position, 10.0 + 0.5 * g.spacing[2], g, size, label)) {
        ph.seeds.push_back(c.position);
        worst = std::min(worst, c.clearance);
        break;
      }
  ph.seedClearanceMM = ph.seeds.empty() ? 0.0 : worst;
}

} // namespace

Vec3 phantomGridCentre() { return {0.0, 0.0, -5.0}; }

void validatePhantomOptions(const PhantomOptions& o) {
  const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const int lo = a == 2 ? 8 : 32;
    require(o.size[a] >= lo && o.size[a] <= 1024, std::string("size ") + axis[a] + " = " + std::to_string(o.size[a]) +
                                                      " is outside [" + std::to_string(lo) + ", 1024]");
  }
  require(double(o.size[0]) * o.size[1] * o.size[2] <= 512.0 * 512 * 640,
          "at most 512x512x640 voxels (" + std::to_string(o.size[0]) + "x" + std::to_string(o.size[1]) + "x" +
              std::to_string(o.size[2]) + " requested)");
  for (int a = 0; a < 2; ++a)
    require(o.spacing[a] >= 0.55 && o.spacing[a] <= 0.8,
            std::string("in-plane spacing ") + axis[a] + " = " + str(o.spacing[a]) + " mm is outside [0.55, 0.8]");
  require(o.spacing[2] >= 1.0 && o.spacing[2] <= 3.0,
          "slice spacing = " + str(o.spacing[2]) + " mm is outside [1, 3]");
  require(o.noiseSigma == 0 || (o.noiseSigma >= 10 && o.noiseSigma <= 30),
          "noise sigma = " + str(o.noiseSigma) + " HU; use 10-30 HU (or 0 for no noise)");
  require(o.noiseCorrelationMM >= 0.2 && o.noiseCorrelationMM <= 2.0,
          "noise correlation = " + str(o.noiseCorrelationMM) + " mm is outside [0.2, 2]");
  require(o.liverHU >= 40 && o.liverHU <= 200, "liver HU = " + str(o.liverHU) + " is outside [40, 200]");
  require(o.liverInhomogeneityHU >= 0 && o.liverInhomogeneityHU <= 30,
          "liver inhomogeneity = " + str(o.liverInhomogeneityHU) + " HU is outside [0, 30]");
  require(o.tumourHU >= -50 && o.tumourHU <= 200, "tumour HU = " + str(o.tumourHU) + " is outside [-50, 200]");
  require(o.tumourCount >= 0 && o.tumourCount <= 5,
          "tumour count = " + std::to_string(o.tumourCount) + " is outside [0, 5]");
}

Phantom generatePhantom(const PhantomOptions& o, Progress& progress) {
  validatePhantomOptions(o);
  progress.report(0.0, "Building phantom anatomy");
  phantom::AnatomyOptions ao;
  ao.seed = o.seed, ao.liverHU = o.liverHU, ao.liverInhomogeneityHU = o.liverInhomogeneityHU;
  ao.tumourHU = o.tumourHU, ao.tumourCount = o.tumourCount, ao.liverMesh = o.liverMesh;
  const phantom::Anatomy anatomy = phantom::buildAnatomy(ao);

  const ImageGeometry g = gridGeometry(o);
  auto ctImage = newImage(o.size, VTK_SHORT);
  Phantom ph;
  ph.liverLabel = liverSegmentation(o.size, g);
  if (o.organMap) ph.organs = organSegmentation(o.size, g);

  phantom::RasterGrid grid{o.size, o.spacing, g.origin};
  phantom::RasterSettings rs{o.seed, o.noiseSigma, o.noiseCorrelationMM};
  phantom::RasterOutput out{static_cast<int16_t*>(ctImage->GetScalarPointer()),
                            static_cast<uint8_t*>(ph.liverLabel->layer(0)->GetScalarPointer()),
                            ph.organs ? static_cast<uint8_t*>(ph.organs->layer(0)->GetScalarPointer()) : nullptr};
  Progress sub = progress.sub(0.1, 1.0);
  const phantom::RasterStats stats = phantom::rasterize(anatomy, grid, rs, out, sub);

  ph.ct = vtkSmartPointer<VolumeNode>::New();
  ph.ct->setName("Phantom CT");
  ph.ct->setImageData(ctImage, g);
  ph.liverLabel->layer(0)->Modified();
  if (ph.organs) ph.organs->layer(0)->Modified();

  const double voxelML = o.spacing[0] * o.spacing[1] * o.spacing[2] / 1000.0;
  ph.liverVolumeML = double(stats.liverVoxels) * voxelML;
  ph.liverShapeVolumeML = anatomy.liver->volumeML;
  ph.supersampledVoxels = stats.supersampledVoxels;
  chooseSeeds(anatomy, g, o.size, out.liver, ph);
  ph.vessels = anatomy.vessels;
  for (auto& t : anatomy.tumours) ph.tumours.push_back({t.centre, t.radius, t.hu});
  ph.liverMesh = anatomy.liver->placedMesh;
  return ph;
}

} // namespace hepatica
