#include "SphereMappingLogic.h"

#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

#include <vtkDoubleArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "mapping/SphericalConformalMap.h"
#include "mapping/SphericalRegistration.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/TransformNode.h"
#include "scene/UndoStack.h"

namespace hepatica {

namespace {

MappingMesh meshOf(const ModelNode* model, const std::string& role) {
  if (!model) throw std::invalid_argument("no " + role + " model selected");
  if (!model->polyData() || model->polyData()->GetNumberOfPolys() == 0)
    throw std::invalid_argument(role + " model '" + model->name() + "' has no surface triangles");
  MappingMesh m;
  m.path = model->name();
  m.input = vtkSmartPointer<vtkPolyData>::New();
  m.input->DeepCopy(model->polyData());
  m.mesh = fromPolyData(m.input, &m.conversion);
  try {
    requireGenusZero(m.mesh, role + " model '" + model->name() + "'");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " - prepare it in the Surface module (repair + remesh) first");
  }
  return m;
}

Matrix3Xr rowsOf(const Matrix3Xr& S, const std::vector<int>& ids) {
  Matrix3Xr out(Eigen::Index(ids.size()), 3);
  for (size_t i = 0; i < ids.size(); ++i) out.row(Eigen::Index(i)) = S.row(ids[i]);
  return out;
}

void addVertexDistortion(vtkPolyData* sphere, const TriMesh& mesh, const MapQuality& q) {
  const auto v = SphereMappingLogic::vertexAngleDistortion(mesh.F, mesh.vertexCount(), q);
  vtkNew<vtkDoubleArray> a;
  a->SetName("AngleDistortionVertex");
  a->SetNumberOfValues(vtkIdType(v.size()));
  for (size_t i = 0; i < v.size(); ++i) a->SetValue(vtkIdType(i), v[i]);
  sphere->GetPointData()->AddArray(a);
}

// Landmark glyph diameter on a sphere, relative to the sphere's radius.
constexpr double kSphereGlyphFraction = 0.05;

// Centre and radius that put a sphere to the patient's left of a liver.
struct Placement {
  double centre[3], radius;
};
Placement besideLiver(vtkPolyData* liver) {
  double b[6];
  liver->GetBounds(b);
  Placement p;
  p.radius = 0.35 * std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]});
  p.centre[0] = b[1] + 1.4 * p.radius;
  p.centre[1] = 0.5 * (b[2] + b[3]);
  p.centre[2] = 0.5 * (b[4] + b[5]);
  return p;
}

std::string fmt(double v, int digits = 3) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

} // namespace

std::vector<std::string> SphereMappingLogic::parseSubset(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    const auto a = part.find_first_not_of(" \t"), b = part.find_last_not_of(" \t");
    if (a != std::string::npos) out.push_back(part.substr(a, b - a + 1));
  }
  return out;
}

std::vector<double> SphereMappingLogic::vertexAngleDistortion(const Faces& F, int vertexCount, const MapQuality& q) {
  std::vector<double> sum(vertexCount, 0.0);
  std::vector<int> count(vertexCount, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      sum[F(f, k)] += std::abs(q.angleDifference[f * 3 + k]);
      ++count[F(f, k)];
    }
  for (int i = 0; i < vertexCount; ++i)
    if (count[i]) sum[i] /= count[i];
  return sum;
}

SphereMappingInput SphereMappingLogic::gather(const SphereMappingParameters& p) const {
  if (!scene_) throw std::invalid_argument("no scene");
  auto* sm = ModelNode::SafeDownCast(scene_->nodeByID(p.sourceModelID));
  auto* tm = ModelNode::SafeDownCast(scene_->nodeByID(p.targetModelID));
  auto* sl = MarkupsNode::SafeDownCast(scene_->nodeByID(p.sourceLandmarksID));
  auto* tl = MarkupsNode::SafeDownCast(scene_->nodeByID(p.targetLandmarksID));
  if (sm && sm == tm) throw std::invalid_argument("source and target are the same model");
  if (!sl || !tl) throw std::invalid_argument("select landmarks for both the source and the target");
  if (!(p.gamma > 0) || !std::isfinite(p.gamma)) throw std::invalid_argument("gamma must be a positive number");
  SphereMappingInput in;
  in.parameters = p;
  in.source = meshOf(sm, "source");
  in.target = meshOf(tm, "target");
  in.sourceName = sm->name();
  in.targetName = tm->name();
  in.pairs = matchLandmarks(labeledPoints({sl}), labeledPoints({tl}), parseSubset(p.subset));
  return in;
}

