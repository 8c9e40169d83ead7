#pragma once
// A scene for the Resection Projection tests: a liver-like ellipsoid
// ("Source liver"), its rotated, moved copy ("Target liver") and optionally
// a third copy ("Reference liver"), each with six landmarks (the extreme
// points along the axes, labels 1-6) and two curves LHV and RHV drawn as
// surface paths between landmarks on the target and the source.
#include <Eigen/Geometry>

#include "../resection/SegmentationTestNodes.h"
#include "core/mapping/MappingTestMeshes.h"
#include "resection/LiverGrid.h"
#include "resection/SurfaceGeodesic.h"
#include "scene/SegmentationNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include <vtkPolyData.h>

namespace hepatica::test {

struct ProjectionScene {
  ModelNode *source = nullptr, *target = nullptr, *reference = nullptr;
  MarkupsNode *sourceLandmarks = nullptr, *targetLandmarks = nullptr, *referenceLandmarks = nullptr;
  std::vector<MarkupsNode*> targetCurves, sourceCurves;
  TriMesh sourceMesh, targetMesh;
};

inline Eigen::Matrix3d projectionRotation() {
  return Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
}

inline ProjectionScene buildProjectionScene(Scene* scene, int resolution = 12, bool withReference = false) {
  ProjectionScene s;
  s.sourceMesh = ellipsoid(resolution, 80, 60, 45);
  const TriMesh& src = s.sourceMesh;
  auto moved = [&](const Eigen::Matrix3d& R, const Eigen::RowVector3d& t) {
    TriMesh m = src;
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) m.V.row(i) = (R * src.V.row(i).transpose()).transpose() + t;
    return m;
  };
  const TriMesh tgt = moved(projectionRotation(), {40, -25, 10});
  s.targetMesh = tgt;
  const TriMesh ref = moved(Eigen::AngleAxisd(-1.1, Eigen::Vector3d(1, -0.4, 0.5).normalized()).toRotationMatrix(), {-15, 60, 5});
  std::vector<int> lm;
  for (int a = 0; a < 3; ++a) {
    Eigen::Index lo, hi;
    src.V.col(a).minCoeff(&lo);
    src.V.col(a).maxCoeff(&hi);
    lm.push_back(int(lo)), lm.push_back(int(hi));
  }
  auto at = [](const TriMesh& m, int v) { return Vec3{m.V(v, 0), m.V(v, 1), m.V(v, 2)}; };
  auto addLiver = [&](const std::string& name, const TriMesh& m, MarkupsNode*& landmarks) {
    auto* model = scene->addNew<ModelNode>(name);
    model->setPolyData(toPolyData(m));
    model->ensureDisplayNode();
    landmarks = scene->addNew<MarkupsNode>(name + " landmarks");
    landmarks->setType(MarkupsNode::Type::PointList);
    for (size_t i = 0; i < lm.size(); ++i) landmarks->addPoint(at(m, lm[i]), std::to_string(i + 1));
    landmarks->setReference(role::LandmarksOf, model->id());
    return model;
  };
  auto addCurves = [&](const TriMesh& m, const std::string& suffix, std::vector<MarkupsNode*>& out) {
    const SurfaceGraph g(m);
    const std::pair<int, int> ends[2] = {{0, 4}, {1, 3}};
    const char* names[2] = {"LHV", "RHV"};
    for (int k = 0; k < 2; ++k) {
      auto* c = scene->addNew<MarkupsNode>(std::string(names[k]) + suffix);
      c->setType(MarkupsNode::Type::OpenCurve);
      for (const Vec3& p : g.shortestPath(at(m, lm[size_t(ends[k].first)]), at(m, lm[size_t(ends[k].second)]))) c->addPoint(p);
      out.push_back(c);
    }
  };
  s.source = addLiver("Source liver", src, s.sourceLandmarks);
  s.target = addLiver("Target liver", tgt, s.targetLandmarks);
  if (withReference) s.reference = addLiver("Reference liver", ref, s.referenceLandmarks);
  addCurves(tgt, "", s.targetCurves);
  addCurves(src, "", s.sourceCurves); // the source's own, same names
  return s;
}

inline PlacedMask voxelisedModel(const ModelNode* m, double spacing) {
  double b[6];
  m->polyData()->GetBounds(b);
  PlacedMask g = gridCovering({b[0], b[1], b[2], b[3], b[4], b[5]}, spacing, 3.0);
  voxeliseSurface(m->polyData(), g);
  return g;
}

/// "Target segments" (left | right of the plane x' = 10.5 in the shape's
/// frame, on the target) and "Source liver label" (2 mm); `expectedLeftML`:
/// the source voxels left of that plane.
struct SegmentInputs {
  SegmentationNode *segments = nullptr, *label = nullptr;
  double expectedLeftML = 0, voxelML = 0;
};

inline SegmentInputs addSegmentInputs(Scene* scene, const ProjectionScene& s) {
  const PlacedMask liver = voxelisedModel(s.source, 2.0);
  PlacedMask t = voxelisedModel(s.target, 2.0);
  const Eigen::Matrix3d R = projectionRotation();
  for (int z = 0; z < t.mask.nz; ++z)
    for (int y = 0; y < t.mask.ny; ++y)
      for (int x = 0; x < t.mask.nx; ++x)
        if (t.mask.at(x, y, z)) {
          const Vec3 p = t.position(x, y, z);
          const Eigen::Vector3d q = R.transpose() * (Eigen::Vector3d(p[0], p[1], p[2]) - Eigen::Vector3d(40, -25, 10));
          t.mask.at(x, y, z) = uint8_t(q[0] > 10.5 ? 2 : 1);
        }
  SegmentInputs in;
  for (int z = 0; z < liver.mask.nz; ++z)
    for (int y = 0; y < liver.mask.ny; ++y)
      for (int x = 0; x < liver.mask.nx; ++x)
        in.expectedLeftML += liver.mask.at(x, y, z) && liver.position(x, y, z)[0] <= 10.5 ? liver.voxelML() : 0.0;
  in.segments = addLabelSegmentation(scene, "Target segments", t, {"left", "right"});
  in.label = addLabelSegmentation(scene, "Source liver label", liver, {"liver"});
  return in;
}

} // namespace hepatica::test
