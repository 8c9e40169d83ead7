// Bijectivity of the spherical conformal map on the liver meshes of
// ../shared/data (skipped where that folder is absent; meshes that are not
// one closed genus-0 surface are skipped with a message).
#include <gtest/gtest.h>

#include "TestData.h"
#include "mapping/MapQuality.h"
#include "mapping/MappingPipeline.h"
#include "mapping/SphericalConformalMap.h"
#include "mesh/MeshTopology.h"

using namespace hepatica;

namespace {
const char* const kMeshes[] = {
    "sofa-liver/liver-smooth.obj",       "sofa-liver/liver.obj", "sofa-liver/liver2.obj",
    "sksurgery-liver/liver_2002v.ply",   "sksurgery-liver/patient_liver_models/liver.vtk",
    "p2ilf-sample/meshGT.obj",           "p2ilf-sample/patient2_3d-liver-model.obj",
    "p2ilf-sample/registered_meshGT_views12345678.obj"};
} // namespace

class SharedLiverMeshTest : public ::testing::TestWithParam<const char*> {};

TEST_P(SharedLiverMeshTest, ConformalMapIsBijective) {
  HEPATICA_REQUIRE_SHARED(path, GetParam());
  const MappingMesh m = readMappingMesh(path.string());
  const MeshTopology t = analyzeTopology(toPolyData(m.mesh));
  if (!t.closed() || t.genus() != 0 || t.components != 1)
    GTEST_SKIP() << path << " is not one closed genus-0 surface (components " << t.components << ", boundary edges "
                 << t.boundaryEdges << ", genus " << t.genus() << "); it needs hepatica-cli surface --repair first";
  SphericalConformalOptions o;
  o.requireBijective = false;
  const SphericalConformalResult r = sphericalConformalMap(m.mesh, o);
  const MapQuality q = evaluateMap(m.mesh, r.sphere);
  EXPECT_EQ(q.flippedTriangles, 0) << path;
  EXPECT_LT(q.angleDistortionMean, 20.0);
  std::printf("%s: %d vertices, angle distortion %.3f (SD %.3f) deg, area %.3f, %d flipped, %.4f s\n", GetParam(),
              m.mesh.vertexCount(), q.angleDistortionMean, q.angleDistortionSd, q.areaDistortionMean, q.flippedTriangles,
              r.seconds);
}

INSTANTIATE_TEST_SUITE_P(Livers, SharedLiverMeshTest, ::testing::ValuesIn(kMeshes));
