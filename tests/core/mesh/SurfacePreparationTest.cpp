// The whole pipeline (repair → smooth → remesh) on generated shapes and on
// every liver mesh of ../shared/data: each comes out closed and genus 0, or
// is refused with a clear reason (docs/surface.md lists which).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <vtkPolyData.h>

#include "SurfaceShapes.h"
#include "TestData.h"
#include "io/ModelIO.h"
#include "mapping/MapQuality.h"
#include "mapping/SphericalConformalMap.h"
#include "mapping/TriMesh.h"
#include "mesh/SurfacePreparation.h"
#include "scene/ModelNode.h"

using namespace hepatica;
using namespace hepatica::test;

TEST(SurfacePreparation, PipelineOnHoleySphere) {
  TriangleSoup s = soupFromPolyData(sphere());
  s.triangles.resize(s.triangles.size() - 20); // a hole at the south pole
  SurfacePreparationOptions options;
  options.smoothingIterations = 10;
  options.remeshOptions.targetVertices = 5000;
  std::vector<double> fractions;
  Progress progress([&](double f, const std::string&) { fractions.push_back(f); });
  SurfacePreparationResult r = prepareSurface(fromSoup(s), options, progress);
  EXPECT_TRUE(r.repaired && r.smoothed && r.remeshed);
  EXPECT_TRUE(r.topology.closed());
  EXPECT_EQ(r.topology.genus(), 0);
  EXPECT_NEAR(double(r.topology.vertices), 5000.0, 250.0);
  EXPECT_EQ(r.repair.holesClosed, 1u);
  ASSERT_FALSE(fractions.empty());
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  const nlohmann::json j = toJson(r);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["repair"]["holes_closed"], 1);
  EXPECT_EQ(j["vertices"], r.topology.vertices);
}

TEST(SurfacePreparation, WithoutRepairDefectsAreRefusedByName) {
  TriangleSoup s = soupFromPolyData(sphere());
  s.triangles.resize(s.triangles.size() - 20);
  SurfacePreparationOptions options;
  options.repair = false;
  try {
    prepareSurface(fromSoup(s), options);
    FAIL() << "an open mesh was accepted without repair";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("boundary edges"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("repair"), std::string::npos) << e.what();
  }
  options.remeshOptions.targetVertices = 2000;
  EXPECT_NO_THROW(prepareSurface(sphere(), options));
}

// sofa-liver/liver.obj has 42 points no triangle uses: `surface` without
// --repair carried them through the remesher, and `map` then had to clean
// its output (losing the vertex order).
TEST(SurfacePreparation, WithoutRepairUnusedPointsDoNotReachTheOutput) {
  TriangleSoup s = soupFromPolyData(sphere());
  s.points.insert(s.points.begin(), {{50.0, 0.0, 0.0}, {0.0, 50.0, 0.0}});
  for (auto& t : s.triangles)
    for (auto& i : t) i += 2;
  SurfacePreparationOptions options;
  options.repair = false;
  options.remesh = false;
  SurfacePreparationResult kept = prepareSurface(fromSoup(s), options);
  EXPECT_EQ(kept.defects.unusedVertices, 2u);
  const vtkSmartPointer<vtkPolyData> original = sphere();
  ASSERT_EQ(kept.mesh->GetNumberOfPoints(), original->GetNumberOfPoints());
  for (vtkIdType i = 0; i < original->GetNumberOfPoints(); i += 97) {
    double a[3], b[3];
    original->GetPoint(i, a);
    kept.mesh->GetPoint(i, b);
    EXPECT_EQ(std::vector<double>(a, a + 3), std::vector<double>(b, b + 3)) << "used points keep their order";
  }
  options.remesh = true;
  options.remeshOptions.targetVertices = 2000;
  SurfacePreparationResult remeshed = prepareSurface(fromSoup(s), options);
  EXPECT_EQ(size_t(remeshed.mesh->GetNumberOfPoints()), remeshed.topology.vertices);
  EXPECT_EQ(findSurfaceDefects(remeshed.mesh, false).unusedVertices, 0u);
}

TEST(SurfacePreparation, CancelStops) {
  Progress progress;
  progress.cancel();
  EXPECT_THROW(prepareSurface(sphere(), {}, progress), Cancelled);
}

// ---- ../shared/data ----------------------------------------------------------

class SharedLiverMesh : public ::testing::TestWithParam<const char*> {};

