#include "landmarks/LandmarkProposal.h"
#include "landmarks/SurfacePoint3d.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include "landmarks/RidgeNotch.h"
#include "scene/MarkupsNode.h"

namespace hepatica {

using nlohmann::json;

namespace {

// Third-moment components of ShapeMoments::third and how often each occurs in the full tensor.
const int kThirdIndex[10][3] = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 1, 1}, {0, 1, 2},
                                {0, 2, 2}, {1, 1, 1}, {1, 1, 2}, {1, 2, 2}, {2, 2, 2}};
const double kThirdMultiplicity[10] = {1, 3, 3, 3, 6, 3, 1, 3, 3, 1};

double thirdNorm(const Eigen::Matrix<double, 10, 1>& t) {
  double s = 0;
  for (int c = 0; c < 10; ++c) s += kThirdMultiplicity[c] * t[c] * t[c];
  return std::sqrt(s);
}

// Learned on the 108 LiTS livers of tsmcn-liver-meshes (RAS -> LPS), axes
// signed by their patient frame: `landmark_proposal_bench --learn-frame`
// prints both (docs/landmarks.md "Frame from the shape").
const Eigen::Matrix<double, 10, 1> kLiverThirdMoments =
    (Eigen::Matrix<double, 10, 1>() << 0.1739, 0.0596, -0.2565, -0.1679, -0.0897, -0.1814, -0.0414, -0.0579, 0.0529, 0.3942)
        .finished();
// Rounded to 4 digits, so made a rotation again.
const Eigen::Matrix3d kPrincipalToPatient = [] {
  Eigen::Matrix3d k;
  k << 0.7854, -0.5479, 0.2878, 0.3057, 0.7478, 0.5894, -0.5382, -0.3749, 0.7549;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(k, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return Eigen::Matrix3d(svd.matrixU() * svd.matrixV().transpose());
}();

// chooseProposalFrame: below this agreement the shape frame is not trusted
// (the phantom livers: 0.21-0.33, real CT livers: 0.33 once, else >= 0.49);
// beyond this angle the file's axes are not taken for the patient's.
constexpr double kLiverLikeAgreement = 0.4;
constexpr double kFileFrameTolerance = 60.0;

Eigen::Vector3d vec3(const json& v) { return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()}; }

} // namespace

Eigen::MatrixX3d outwardVertexNormals(vtkPolyData* s) {
  const vtkIdType n = s->GetNumberOfPoints();
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(n, 3);
  double volume = 0;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < s->GetNumberOfCells(); ++c) {
    s->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != 3) continue;
    const Eigen::Vector3d a = pointOf(s, ids->GetId(0)), b = pointOf(s, ids->GetId(1)), d = pointOf(s, ids->GetId(2));
    const Eigen::Vector3d area2 = (b - a).cross(d - a);
    volume += a.dot(b.cross(d));
    for (int k = 0; k < 3; ++k) N.row(ids->GetId(k)) += area2.transpose();
  }
  if (volume < 0) N = -N;
  for (vtkIdType i = 0; i < n; ++i) {
    const double len = N.row(i).norm();
    if (len > 0) N.row(i) /= len;
  }
  return N;
}

std::string toString(ProposalFrame frame) {
  switch (frame) {
  case ProposalFrame::Patient: return "patient";
  case ProposalFrame::Shape: return "shape";
  case ProposalFrame::PrincipalAxes: return "principal-axes";
  case ProposalFrame::Auto: return "auto";
  }
  return "patient";
}

ProposalFrame proposalFrameFromString(const std::string& name) {
  for (ProposalFrame f : {ProposalFrame::Patient, ProposalFrame::Shape, ProposalFrame::PrincipalAxes, ProposalFrame::Auto})
    if (name == toString(f)) return f;
  throw std::invalid_argument("unknown landmark frame '" + name + "' (patient, shape, principal-axes, auto)");
}

