// The sksurgery patient (liver, portal and hepatic veins as meshes): the
// plan must name eight non-empty segments with plausible proportions and
// the five paths. Skips when ../shared/data is absent.
#include <cstdio>

#include <gtest/gtest.h>
#include <vtkPolyData.h>

#include "TestData.h"
#include "io/ModelIO.h"
#include "resection/HepatectomyPlan.h"
#include "scene/ModelNode.h"

using namespace hepatica;

namespace {

HepatectomyPlan patientPlan(SegmentMethod method, const std::filesystem::path& dir) {
  vtkSmartPointer<vtkPolyData> liver = io::readModel((dir / "liver.vtk").string())->polyData();
  vtkSmartPointer<vtkPolyData> portal = io::readModel((dir / "portal_vein.vtk").string())->polyData();
  vtkSmartPointer<vtkPolyData> hepatic = io::readModel((dir / "hepatic_veins.vtk").string())->polyData();
  std::array<double, 6> b, v;
  liver->GetBounds(b.data());
  for (vtkPolyData* p : {portal.Get(), hepatic.Get()}) {
    p->GetBounds(v.data());
    for (int a = 0; a < 3; ++a) b[2 * a] = std::min(b[2 * a], v[2 * a]), b[2 * a + 1] = std::max(b[2 * a + 1], v[2 * a + 1]);
  }
  HepatectomyInputs in;
  in.liver = gridCovering(b, 1.0, 3.0);
  PlacedMask pv = in.liver, hv = in.liver;
  voxeliseSurface(liver, in.liver);
  voxeliseSurface(portal, pv);
  voxeliseSurface(hepatic, hv);
  in.portal = pv.mask;
  in.hepatic = hv.mask;
  in.liverSurface = liver;
  HepatectomyOptions o;
  o.segments.method = method;
  return planHepatectomy(in, o);
}

} // namespace

TEST(PatientResection, EightSegmentsAndFivePathsOnTheSksurgeryLiver) {
  HEPATICA_REQUIRE_SHARED(dir, "sksurgery-liver/patient_liver_models/liver.vtk");
  for (SegmentMethod method : {SegmentMethod::Territory, SegmentMethod::Planar}) {
    const HepatectomyPlan p = patientPlan(method, dir.parent_path());
    const auto& v = p.segments.volumeML;
    std::printf("%s: liver %.0f ml;", toString(method), p.segments.liverVolumeML);
    double sum = 0;
    for (int s = 1; s <= 8; ++s) {
      std::printf(" %s %.0f", segmentName(s), v[s]);
      EXPECT_GT(v[s], 0) << segmentName(s);
      sum += v[s];
    }
    std::printf(" ml; paths");
    for (const SurfaceCurve& c : p.paths) std::printf(" %s %.0f mm", c.name.c_str(), c.length());
    std::printf("\n");
    EXPECT_NEAR(sum, p.segments.liverVolumeML, 1e-6);
    EXPECT_NEAR(p.segments.liverVolumeML, 2316, 0.02 * 2316); // the mesh's enclosed volume
    const double right = v[5] + v[6] + v[7] + v[8], left = v[2] + v[3] + v[4];
    EXPECT_GT(right, left);
    EXPECT_LT(v[1], 0.15 * p.segments.liverVolumeML); // the caudate lobe is small
    EXPECT_EQ(p.paths.size(), 5u);
  }
}