SphereMappingResult SphereMappingLogic::compute(const SphereMappingInput& in, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  SphereMappingResult r;
  r.labels = in.pairs.labels;
  const std::vector<int> lmS = landmarkVertices(in.source.mesh, in.pairs.source, in.pairs.labels, r.warnings);
  const std::vector<int> lmT = landmarkVertices(in.target.mesh, in.pairs.target, in.pairs.labels, r.warnings);
  for (const auto* m : {&in.source, &in.target})
    for (const auto& c : m->conversion.changes) r.notes.push_back(m->path + " needed cleaning: " + c);

  Progress p1 = progress.sub(0.0, 0.25), p2 = progress.sub(0.25, 0.5), p3 = progress.sub(0.5, 0.8),
           p4 = progress.sub(0.8, 0.95);
  p1.report(0.0, "spherical map of the source");
  const SphericalConformalResult s1 = sphericalConformalMap(in.source.mesh, {}, p1);
  p2.report(0.0, "spherical map of the target");
  const SphericalConformalResult s2 = sphericalConformalMap(in.target.mesh, {}, p2);
  FlashOptions fo;
  fo.gamma = in.parameters.gamma;
  p3.report(0.0, "landmark-aligned map (FLASH)");
  const FlashResult f = flashMap(in.source.mesh, s1.sphere, lmS, rowsOf(s2.sphere, lmT), fo, p3);
  r.notes.insert(r.notes.end(), f.notes.begin(), f.notes.end());
  r.warnings.insert(r.warnings.end(), f.warnings.begin(), f.warnings.end()); // landmarks FLASH could not meet
  p4.report(0.0, "registering through the sphere");
  const SphericalCorrespondence correspondence(in.target.mesh, s2.sphere);
  const RegistrationResult reg = registerThroughSphere(in.source.mesh, f.sphere, correspondence, p4);
  progress.report(0.95, "map quality");

  r.sourceQuality = evaluateMap(in.source.mesh, f.sphere);
  r.targetQuality = evaluateMap(in.target.mesh, s2.sphere);
  r.sourceSphere = sphereMesh(in.source, f.sphere, r.sourceQuality);
  r.targetSphere = sphereMesh(in.target, s2.sphere, r.targetQuality);
  addVertexDistortion(r.sourceSphere, in.source.mesh, r.sourceQuality);
  addVertexDistortion(r.targetSphere, in.target.mesh, r.targetQuality);
  r.registered = registeredPolyData(in.source.mesh, reg);
  r.before = f.before;
  r.after = f.after;
  r.flashIterations = f.iterations;
  r.flippedTriangles = r.sourceQuality.flippedTriangles;
  r.distanceMean = reg.distanceToTarget.cwiseAbs().mean();
  r.distanceMax = reg.distanceToTarget.cwiseAbs().maxCoeff();
  r.unlocatedVertices = reg.inexact;
  r.sourceSphereLandmarks = rowsOf(f.sphere, lmS);
  r.targetSphereLandmarks = rowsOf(s2.sphere, lmT);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.report(1.0, "done");
  return r;
}