ShapeMoments shapeMoments(vtkPolyData* surface) {
  // Edge midpoints, a third of the triangle's area each: exact for the
  // second moments, and the same rule on a moved copy (what invariance needs).
  std::vector<std::pair<Eigen::Vector3d, double>> samples;
  vtkNew<vtkIdList> ids;
  double area = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (vtkIdType c = 0; c < surface->GetNumberOfCells(); ++c) {
    surface->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != 3) continue;
    const Eigen::Vector3d a = pointOf(surface, ids->GetId(0)), b = pointOf(surface, ids->GetId(1)),
                          d = pointOf(surface, ids->GetId(2));
    const double w = 0.5 * (b - a).cross(d - a).norm() / 3.0;
    for (const Eigen::Vector3d& m : {Eigen::Vector3d(0.5 * (a + b)), Eigen::Vector3d(0.5 * (b + d)), Eigen::Vector3d(0.5 * (d + a))}) {
      samples.emplace_back(m, w);
      centre += w * m;
      area += w;
    }
  }
  if (!(area > 0)) throw std::invalid_argument("surface has no triangle with an area");
  ShapeMoments out;
  out.centre = centre / area;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& [p, w] : samples) cov += w * (p - out.centre) * (p - out.centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / area);
  for (int k = 0; k < 3; ++k) { // decreasing spread
    out.axes.col(k) = eig.eigenvectors().col(2 - k);
    out.spread[k] = std::sqrt(std::max(0.0, eig.eigenvalues()[2 - k]));
  }
  out.axes.col(2) = out.axes.col(0).cross(out.axes.col(1));
  out.third.setZero();
  for (const auto& [p, w] : samples) {
    const Eigen::Vector3d y = (out.axes.transpose() * (p - out.centre)).cwiseQuotient(out.spread.cwiseMax(1e-12));
    for (int c = 0; c < 10; ++c) out.third[c] += w * y[kThirdIndex[c][0]] * y[kThirdIndex[c][1]] * y[kThirdIndex[c][2]];
  }
  out.third /= area;
  return out;
}

Eigen::Matrix3d signedPrincipalAxes(const ShapeMoments& m, const Eigen::Matrix<double, 10, 1>& reference,
                                    Eigen::Vector2d* agreement) {
  // Flipping axes i and j keeps the frame right-handed and multiplies each
  // third moment by the signs of its indices.
  static const int kSigns[4][3] = {{1, 1, 1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}};
  std::vector<std::pair<double, int>> score;
  const double norm = std::max(1e-12, thirdNorm(m.third) * thirdNorm(reference));
  for (int s = 0; s < 4; ++s) {
    double dot = 0;
    for (int c = 0; c < 10; ++c) {
      const int* ijk = kThirdIndex[c];
      dot += kThirdMultiplicity[c] * kSigns[s][ijk[0]] * kSigns[s][ijk[1]] * kSigns[s][ijk[2]] * m.third[c] * reference[c];
    }
    score.emplace_back(dot / norm, s);
  }
  std::sort(score.rbegin(), score.rend());
  if (agreement) *agreement = {score[0].first, score[1].first};
  Eigen::Matrix3d e = m.axes;
  for (int k = 0; k < 3; ++k) e.col(k) *= kSigns[score[0].second][k];
  return e;
}

const Eigen::Matrix<double, 10, 1>& liverThirdMoments() { return kLiverThirdMoments; }
const Eigen::Matrix3d& principalToPatient() { return kPrincipalToPatient; }

Eigen::Matrix3d shapeAxes(const ShapeMoments& m) {
  return signedPrincipalAxes(m, kLiverThirdMoments) * kPrincipalToPatient;
}

