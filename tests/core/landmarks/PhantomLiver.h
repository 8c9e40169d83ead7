#pragma once
// The phantom's liver surface (12k vertices, from the ground-truth label as
// `hepatica-cli demo` makes it) with anatomical points known from the
// phantom's organ map, for the landmark proposal tests and measurements.
//   gallbladder indentation: liver surface point nearest the gallbladder's centroid
//   gallbladder fundus:      ... nearest the gallbladder's lowest voxel
//   vena cava superior/inferior: ... nearest the highest/lowest IVC voxel within 3 mm of the liver
//   left part of porta hepatis:  ... nearest the leftmost extrahepatic portal vein voxel within 3 mm of the liver
#include <map>
#include <string>

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "mesh/SurfaceLocator.h"
#include "mesh/LabelSurface.h"
#include "phantom/AbdominalPhantom.h"
#include "phantom/PhantomAnatomy.h"

namespace hepatica::test {

struct PhantomLiver {
  vtkSmartPointer<vtkPolyData> surface;
  std::map<std::string, Vec3> known; // landmark name -> surface point (LPS mm)
};

inline PhantomLiver makePhantomLiver(uint64_t seed = 1) {
  PhantomOptions o;
  o.size = {384, 384, 80};
  o.spacing = {0.75, 0.75, 3.0};
  o.seed = seed;
  o.noiseSigma = 0;
  o.tumourCount = 0;
  const Phantom ph = generatePhantom(o);
  LabelSurfaceOptions so;
  so.targetVertices = 12000;
  PhantomLiver out;
  out.surface = surfaceFromMask(ph.liverLabel->segmentMask(ph.liverLabel->segments().front().id),
                                ph.liverLabel->geometry(), so);
  const SurfaceLocator liver(out.surface);
  vtkImageData* organs = ph.organs->layer(0);
  const ImageGeometry& g = ph.organs->geometry();
  int dims[3];
  organs->GetDimensions(dims);
  const auto* v = static_cast<const uint8_t*>(organs->GetScalarPointer());
  using phantom::Organ;
  Vec3 gbSum{0, 0, 0}, gbLow{0, 0, 1e9}, ivcHigh{0, 0, -1e9}, ivcLow{0, 0, 1e9}, pvLeft{-1e9, 0, 0};
  size_t gbCount = 0;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const auto organ = Organ(v[(size_t(k) * dims[1] + j) * dims[0] + i]);
        if (organ != Organ::Gallbladder && organ != Organ::VenaCava && organ != Organ::PortalVein) continue;
        const Vec3 p = g.indexToPhysical({double(i), double(j), double(k)});
        if (organ == Organ::Gallbladder) {
          for (int a = 0; a < 3; ++a) gbSum[a] += p[a];
          ++gbCount;
          if (p[2] < gbLow[2]) gbLow = p;
          continue;
        }
        if (liver.closest(p).distance > 3.0) continue;
        if (organ == Organ::VenaCava) {
          if (p[2] > ivcHigh[2]) ivcHigh = p;
          if (p[2] < ivcLow[2]) ivcLow = p;
        } else if (p[0] > pvLeft[0]) {
          pvLeft = p;
        }
      }
  if (gbCount) {
    const Vec3 c{gbSum[0] / gbCount, gbSum[1] / gbCount, gbSum[2] / gbCount};
    out.known["Indentation of gallbladder"] = liver.closest(c).position;
    out.known["Gallbladder (fundus)"] = liver.closest(gbLow).position;
  }
  if (ivcHigh[2] > -1e8) out.known["Vena cava (superior)"] = liver.closest(ivcHigh).position;
  if (ivcLow[2] < 1e8) out.known["Vena cava (inferior)"] = liver.closest(ivcLow).position;
  if (pvLeft[0] > -1e8) out.known["Left part of porta hepatis"] = liver.closest(pvLeft).position;
  return out;
}

} // namespace hepatica::test