SphereMappingNodes SphereMappingLogic::apply(const SphereMappingInput& in, const SphereMappingResult& r) {
  SphereMappingNodes ids;
  ids.sourceModelID = in.parameters.sourceModelID;
  ids.targetModelID = in.parameters.targetModelID;
  const bool beside = in.parameters.display == MappingDisplay::SideBySide;
  UndoStep step(scene_, "Spherical mapping");
  auto addModel = [&](const std::string& name, vtkPolyData* poly, const std::string& scalars, double lo, double hi,
                      const Color& color) {
    auto* m = scene_->addNew<ModelNode>(scene_->uniqueName(name));
    m->setPolyData(poly);
    auto* d = ModelDisplayNode::SafeDownCast(m->ensureDisplayNode());
    d->setColor(color);
    d->setActiveScalars(scalars);
    d->setColorMap("viridis");
    d->setScalarRange(lo, hi);
    return m;
  };
  auto placeBy = [&](Node* node, const std::string& name, double scale, const double offset[3]) {
    auto* t = scene_->addNew<TransformNode>(scene_->uniqueName(name));
    vtkNew<vtkMatrix4x4> mat;
    for (int a = 0; a < 3; ++a) mat->SetElement(a, a, scale), mat->SetElement(a, 3, offset[a]);
    t->setMatrixToParent(mat);
    node->setReference(role::Transform, t->id());
  };
  std::vector<Placement> placed;
  auto addSphere = [&](const std::string& liverName, vtkPolyData* sphere, vtkPolyData* liver, const Matrix3Xr& landmarks,
                       std::string& modelID, std::string& landmarksID) {
    ModelNode* m = addModel(liverName + " sphere", sphere, "AngleDistortionVertex", 0.0, 10.0, {0.8, 0.8, 0.8});
    Placement place{{0, 0, 0}, 1.0};
    if (beside) {
      place = besideLiver(liver);
      // Livers that overlap would put their spheres on top of each other.
      for (const Placement& other : placed)
        if (std::hypot(place.centre[0] - other.centre[0], place.centre[1] - other.centre[1],
                       place.centre[2] - other.centre[2]) < 1.1 * (place.radius + other.radius))
          place.centre[0] = other.centre[0] + 1.2 * (place.radius + other.radius);
      placed.push_back(place);
      placeBy(m, liverName + " sphere placement", place.radius, place.centre);
    }
    m->setAttribute("mapping.sphereOf", liverName);
    modelID = m->id();
    auto* lm = scene_->addNew<MarkupsNode>(scene_->uniqueName(liverName + " sphere landmarks"));
    // On the unit sphere, like the sphere's own points; the sphere's
    // placement transform (if any) draws them where the sphere is.
    for (Eigen::Index i = 0; i < landmarks.rows(); ++i)
      lm->addPoint({landmarks(i, 0), landmarks(i, 1), landmarks(i, 2)}, r.labels[size_t(i)]);
    const std::string placement = m->referenceID(role::Transform);
    if (!placement.empty()) lm->setReference(role::Transform, placement);
    lm->setLocked(true); // they follow from the map; moving them would mean nothing
    if (auto* d = MarkupsDisplayNode::SafeDownCast(lm->ensureDisplayNode())) {
      d->setLabelsVisible(true);
      // Glyph sizes are world mm: scaled with the sphere as it is shown (a unit sphere without placement).
      d->setGlyphSize(kSphereGlyphFraction * place.radius);
    }
    lm->setReference(role::LandmarksOf, m->id());
    landmarksID = lm->id();
  };
  addSphere(in.sourceName, r.sourceSphere, in.source.input, r.sourceSphereLandmarks, ids.sourceSphereID,
            ids.sourceSphereLandmarksID);
  addSphere(in.targetName, r.targetSphere, in.target.input, r.targetSphereLandmarks, ids.targetSphereID,
            ids.targetSphereLandmarksID);
  const double range = std::max(1.0, r.distanceMax);
  ModelNode* reg = addModel(in.sourceName + " registered", r.registered, "DistanceToTarget", -range, range, {0.9, 0.6, 0.4});
  ModelDisplayNode::SafeDownCast(reg->displayNode())->setColorMap("diverging");
  reg->setAttribute("mapping.registeredOnto", in.targetName);
  if (beside) {
    // It lies on the target liver: shown to the patient's right of it instead,
    // so its error colours are not hidden in the target's surface.
    double b[6];
    in.target.input->GetBounds(b);
    const double offset[3] = {-(b[1] - b[0]) - 20.0, 0.0, 0.0};
    placeBy(reg, in.sourceName + " registered placement", 1.0, offset);
  }
  ids.registeredID = reg->id();
  if (!beside) showInViews(ids, MappingShown::SourceSphere, MappingShown::TargetSphere);
  return ids;
}