FrameChoice chooseProposalFrame(vtkPolyData* surface, ProposalFrame requested) {
  FrameChoice c;
  c.frame = requested;
  if (requested != ProposalFrame::Auto) return c;
  const ShapeMoments m = shapeMoments(surface);
  Eigen::Vector2d agreement;
  signedPrincipalAxes(m, kLiverThirdMoments, &agreement);
  c.agreement = agreement[0];
  const Eigen::Matrix3d axes = shapeAxes(m);
  c.angleToFile = std::acos(std::clamp((axes.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
  char text[200];
  if (c.agreement >= kLiverLikeAgreement && c.angleToFile > kFileFrameTolerance) {
    c.frame = ProposalFrame::Shape;
    std::snprintf(text, sizeof text, "the file's axes are %.0f deg from the liver's frame estimated from its shape: "
                                     "read in the shape frame", c.angleToFile);
  } else {
    c.frame = ProposalFrame::Patient;
    if (c.agreement < kLiverLikeAgreement)
      std::snprintf(text, sizeof text, "the shape's moments are not clearly a liver's (agreement %.2f): read in the "
                                       "file's axes as L, P, S", c.agreement);
    else
      std::snprintf(text, sizeof text, "the file's axes agree with the liver's frame estimated from its shape (%.0f deg): "
                                       "read in the file's axes as L, P, S", c.angleToFile);
  }
  c.reason = text;
  return c;
}

FrameChoice choosePairFrame(vtkPolyData* surface, vtkPolyData* other, ProposalFrame requested) {
  FrameChoice mine = chooseProposalFrame(surface, requested);
  if (requested != ProposalFrame::Auto) return mine;
  const FrameChoice theirs = chooseProposalFrame(other, requested);
  if (mine.frame == theirs.frame) {
    mine.reason += "; the other liver of the pair too";
    return mine;
  }
  mine.frame = ProposalFrame::Shape;
  mine.reason = std::string("the pair's livers would be read in different frames (this one: ") + mine.reason +
                "; the other: " + theirs.reason + "): both read in the shape frame";
  return mine;
}

SurfaceFrame surfaceFrame(vtkPolyData* surface, ProposalFrame requested) {
  const ProposalFrame frame = chooseProposalFrame(surface, requested).frame;
  const bool principalAxes = frame == ProposalFrame::PrincipalAxes;
  const vtkIdType n = surface->GetNumberOfPoints();
  if (n < 4) throw std::invalid_argument("surface has fewer than 4 points");
  SurfaceFrame f;
  f.centre.setZero();
  for (vtkIdType i = 0; i < n; ++i) f.centre += pointOf(surface, i);
  f.centre /= double(n);
  f.axes.setIdentity();
  if (frame == ProposalFrame::Shape) {
    const ShapeMoments m = shapeMoments(surface);
    f.centre = m.centre;
    f.axes = shapeAxes(m);
  } else if (principalAxes) {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (vtkIdType i = 0; i < n; ++i) {
      const Eigen::Vector3d d = pointOf(surface, i) - f.centre;
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    // Greedy matching: the LPS axis an eigenvector is most aligned with gets it.
    std::vector<bool> usedAxis(3, false), usedVec(3, false);
    for (int round = 0; round < 3; ++round) {
      int bestA = -1, bestV = -1;
      double best = -1;
      for (int a = 0; a < 3; ++a)
        for (int v = 0; v < 3; ++v)
          if (!usedAxis[a] && !usedVec[v] && std::abs(eig.eigenvectors()(a, v)) > best)
            best = std::abs(eig.eigenvectors()(a, v)), bestA = a, bestV = v;
      usedAxis[bestA] = usedVec[bestV] = true;
      Eigen::Vector3d e = eig.eigenvectors().col(bestV);
      if (e[bestA] < 0) e = -e;
      f.axes.col(bestA) = e;
    }
  }
  f.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  f.hi = -f.lo;
  for (vtkIdType i = 0; i < n; ++i) {
    const Eigen::Vector3d q = f.axes.transpose() * (pointOf(surface, i) - f.centre);
    f.lo = f.lo.cwiseMin(q), f.hi = f.hi.cwiseMax(q);
  }
  return f;
}

Eigen::VectorXd surfaceConcavity(vtkPolyData* surface, double radius) {
  const vtkIdType n = surface->GetNumberOfPoints();
  const Eigen::MatrixX3d N = outwardVertexNormals(surface);
  vtkNew<vtkStaticPointLocator> locator;
  locator->SetDataSet(surface);
  locator->BuildLocator();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  vtkNew<vtkIdList> near;
  for (vtkIdType i = 0; i < n; ++i) {
    const Eigen::Vector3d p = pointOf(surface, i);
    locator->FindPointsWithinRadius(radius, p.data(), near);
    double sum = 0;
    for (vtkIdType k = 0; k < near->GetNumberOfIds(); ++k) sum += (pointOf(surface, near->GetId(k)) - p).dot(N.row(i));
    if (near->GetNumberOfIds() > 1) c[i] = sum / double(near->GetNumberOfIds() - 1) / radius;
  }
  return c;
}

double defaultCurvatureRadius(const SurfaceFrame& frame) { return 0.05 * (frame.hi - frame.lo).norm(); }

std::vector<LandmarkProposal> proposeLandmarks(vtkPolyData* surface, const LandmarkTemplate& t,
                                               const ProposalOptions& options, Progress& progress) {
  const SurfaceLocator locator(surface); // validates the surface
  const SurfaceFrame frame = surfaceFrame(surface, options.frame);
  const vtkIdType n = surface->GetNumberOfPoints();
  progress.report(0.1, "normals and concavity");
  const Eigen::MatrixX3d N = outwardVertexNormals(surface);
  const double radius = options.curvatureRadius > 0 ? options.curvatureRadius : defaultCurvatureRadius(frame);
  Eigen::VectorXd concavity;
  const bool needConcavity = std::any_of(t.landmarks.begin(), t.landmarks.end(), [](const LandmarkDefinition& d) {
    const std::string text = d.proposal.dump(); // nested "near" rules included
    return text.find("\"concave\"") != std::string::npos || text.find("\"convex\"") != std::string::npos;
  });
  if (needConcavity) concavity = surfaceConcavity(surface, radius);
  progress.report(0.5, "anterior ridge");
  const bool needRidge = std::any_of(t.landmarks.begin(), t.landmarks.end(), [](const LandmarkDefinition& d) {
    const std::string text = d.proposal.dump();
    return text.find("\"ridge\"") != std::string::npos || text.find("\"notch\"") != std::string::npos;
  });
  AnteriorRidge ridge;
  std::vector<char> onRidge(size_t(n), 0);
  std::vector<double> indentation(size_t(n), -std::numeric_limits<double>::infinity());
  if (needRidge) {
    ridge = traceAnteriorRidge(surface, frame, options.ridge);
    const std::vector<double> depth = ridgeIndentation(surface, N, ridge.path, ridge.arc, options.notchWindow);
    for (size_t k = 0; k < ridge.path.size(); ++k) onRidge[size_t(ridge.path[k])] = 1, indentation[size_t(ridge.path[k])] = depth[k];
  }
  progress.report(0.8, "landmark rules");

  Eigen::MatrixX3d Q(n, 3), U(n, 3); // frame mm, frame [0, 1]
  for (vtkIdType i = 0; i < n; ++i) {
    Q.row(i) = (frame.axes.transpose() * (pointOf(surface, i) - frame.centre)).transpose();
    U.row(i) = (Q.row(i) - frame.lo.transpose()).cwiseQuotient((frame.hi - frame.lo).transpose());
  }
  static const char* axisNames[3] = {"L", "P", "S"};

  std::map<std::string, int> placedSoFar; // label -> vertex, for "near" rules
  // The best vertex for a rule (-1 when it names no objective); `note` says how it was relaxed.
  std::function<int(const json&, std::string&)> solve = [&](const json& rule, std::string& note) -> int {
    const std::string objective = rule.value("objective", "");
    if (objective.empty()) return -1;
    const json near = rule.value("near", json::object());
    int nearVertex = -1;
    if (near.contains("rule")) {
      std::string inner;
      nearVertex = solve(near["rule"], inner);
    } else if (near.contains("label")) {
      auto it = placedSoFar.find(near["label"].get<std::string>());
      if (it != placedSoFar.end()) nearVertex = it->second;
      else note += "rule refers to landmark '" + near["label"].get<std::string>() + "', which has no proposal before this one; ignored. ";
    }
    const double nearRadius = near.value("radius", 0.0);
    // "axis": the distance along one frame axis only (a slab: "above the notch").
    int nearAxis = -1;
    for (int a = 0; a < 3; ++a)
      if (near.value("axis", "") == axisNames[a]) nearAxis = a;
    const json region = rule.value("region", json::object());
    const bool withNormal = rule.contains("normal");
    const Eigen::Vector3d normal = withNormal ? Eigen::Vector3d(frame.axes * vec3(rule["normal"]).normalized())
                                              : Eigen::Vector3d::Zero();
    const double minNormal = rule.value("minNormal", 0.0);
    // A notch is a place on the ridge; without a ridge path the rule falls back to the region.
    const bool alongRidge = (rule.value("on", "") == "ridge" || objective == "notch") && !ridge.path.empty();
    if ((rule.value("on", "") == "ridge" || objective == "notch") && ridge.path.empty())
      note += "no anterior ridge was traced; the rule's region used. ";
    auto inRegion = [&](int i) {
      if (alongRidge && !onRidge[size_t(i)]) return false;
      if (nearVertex >= 0 && (nearAxis >= 0 ? std::abs(Q(i, nearAxis) - Q(nearVertex, nearAxis))
                                            : (pointOf(surface, i) - pointOf(surface, nearVertex)).norm()) > nearRadius)
        return false;
      for (int a = 0; a < 3; ++a)
        if (region.contains(axisNames[a]) &&
            (U(i, a) < region[axisNames[a]][0].get<double>() || U(i, a) > region[axisNames[a]][1].get<double>()))
          return false;
      return true;
    };
    std::vector<int> candidates;
    for (int pass = 0; pass < 3 && candidates.empty(); ++pass) {
      for (int i = 0; i < int(n); ++i)
        if ((pass == 2 || inRegion(i)) && (pass >= 1 || !withNormal || N.row(i).dot(normal) >= minNormal))
          candidates.push_back(i);
      if (pass == 1 && withNormal && !candidates.empty()) note += "no vertex with the rule's normal in the region; normal ignored. ";
      if (pass == 2) note += "no vertex in the rule's region; whole surface used. ";
    }
    std::function<double(int)> score; // higher is better
    if (objective == "extreme") {
      const Eigen::Vector3d dir = vec3(rule["direction"]).normalized();
      score = [&Q, dir](int i) { return Q.row(i).dot(dir); };
    } else if (objective == "nearest") {
      const Eigen::Vector3d anchor = vec3(rule["anchor"]);
      score = [&U, anchor](int i) { return -(U.row(i).transpose() - anchor).squaredNorm(); };
    } else if (objective == "notch") {
      if (!alongRidge && concavity.size() == 0) concavity = surfaceConcavity(surface, radius);
      score = [&indentation, &concavity, alongRidge](int i) { return alongRidge ? indentation[size_t(i)] : concavity[i]; };
    } else {
      const double sign = objective == "concave" ? 1.0 : -1.0;
      score = [&concavity, sign](int i) { return sign * concavity[i]; };
    }
    if (rule.contains("bias")) {
      // A gentle preference (e.g. "the lower one") added to any objective, in u units.
      const Eigen::Vector3d dir = vec3(rule["bias"]["direction"]);
      const double w = rule["bias"].value("weight", 0.0);
      score = [&U, dir, w, base = score](int i) { return base(i) + w * U.row(i).dot(dir); };
    }
    return *std::max_element(candidates.begin(), candidates.end(), [&](int a, int b) { return score(a) < score(b); });
  };

  std::vector<LandmarkProposal> out;
  for (const LandmarkDefinition& d : t.landmarks) {
    LandmarkProposal p;
    p.label = d.label, p.name = d.name;
    p.vertex = solve(d.proposal, p.note);
    if (p.vertex < 0) {
      p.note = "the template has no proposal rule for this landmark";
    } else {
      const Eigen::Vector3d v = pointOf(surface, p.vertex);
      p.point = locator.closest({v[0], v[1], v[2]});
      placedSoFar[p.label] = p.vertex;
    }
    if (!p.note.empty() && p.note.back() == ' ') p.note.pop_back();
    out.push_back(p);
  }
  progress.report(1.0, "proposed");
  return out;
}

std::vector<ProposalDistance> proposalDistances(const std::vector<LandmarkProposal>& proposals, const MarkupsNode& placed) {
  std::vector<ProposalDistance> out;
  for (const auto& p : proposals) {
    const int i = placed.pointIndexByLabel(p.label);
    if (!p.valid() || i < 0 || placed.point(i).status != PositionStatus::Defined) continue;
    const Vec3& q = placed.point(i).position;
    const double d = std::sqrt(std::pow(q[0] - p.point.position[0], 2) + std::pow(q[1] - p.point.position[1], 2) +
                               std::pow(q[2] - p.point.position[2], 2));
    out.push_back({p.label, d});
  }
  return out;
}

} // namespace hepatica
