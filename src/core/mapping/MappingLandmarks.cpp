#include "mapping/MappingLandmarks.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "scene/MarkupsNode.h"

namespace hepatica {

LabeledPoints labeledPoints(const std::vector<const MarkupsNode*>& nodes) {
  LabeledPoints out;
  std::vector<Eigen::Vector3d> pts;
  for (const MarkupsNode* node : nodes)
    for (const ControlPoint& p : node->points()) {
      if (p.status != PositionStatus::Defined) continue;
      out.labels.push_back(p.label);
      pts.emplace_back(p.position[0], p.position[1], p.position[2]);
    }
  out.points.resize(Eigen::Index(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) out.points.row(Eigen::Index(i)) = pts[i].transpose();
  return out;
}

namespace {

std::map<std::string, int> labelIndex(const LabeledPoints& p, const char* side) {
  std::map<std::string, int> index;
  for (size_t i = 0; i < p.labels.size(); ++i)
    if (!index.emplace(p.labels[i], int(i)).second)
      throw std::invalid_argument(std::string("label '") + p.labels[i] + "' occurs twice in the " + side + " landmarks");
  return index;
}

int resolve(const std::string& entry, const std::map<std::string, int>& index, const LabeledPoints& p, const char* side) {
  auto it = index.find(entry);
  if (it != index.end()) return it->second;
  try {
    size_t used = 0;
    const int k = std::stoi(entry, &used);
    if (used == entry.size() && k >= 1 && k <= int(p.labels.size())) return k - 1;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument("landmark subset entry '" + entry + "' is neither a label nor a position of the " + side +
                              " landmarks (" + std::to_string(p.labels.size()) + " points)");
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

} // namespace

LandmarkPairs matchLandmarks(const LabeledPoints& source, const LabeledPoints& target, const std::vector<std::string>& subset) {
  const auto si = labelIndex(source, "source"), ti = labelIndex(target, "target");
  std::vector<std::pair<int, int>> pairs;
  LandmarkPairs out;
  if (subset.empty()) {
    std::vector<std::string> onlySource, onlyTarget;
    for (const auto& [label, i] : si)
      if (!ti.count(label)) onlySource.push_back(label);
    for (const auto& [label, i] : ti)
      if (!si.count(label)) onlyTarget.push_back(label);
    if (!onlySource.empty() || !onlyTarget.empty())
      throw std::invalid_argument("mismatched landmark sets: only in source [" + joined(onlySource) + "], only in target [" +
                                  joined(onlyTarget) + "]; give a --landmark-subset or fix the labels");
    for (size_t i = 0; i < source.labels.size(); ++i) {
      pairs.emplace_back(int(i), ti.at(source.labels[i]));
      out.labels.push_back(source.labels[i]);
    }
  } else {
    for (const auto& entry : subset) {
      pairs.emplace_back(resolve(entry, si, source, "source"), resolve(entry, ti, target, "target"));
      out.labels.push_back(source.labels[size_t(pairs.back().first)]);
    }
  }
  if (pairs.size() < 3)
    throw std::invalid_argument("a landmark-aligned map needs at least 3 landmark pairs, got " + std::to_string(pairs.size()));
  out.source.resize(Eigen::Index(pairs.size()), 3);
  out.target.resize(Eigen::Index(pairs.size()), 3);
  for (size_t k = 0; k < pairs.size(); ++k) {
    out.source.row(Eigen::Index(k)) = source.points.row(pairs[k].first);
    out.target.row(Eigen::Index(k)) = target.points.row(pairs[k].second);
  }
  return out;
}

SnappedLandmarks snapToVertices(const TriMesh& mesh, const Matrix3Xr& points, const std::vector<std::string>& labels,
                                double warnDistance) {
  if (warnDistance < 0) warnDistance = 2.0 * meanEdgeLength(mesh.V, mesh.F);
  SnappedLandmarks out;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Eigen::Index best;
    const double d = std::sqrt((mesh.V.rowwise() - points.row(i)).rowwise().squaredNorm().minCoeff(&best));
    out.vertices.push_back(int(best));
    out.distances.push_back(d);
    const std::string name = size_t(i) < labels.size() ? "'" + labels[size_t(i)] + "'" : "#" + std::to_string(i + 1);
    if (d > warnDistance)
      out.warnings.push_back("landmark " + name + " is " + std::to_string(d) + " from the mesh (more than " +
                             std::to_string(warnDistance) + "); snapped to vertex " + std::to_string(best));
  }
  return out;
}

} // namespace hepatica
