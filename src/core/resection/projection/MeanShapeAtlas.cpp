#include "resection/projection/MeanShapeAtlas.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include <Eigen/Geometry>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStaticPointLocator.h>

#include "mapping/MapQuality.h"

namespace hepatica {

namespace {

struct Similarity {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity(); ///< scale * rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double scale = 1;
  Matrix3Xr apply(const Matrix3Xr& X) const {
    Matrix3Xr out = X * A.transpose();
    out.rowwise() += t.transpose();
    return out;
  }
};

/// The similarity (or rigid motion) taking `from` closest to `to`, row by row (Umeyama).
Similarity procrustes(const Matrix3Xr& from, const Matrix3Xr& to, bool scaling) {
  const Eigen::Matrix3Xd src = from.transpose(), dst = to.transpose();
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, scaling);
  Similarity s;
  s.A = T.topLeftCorner<3, 3>();
  s.t = T.topRightCorner<3, 1>();
  s.scale = std::cbrt(s.A.determinant());
  return s;
}

double centroidSize(const Matrix3Xr& X) {
  return std::sqrt((X.rowwise() - X.colwise().mean()).rowwise().squaredNorm().mean());
}

ProjectionRoute identityRoute(const MappedLiver& l) {
  LiverCorrespondence leg;
  leg.source = leg.target = l.mesh;
  leg.sourceSphere = leg.targetSphere = l.sphere;
  return ProjectionRoute{{leg}};
}

std::string checkInput(const AtlasInput& in, size_t landmarkCount) {
  if (!in.liver) return "no mapped liver";
  if (in.landmarks.size() != landmarkCount)
    return std::to_string(in.landmarks.size()) + " landmarks, the template has " + std::to_string(landmarkCount);
  for (int v : in.landmarks)
    if (v < 0 || v >= in.liver->mesh.vertexCount()) return "landmark vertex " + std::to_string(v) + " out of range";
  return {};
}

/// Generalised Procrustes of the corresponded vertex sets onto `frame`
/// (the previous mean: it fixes the atlas's position and orientation).
Matrix3Xr procrustesMean(const std::vector<Matrix3Xr>& sets, const Matrix3Xr& frame, const AtlasOptions& o) {
  Matrix3Xr mean = frame;
  double size = 0;
  for (const Matrix3Xr& s : sets) size += centroidSize(s);
  size /= double(sets.size());
  for (int round = 0; round < std::max(1, o.procrustesRounds); ++round) {
    Matrix3Xr sum = Matrix3Xr::Zero(frame.rows(), 3);
    for (const Matrix3Xr& s : sets) sum += procrustes(s, mean, o.scaling).apply(s);
    mean = sum / double(sets.size());
    // Back into the frame, at the livers' mean size (scaling shrinks a free mean round by round).
    mean = procrustes(mean, frame, false).apply(mean);
    if (o.scaling) {
      const Eigen::RowVector3d c = mean.colwise().mean();
      mean = ((mean.rowwise() - c) * (size / centroidSize(mean))).rowwise() + c;
    }
  }
  return mean;
}

} // namespace

int MeanShapeAtlas::usedCount() const {
  int n = 0;
  for (const AtlasMember& m : members) n += m.used;
  return n;
}

void dropRepeatedLandmarks(std::vector<std::vector<int>*> lists) {
  if (lists.empty()) return;
  std::vector<std::set<int>> seen(lists.size());
  std::vector<std::vector<int>> kept(lists.size());
  for (size_t k = 0; k < lists.front()->size(); ++k) {
    bool fresh = true;
    for (size_t i = 0; i < lists.size(); ++i) fresh = seen[i].insert((*lists[i])[k]).second && fresh;
    if (fresh)
      for (size_t i = 0; i < lists.size(); ++i) kept[i].push_back((*lists[i])[k]);
  }
  for (size_t i = 0; i < lists.size(); ++i) *lists[i] = kept[i];
}

size_t shapeMedoid(const std::vector<const TriMesh*>& meshes, Eigen::MatrixXd* pairwise,
                   std::vector<double>* meanDistance) {
  const size_t n = meshes.size();
  if (n < 2) throw std::invalid_argument("shape medoid: at least two livers are needed");
  std::vector<vtkSmartPointer<vtkStaticPointLocator>> loc(n);
  std::vector<vtkSmartPointer<vtkPolyData>> poly(n);
  std::vector<Eigen::RowVector3d> centre(n);
  for (size_t i = 0; i < n; ++i) {
    poly[i] = toPolyData(*meshes[i]);
    loc[i] = vtkSmartPointer<vtkStaticPointLocator>::New();
    loc[i]->SetDataSet(poly[i]);
    loc[i]->BuildLocator();
    centre[i] = meshes[i]->V.colwise().mean();
  }
  auto oneWay = [&](size_t a, size_t b) {
    double sum = 0;
    int count = 0;
    for (Eigen::Index i = 0; i < meshes[a]->V.rows(); i += 4, ++count) {
      const Eigen::RowVector3d q = meshes[a]->V.row(i) - centre[a] + centre[b];
      const vtkIdType j = loc[b]->FindClosestPoint(q.data());
      sum += (meshes[b]->V.row(j) - q).norm();
    }
    return sum / count;
  };
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(Eigen::Index(n), Eigen::Index(n));
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      d(Eigen::Index(i), Eigen::Index(j)) = d(Eigen::Index(j), Eigen::Index(i)) = 0.5 * (oneWay(i, j) + oneWay(j, i));
  std::vector<double> mean(n);
  for (size_t i = 0; i < n; ++i) mean[i] = d.row(Eigen::Index(i)).sum() / double(n - 1);
  if (pairwise) *pairwise = d;
  if (meanDistance) *meanDistance = mean;
  return size_t(std::min_element(mean.begin(), mean.end()) - mean.begin());
}

MeanShapeAtlas buildMeanShapeAtlas(const std::vector<AtlasInput>& livers, size_t templateIndex,
                                   const AtlasOptions& options, Progress& progress) {
  if (templateIndex >= livers.size())
    throw std::invalid_argument("atlas: template index " + std::to_string(templateIndex) + " out of range (" +
                                std::to_string(livers.size()) + " livers)");
  const AtlasInput& tmpl = livers[templateIndex];
  if (!tmpl.liver || tmpl.landmarks.empty())
    throw std::invalid_argument("atlas: the template " + tmpl.name + " needs a mapped liver and landmarks");
  MeanShapeAtlas out;
  out.templateIndex = templateIndex;
  out.atlas = *tmpl.liver;
  out.atlas.features = std::make_shared<ShapeFeatureCache>();
  out.landmarks = tmpl.landmarks;
  out.members.resize(livers.size());
  out.alignments.resize(livers.size());
  for (size_t i = 0; i < livers.size(); ++i) {
    out.members[i].name = livers[i].name;
    out.members[i].reason = checkInput(livers[i], tmpl.landmarks.size());
    out.members[i].used = out.members[i].reason.empty();
  }
  if (!out.members[templateIndex].used)
    throw std::invalid_argument("atlas: the template " + tmpl.name + ": " + out.members[templateIndex].reason);

  const int rounds = std::max(0, options.iterations);
  const double perRound = 1.0 / double(rounds + 1);
  for (int round = 0; round <= rounds; ++round) {
    const bool final = round == rounds;
    // Each used liver aligned to the current template; its positions at the template's vertices.
    std::vector<Matrix3Xr> corresponded;
    std::vector<size_t> owner;
    for (size_t i = 0; i < livers.size(); ++i) {
      if (!out.members[i].used) continue;
      const double at = perRound * (double(round) + double(i) / double(livers.size()));
      progress.report(at, (final ? "final alignment of " : "aligning ") + livers[i].name);
      Progress leg = progress.sub(at, at + perRound / double(livers.size()));
      try {
        ProjectionRoute r = round == 0 && i == templateIndex
                                ? identityRoute(out.atlas)
                                : alignToAtlas(out, *livers[i].liver, livers[i].landmarks, options.alignment, leg);
        corresponded.push_back(projectTargetPoints(r, out.atlas.mesh.V));
        owner.push_back(i);
        if (final) out.alignments[i] = std::move(r);
      } catch (const Cancelled&) {
        throw;
      } catch (const std::exception& e) {
        // One liver whose map cannot be aligned leaves the others' mean.
        out.members[i].used = false;
        out.members[i].reason = std::string(final ? "final alignment" : "alignment") + " failed: " + e.what();
      }
    }
    if (corresponded.size() < 2)
      throw std::invalid_argument("atlas: fewer than two livers could be aligned to the template " + tmpl.name);
    if (final) {
      // The distances of the livers to the atlas itself, each Procrustes-aligned onto it.
      for (size_t k = 0; k < owner.size(); ++k) {
        const Similarity s = procrustes(corresponded[k], out.atlas.mesh.V, options.scaling);
        const Eigen::VectorXd d = (s.apply(corresponded[k]) - out.atlas.mesh.V).rowwise().norm();
        AtlasMember& m = out.members[owner[k]];
        m.meanDistance = d.mean();
        m.rmsDistance = std::sqrt(d.squaredNorm() / double(d.size()));
        m.scale = s.scale;
      }
      break;
    }
    const Matrix3Xr mean = procrustesMean(corresponded, out.atlas.mesh.V, options);
    out.meanChange.push_back((mean - out.atlas.mesh.V).rowwise().norm().mean());
    TriMesh next = out.atlas.mesh;
    next.V = mean;
    progress.report(perRound * (double(round) + 1.0) - 1e-9, "mapping the mean shape");
    try {
      out.atlas = mapLiver(next, noProgress(), "mean shape");
    } catch (const FoldedMapError& e) {
      // Averaging can leave a few thin triangles the conformal map folds; the
      // previous sphere is still a bijective map of this connectivity, and the
      // very one the livers were corresponded through.
      out.warnings.push_back("round " + std::to_string(round + 1) + ": the mean shape's conformal map folds (" + e.what() +
                             "); kept the previous sphere");
      out.atlas.mesh = next;
      out.atlas.features = std::make_shared<ShapeFeatureCache>();
    }
    ++out.iterations;
  }
  progress.report(1.0, "atlas built from " + std::to_string(out.usedCount()) + " livers");
  return out;
}