// Prepared as the paper does (repair, 12k vertices), every liver that can be
// made genus 0 also maps onto the sphere without a flipped triangle (the
// conformal map of the mapping module, as `hepatica-cli map` runs it).
TEST_P(SharedLiverMesh, ComesOutClosedGenusZeroAndMapsWithoutFlipsOrIsRefusedClearly) {
  HEPATICA_REQUIRE_SHARED(path, GetParam());
  auto model = io::readModel(path.string());
  try {
    SurfacePreparationResult r = prepareSurface(model->polyData());
    EXPECT_TRUE(r.topology.closed());
    EXPECT_EQ(r.topology.components, 1u);
    EXPECT_EQ(r.topology.genus(), 0);
    EXPECT_GT(r.volume, 0);
    EXPECT_NEAR(double(r.topology.vertices), 12000.0, 600.0);
    TriMeshConversion conversion;
    const TriMesh mesh = fromPolyData(r.mesh, &conversion);
    EXPECT_TRUE(conversion.changes.empty()) << "the prepared mesh needs no cleaning: "
                                            << ::testing::PrintToString(conversion.changes);
    SphericalConformalOptions o;
    o.requireBijective = false;
    const SphericalConformalResult map = sphericalConformalMap(mesh, o);
    const MapQuality q = evaluateMap(mesh, map.sphere);
    // The other organs of patient_liver_models (vessel trees, gallbladder,
    // tumours, cysts) only have to come out genus 0: tubes fold on the sphere.
    const std::string name = GetParam();
    const bool liver = name.find("patient_liver_models/") == std::string::npos ||
                       name.find("patient_liver_models/liver.vtk") != std::string::npos;
    // sofa liver-smooth(UV).obj and 3Dircadb-20 folded here (8, 8 and 1
    // triangles) until the repair cut out their pleats (docs/surface.md).
    if (liver) EXPECT_EQ(q.flippedTriangles, 0) << GetParam();
    // A rebuilt or cut surface is no longer the input's: it must stay close to it.
    if (r.repair.volumetricRebuild || !r.repair.handleLoopLengths.empty()) {
      EXPECT_LT(r.repair.distanceToInput.meanAtoB, 1.0) << GetParam();
      EXPECT_LT(r.repair.distanceToInput.maxAtoB, 10.0) << GetParam();
    }
    std::cout << "[prepared] " << GetParam() << ": " << ::testing::PrintToString(r.repair.fixes()) << " "
              << ::testing::PrintToString(r.repair.notes) << " in "
              << r.seconds << " s; sphere: angle distortion " << q.angleDistortionMean << " (SD "
              << q.angleDistortionSd << ") deg, area " << q.areaDistortionMean << ", " << q.flippedTriangles
              << " flipped, " << map.seconds << " s\n";
  } catch (const MeshRepairRefused& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot make a closed genus-0 surface: "), std::string::npos) << what;
    EXPECT_GT(what.size(), 45u) << "no reason given: " << what;
    std::cout << "[refused] " << GetParam() << ": " << what << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, SharedLiverMesh,
    ::testing::Values("sofa-liver/liver.obj", "sofa-liver/liver2.obj", "sofa-liver/liver-smooth.obj",
                      "sofa-liver/liver-smoothUV.obj", "sofa-liver/liver.vtk", "sksurgery-liver/liver_2002v.ply",
                      "sksurgery-liver/overlay_case1b/liver_sub.ply", "sksurgery-liver/patient_liver_models/liver.vtk",
                      "sksurgery-liver/patient_liver_models/gallbladder.vtk",
                      "sksurgery-liver/patient_liver_models/liver_tumours.vtk",
                      "sksurgery-liver/patient_liver_models/liver_cysts.vtk",
                      "sksurgery-liver/patient_liver_models/portal_vein.vtk",
                      "sksurgery-liver/patient_liver_models/hepatic_veins.vtk",
                      "sksurgery-liver/patient_liver_models/arteries.vtk",
                      "sksurgery-liver/patient_liver_models/biliary_tract.vtk",
                      "sksurgery-liver/patient_liver_models/gastric_vein.vtk", "p2ilf-sample/meshGT.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-2.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-4.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-5.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-6.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-8.obj", "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-9.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-10.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-11.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-12.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-14.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-16.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-18.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-19.obj",
                      "tsmcn-liver-meshes/3dircadb_obj/3Dircadb-20.obj"),
    [](const ::testing::TestParamInfo<const char*>& info) {
      std::string name = info.param;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });
