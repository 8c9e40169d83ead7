#include "resection/projection/ProjectionStudy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mapping/MappingPipeline.h"
#include "resection/projection/CurveFeatureRefinement.h"
#include "resection/projection/NotchAnchoredCurve.h"
#include "scene/MarkupsNode.h"

namespace hepatica {

namespace {

std::vector<Vec3> definedPoints(const MarkupsNode& n) {
  std::vector<Vec3> out;
  for (const ControlPoint& p : n.points())
    if (p.status == PositionStatus::Defined) out.push_back(p.position);
  return out;
}

void addOnce(std::vector<std::string>& to, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    if (std::find(to.begin(), to.end(), w) == to.end()) to.push_back(w);
}

/// The farthest point from the surface's vertices (a cheap bound on how far off the surface it is).
double farthestFromVertices(const std::vector<Vec3>& pts, const TriMesh& m) {
  double worst = 0;
  for (const Vec3& p : pts) {
    const Eigen::RowVector3d q(p[0], p[1], p[2]);
    worst = std::max(worst, std::sqrt((m.V.rowwise() - q).rowwise().squaredNorm().minCoeff()));
  }
  return worst;
}

void checkCurves(const ProjectionStudyInput& in, std::vector<std::string>& warnings) {
  const double tolerance = 2.0 * meanEdgeLength(in.target->mesh.V, in.target->mesh.F);
  bool any = false;
  for (const auto& curve : in.targetCurves) {
    const std::vector<Vec3> pts = definedPoints(*curve);
    if (pts.empty()) {
      warnings.push_back(curve->name() + ": no defined points, skipped");
      continue;
    }
    any = true;
    const double off = farthestFromVertices(pts, in.target->mesh);
    if (off > tolerance)
      warnings.push_back(curve->name() + ": a point lies " + std::to_string(off) +
                         " mm from the target surface; snapped to the closest surface point");
  }
  if (!any && !in.targetCurves.empty()) throw std::invalid_argument("target curves: no curve with defined points");
}

/// Landmark vertices of the three livers for one subset, in one label order.
struct SubsetLandmarks {
  std::vector<std::string> labels;
  std::vector<int> source, target, reference;
};

/// The reference's points for `labels`, by label only: a position on the
/// reference need not be the same anatomical point as on the other two.
Matrix3Xr referencePoints(const ProjectionStudyInput& in, const std::vector<std::string>& labels) {
  const LabeledPoints& r = in.referenceLandmarks;
  Matrix3Xr out(Eigen::Index(labels.size()), 3);
  std::vector<std::string> missing;
  for (size_t k = 0; k < labels.size(); ++k) {
    const auto it = std::find(r.labels.begin(), r.labels.end(), labels[k]);
    if (it == r.labels.end()) {
      missing.push_back("'" + labels[k] + "'");
      continue;
    }
    if (std::find(it + 1, r.labels.end(), labels[k]) != r.labels.end())
      throw std::invalid_argument(in.referenceLandmarksName + ": landmark label '" + labels[k] + "' occurs twice");
    out.row(Eigen::Index(k)) = r.points.row(it - r.labels.begin());
  }
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw std::invalid_argument(in.referenceLandmarksName + ": no landmark labelled " + list +
                                " (the reference needs every landmark of the subset, matched by label)");
  }
  return out;
}

SubsetLandmarks subsetLandmarks(const ProjectionStudyInput& in, const LandmarkSubset& subset,
                                std::vector<std::string>& warnings) {
  SubsetLandmarks out;
  LandmarkPairs st;
  try {
    st = matchLandmarks(in.sourceLandmarks, in.targetLandmarks, subset.entries);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(in.sourceLandmarksName + " / " + in.targetLandmarksName + ", subset " + subset.name +
                                ": " + e.what());
  }
  out.labels = st.labels;
  std::vector<std::string> snap;
  out.source = landmarkVertices(in.source->mesh, st.source, st.labels, snap);
  out.target = landmarkVertices(in.target->mesh, st.target, st.labels, snap);
  if (in.reference) {
    const Matrix3Xr onReference = referencePoints(in, st.labels);
    out.reference = landmarkVertices(in.reference->mesh, onReference, st.labels, snap);
  }
  addOnce(warnings, snap);
  return out;
}

/// Each projected curve named like a model's curve, refined on the source by that model (CurveFeatureRefinement.h).
/// `anchoredEnd[k]`: the end(s) of curve k anchored on the notch (CurveRefinementOptions::anchoredEnd).
void refineByModels(const ProjectionStudyInput& in, const std::vector<vtkSmartPointer<MarkupsNode>>& kept,
                    const std::vector<int>& anchoredEnd, std::vector<std::vector<Vec3>>& moved, SubsetProjection& r,
                    std::vector<std::string>& warnings) {
  if (in.curveModels.empty()) return;
  const ShapeFeatures features = curveFeatures(in.source->mesh);
  for (size_t k = 0; k < kept.size(); ++k)
    for (const CurveLikelihoodModel& m : in.curveModels) {
      if (m.curve != kept[k]->name()) continue;
      try {
        CurveRefinementOptions options = in.curveRefinement;
        options.anchoredEnd = anchoredEnd[k];
        moved[k] = refineCurve(in.source->mesh, m.probability(features), moved[k], options).curve;
        r.refined.push_back(m.curve);
      } catch (const std::invalid_argument& e) {
        warnings.push_back(kept[k]->name() + ": not refined: " + e.what());
      }
      break;
    }
}

/// Both livers' proposed ligament ends, when some curve is to be anchored on them.
struct StudyAnchors {
  bool wanted = false;
  LigamentEnds source, target;
};

StudyAnchors studyAnchors(const ProjectionStudyInput& in) {
  StudyAnchors a;
  for (const std::string& name : in.notchAnchoredCurves)
    if (std::none_of(in.targetCurves.begin(), in.targetCurves.end(), [&](const auto& c) { return c->name() == name; }))
      throw std::invalid_argument("notch anchor: no target curve named '" + name + "'");
  if (in.notchAnchoredCurves.empty()) return a;
  a.wanted = true;
  a.source = proposedLigamentEnds(in.source->mesh, "source liver");
  a.target = proposedLigamentEnds(in.target->mesh, "target liver");
  return a;
}

/// The projected curves named in notchAnchoredCurves put on the source's ligament ends; the anchored end per curve.
std::vector<int> anchorCurves(const ProjectionStudyInput& in, const StudyAnchors& a,
                              const std::vector<vtkSmartPointer<MarkupsNode>>& kept,
                              const std::vector<std::vector<Vec3>>& curves, std::vector<std::vector<Vec3>>& moved,
                              SubsetProjection& r) {
  std::vector<int> ends(kept.size(), -1);
  if (!a.wanted) return ends;
  const auto& names = in.notchAnchoredCurves;
  for (size_t k = 0; k < kept.size(); ++k) {
    if (std::find(names.begin(), names.end(), kept[k]->name()) == names.end() || curves[k].size() < 2) continue;
    AnchoredProjection p = anchorOnLigamentEnds(in.source->mesh, a.source, a.target, curves[k], moved[k],
                                                in.anchorSuperiorEnd);
    moved[k] = std::move(p.curve), ends[k] = p.anchoredEnd;
    r.anchored.push_back(kept[k]->name());
  }
  return ends;
}

SubsetProjection projectSubset(const ProjectionStudyInput& in, const StudyAnchors& anchors, const LandmarkSubset& subset,
                               std::vector<std::string>& warnings, Progress& progress) {
  const SubsetLandmarks lm = subsetLandmarks(in, subset, warnings);
  SubsetProjection r;
  r.subset = subset.name;
  r.labels = lm.labels;
  r.route = in.reference ? referenceRoute(*in.source, lm.source, *in.reference, lm.reference, *in.target, lm.target,
                                          in.alignment, progress)
                         : directRoute(*in.source, lm.source, *in.target, lm.target, in.alignment, progress);
  for (size_t leg = 0; leg < r.route.legs.size(); ++leg)
    for (const std::string& w : r.route.legs[leg].warnings)
      warnings.push_back(subset.name + (r.route.throughReference() ? (leg == 0 ? " (reference onto target)" : " (source onto reference)") : "") +
                         ": " + w);
  std::vector<vtkSmartPointer<MarkupsNode>> kept;
  std::vector<std::vector<Vec3>> curves;
  for (const auto& curve : in.targetCurves) {
    std::vector<Vec3> pts = definedPoints(*curve);
    if (pts.empty()) continue;
    kept.push_back(curve);
    curves.push_back(std::move(pts));
  }
  std::vector<std::vector<Vec3>> moved = projectTargetCurves(r.route, curves);
  const std::vector<int> anchoredEnd = anchorCurves(in, anchors, kept, curves, moved, r);
  refineByModels(in, kept, anchoredEnd, moved, r, warnings);
  std::vector<CurveDistance> stats;
  for (size_t k = 0; k < kept.size(); ++k) {
    auto out = vtkSmartPointer<MarkupsNode>::Take(MarkupsNode::New());
    out->setName(kept[k]->name());
    out->setType(kept[k]->type());
    for (const Vec3& p : moved[k]) out->addPoint(p);
    r.projected.push_back(out);
    for (const auto& own : in.sourceCurves) {
      if (own->name() != kept[k]->name()) continue;
      const std::vector<Vec3> ownPts = definedPoints(*own);
      if (ownPts.empty()) continue;
      r.distances.push_back({kept[k]->name(), curveDistance(moved[k], ownPts)});
      stats.push_back(r.distances.back().distance);
      break;
    }
  }
  r.average = averageDistance(stats);
  return r;
}

} // namespace