ProjectionRoute alignToAtlas(const MeanShapeAtlas& atlas, const MappedLiver& liver, const std::vector<int>& landmarks,
                             const AlignmentOptions& options, Progress& progress) {
  if (landmarks.size() != atlas.landmarks.size())
    throw std::invalid_argument("atlas alignment: " + std::to_string(landmarks.size()) + " landmarks, the atlas has " +
                                std::to_string(atlas.landmarks.size()));
  std::vector<int> onLiver = landmarks, onAtlas = atlas.landmarks;
  dropRepeatedLandmarks({&onLiver, &onAtlas});
  return directRoute(liver, onLiver, atlas.atlas, onAtlas, options, progress);
}

Matrix3Xr throughAtlas(const ProjectionRoute& targetToAtlas, const ProjectionRoute& sourceToAtlas,
                       const Matrix3Xr& targetPoints) {
  return projectTargetPoints(sourceToAtlas, pullBackSourcePoints(targetToAtlas, targetPoints));
}

AnnotationTransfer annotationsOntoAtlas(const MeanShapeAtlas& atlas, const std::vector<std::vector<Vec3>>& pointsPerInput) {
  if (pointsPerInput.size() != atlas.members.size())
    throw std::invalid_argument("atlas annotations: " + std::to_string(pointsPerInput.size()) + " point lists for " +
                                std::to_string(atlas.members.size()) + " livers");
  AnnotationTransfer out;
  for (size_t i = 0; i < pointsPerInput.size(); ++i) {
    const std::vector<Vec3>& pts = pointsPerInput[i];
    if (!atlas.members[i].used || pts.empty()) {
      out.perAtlas.emplace_back();
      out.failures.push_back(atlas.members[i].name + ": " +
                             (atlas.members[i].used ? std::string("no annotated points") : atlas.members[i].reason));
      continue;
    }
    Matrix3Xr m(Eigen::Index(pts.size()), 3);
    for (size_t k = 0; k < pts.size(); ++k) m.row(Eigen::Index(k)) << pts[k][0], pts[k][1], pts[k][2];
    const Matrix3Xr moved = pullBackSourcePoints(atlas.alignments[i], m);
    std::vector<Vec3> onAtlas(pts.size());
    for (size_t k = 0; k < pts.size(); ++k) onAtlas[k] = {moved(Eigen::Index(k), 0), moved(Eigen::Index(k), 1), moved(Eigen::Index(k), 2)};
    out.perAtlas.push_back(std::move(onAtlas));
  }
  return out;
}

} // namespace hepatica