void SphereMappingLogic::showInViews(const SphereMappingNodes& ids, MappingShown left, MappingShown right) {
  const std::pair<MappingShown, std::string> models[] = {
      {MappingShown::SourceSphere, ids.sourceSphereID}, {MappingShown::TargetSphere, ids.targetSphereID},
      {MappingShown::SourceLiver, ids.sourceModelID},   {MappingShown::TargetLiver, ids.targetModelID},
      {MappingShown::Registered, ids.registeredID}};
  UndoStep step(scene_, "Show in 3D views");
  for (const auto& [what, id] : models) {
    auto* model = ModelNode::SafeDownCast(scene_->nodeByID(id));
    if (!model) continue;
    const bool sphere = what == MappingShown::SourceSphere || what == MappingShown::TargetSphere;
    // Spheres are unit spheres about the origin: meaningless in the slice views.
    std::set<std::string> views;
    if (!sphere) views = {"axial", "sagittal", "coronal"};
    if (left == what) views.insert(kLeftThreeDView);
    if (right == what) views.insert(kRightThreeDView);
    std::vector<DisplayableNode*> shown{model};
    for (auto* lm : scene_->nodesOfType<MarkupsNode>())
      if (lm->referenceID(role::LandmarksOf) == id) shown.push_back(lm);
    for (DisplayableNode* n : shown) {
      DisplayNode* d = n->ensureDisplayNode();
      step.save(d);
      d->setViewNames(views);
      if (sphere) d->setVisible(!views.empty());
    }
  }
}

SphereMappingNodes SphereMappingLogic::run(const SphereMappingParameters& p, SphereMappingResult* result,
                                           Progress& progress) {
  const SphereMappingInput in = gather(p);
  const SphereMappingResult r = compute(in, progress);
  if (result) *result = r;
  return apply(in, r);
}

std::vector<std::pair<std::string, std::string>> SphereMappingLogic::reportRows(const SphereMappingResult& r) {
  const auto& s = r.sourceQuality;
  const auto& t = r.targetQuality;
  std::string labels;
  for (const auto& l : r.labels) labels += (labels.empty() ? "" : ",") + l;
  return {{"landmarks", labels},
          {"vertices (source)", std::to_string(r.sourceSphere ? r.sourceSphere->GetNumberOfPoints() : 0)},
          {"angle distortion mean ± sd (source), °", fmt(s.angleDistortionMean) + " ± " + fmt(s.angleDistortionSd)},
          {"angle distortion mean ± sd (target), °", fmt(t.angleDistortionMean) + " ± " + fmt(t.angleDistortionSd)},
          {"area distortion mean (source)", fmt(s.areaDistortionMean)},
          {"flipped triangles (source / target)", std::to_string(s.flippedTriangles) + " / " + std::to_string(t.flippedTriangles)},
          {"landmark mismatch before → after", fmt(r.before.mean) + " → " + fmt(r.after.mean)},
          {"mismatch after / mean edge", fmt(r.after.meanEdgeLength > 0 ? r.after.mean / r.after.meanEdgeLength : 0)},
          {"FLASH iterations", std::to_string(r.flashIterations)},
          {"distance to target mean / max, mm", fmt(r.distanceMean) + " / " + fmt(r.distanceMax)},
          {"unlocated vertices", std::to_string(r.unlocatedVertices)},
          {"seconds", fmt(r.seconds)}};
}

} // namespace hepatica