ProjectionStudy runProjectionStudy(const ProjectionStudyInput& in, Progress& progress) {
  if (!in.source || !in.target) throw std::invalid_argument("projection: a source and a target liver are needed");
  ProjectionStudy study;
  study.throughReference = in.reference != nullptr;
  checkCurves(in, study.warnings);
  const StudyAnchors anchors = studyAnchors(in);
  const std::vector<LandmarkSubset> subsets = in.subsets.empty() ? std::vector<LandmarkSubset>{LandmarkSubset{}} : in.subsets;
  for (size_t s = 0; s < subsets.size(); ++s) {
    const double step = 1.0 / double(subsets.size());
    Progress part = progress.sub(step * double(s), step * double(s + 1));
    study.subsets.push_back(projectSubset(in, anchors, subsets[s], study.warnings, part));
  }
  return study;
}

plot::Figure subsetChart(const ProjectionStudy& study) {
  plot::Panel panel;
  panel.title = study.throughReference ? "Projected vs own curves (through the reference)" : "Projected vs own curves";
  panel.xLabel = "curve";
  panel.yLabel = "distance (mm)";
  for (const SubsetProjection& s : study.subsets)
    for (const NamedDistance& d : s.distances)
      if (std::find(panel.categories.begin(), panel.categories.end(), d.curve) == panel.categories.end())
        panel.categories.push_back(d.curve);
  // The RMS is a second bar, not a whisker: it is not a spread around the
  // mean (RMS >= mean always), and the tables report both side by side.
  for (size_t s = 0; s < study.subsets.size(); ++s)
    for (int stat = 0; stat < 2; ++stat) {
      plot::BarSeries bars;
      bars.name = study.subsets[s].subset + (stat ? " rms" : " mean");
      bars.color = plot::paletteColor(int(2 * s) + stat);
      for (const std::string& curve : panel.categories) {
        double v = 0.0;
        for (const NamedDistance& d : study.subsets[s].distances)
          if (d.curve == curve) v = stat ? d.distance.rms : d.distance.mean;
        bars.values.push_back(v);
      }
      panel.bars.push_back(bars);
    }
  panel.yMin = 0.0;
  plot::Figure figure;
  figure.title = "Landmark subsets";
  figure.columns = 1;
  figure.panelWidth = std::max(480, 120 * int(panel.categories.size() * study.subsets.size()));
  figure.panels.push_back(panel);
  return figure;
}

} // namespace hepatica
