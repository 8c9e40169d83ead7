#include "mesh/MeshRepair.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>

#include <vtkPolyData.h>

namespace hepatica {

namespace {

std::string plural(size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

void addIf(std::vector<std::string>& out, size_t n, const std::string& text) {
  if (n > 0) out.push_back(std::to_string(n) + " " + text);
}

/// Why the repaired surface is not one closed genus-0 piece ("" when it is).
std::string refusalReason(const MeshTopology& t) {
  if (t.faces == 0) return "no faces are left";
  if (!t.closed()) {
    std::string why = "the surface could not be closed (";
    if (t.boundaryEdges) why += plural(t.boundaryEdges, "boundary edge") + " of holes left unfilled";
    if (t.boundaryEdges && t.nonManifoldEdges) why += ", ";
    if (t.nonManifoldEdges) why += plural(t.nonManifoldEdges, "non-manifold edge");
    return why + ")";
  }
  if (t.components > 1)
    return plural(t.components, "component") + " were kept (keep only the largest: a genus-0 surface is one piece)";
  if (t.genus() != 0)
    return "genus " + std::to_string(t.genus()) + ": the surface has " + plural(size_t(t.genus()), "handle") +
           " (tunnels through it) that repair does not cut; a spherical map needs genus 0";
  return {};
}

} // namespace

bool MeshRepairReport::changed() const {
  return mergedVertices || degenerateFaces || duplicateFaces || isolatedVertices || reorientedFaces ||
         nonManifoldVertices || facesDroppedWithComponents || selfIntersectionsFound || holesClosed ||
         orientationReversed;
}

std::vector<std::string> MeshRepairReport::fixes() const {
  std::vector<std::string> out;
  addIf(out, mergedVertices, "duplicate vertices merged");
  addIf(out, degenerateFaces, "degenerate faces removed");
  addIf(out, duplicateFaces, "duplicate faces removed");
  addIf(out, isolatedVertices, "unused vertices removed");
  addIf(out, reorientedFaces, "faces re-oriented to agree with their neighbours");
  addIf(out, nonManifoldVertices, "vertices duplicated to make the surface manifold");
  if (componentsBefore > componentsAfter)
    out.push_back(plural(componentsBefore - componentsAfter, "smaller component") + " dropped (" +
                  plural(facesDroppedWithComponents, "face") + ")");
  if (selfIntersectionsFound)
    out.push_back(plural(selfIntersectionsFound, "self-intersecting face pair") + " found, " +
                  std::to_string(selfIntersectionsRemaining) + " left");
  if (holesFound) out.push_back(plural(holesClosed, "hole") + " closed of " + std::to_string(holesFound));
  if (orientationReversed) out.push_back("orientation reversed to face outward");
  return out;
}

MeshRepairResult repairMesh(vtkPolyData* input, const MeshRepairOptions& options, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  TriangleSoup soup = soupFromPolyData(input);
  if (soup.triangles.empty()) throw std::invalid_argument("the mesh has no triangles to repair");
  MeshRepairResult result;
  MeshRepairReport& r = result.report;
  r.topologyBefore = analyzeTopology(input);
  r.inputVertices = soup.points.size();
  r.inputFaces = soup.triangles.size();
  cgal::RepairSettings settings;
  settings.keepLargestComponent = options.keepLargestComponent;
  settings.removeSelfIntersections = options.removeSelfIntersections;
  settings.fillHoles = options.fillHoles;
  settings.fairHoles = options.fairHoles;
  static_cast<cgal::RepairCounts&>(r) = cgal::repair(soup, settings, progress);
  result.mesh = polyDataFromSoup(soup);
  r.outputVertices = soup.points.size();
  r.outputFaces = soup.triangles.size();
  r.topologyAfter = analyzeTopology(result.mesh);
  r.eulerCharacteristic = r.topologyAfter.eulerCharacteristic;
  r.genus = r.topologyAfter.genus();
  r.closed = r.topologyAfter.closed();
  r.volume = signedVolume(soup);
  r.area = surfaceArea(soup);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string reason = refusalReason(r.topologyAfter);
  if (options.requireGenusZero && !reason.empty())
    throw MeshRepairRefused("cannot make a closed genus-0 surface: " + reason, r);
  return result;
}

// ---- defects without repair -------------------------------------------------

namespace {

using Tri = std::array<std::int64_t, 3>;

size_t countDuplicatePoints(const TriangleSoup& soup, const std::vector<char>& used) {
  std::set<std::array<double, 3>> seen;
  size_t duplicates = 0;
  for (size_t i = 0; i < soup.points.size(); ++i)
    if (used[i] && !seen.insert(soup.points[i]).second) ++duplicates;
  return duplicates;
}

size_t countDuplicateFaces(const std::vector<Tri>& triangles) {
  std::set<Tri> seen;
  size_t duplicates = 0;
  for (Tri t : triangles) {
    std::sort(t.begin(), t.end());
    if (!seen.insert(t).second) ++duplicates;
  }
  return duplicates;
}

/// Two faces that share an edge and traverse it in the same direction
/// disagree on which side is outside.
size_t countInconsistentEdges(const std::vector<Tri>& triangles) {
  std::map<std::pair<std::int64_t, std::int64_t>, int> directed;
  for (const Tri& t : triangles)
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
  size_t bad = 0;
  for (const auto& [edge, count] : directed)
    if (count > 1) ++bad;
  return bad;
}

} // namespace

SurfaceDefects findSurfaceDefects(vtkPolyData* mesh, bool checkSelfIntersections) {
  SurfaceDefects d;
  d.topology = analyzeTopology(mesh);
  const TriangleSoup soup = soupFromPolyData(mesh);
  std::vector<char> used(soup.points.size(), 0);
  std::vector<Tri> proper;
  for (const Tri& t : soup.triangles) {
    for (auto i : t) used[size_t(i)] = 1;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ++d.repeatedVertexFaces;
    else proper.push_back(t);
  }
  d.unusedVertices = size_t(std::count(used.begin(), used.end(), 0));
  d.duplicateVertices = countDuplicatePoints(soup, used);
  d.duplicateFaces = countDuplicateFaces(proper);
  d.inconsistentEdges = countInconsistentEdges(proper);
  const cgal::GeometryCheck g = cgal::checkGeometry(soup, checkSelfIntersections);
  if (g.isPolygonMesh) {
    d.zeroAreaFaces = g.degenerateFaces;
    if (checkSelfIntersections) d.selfIntersections = long(g.selfIntersections);
    d.inward = d.topology.closed() && !g.outward;
  }
  return d;
}

std::vector<std::string> SurfaceDefects::list() const {
  std::vector<std::string> out;
  const MeshTopology& t = topology;
  if (t.faces == 0) return {"no faces"};
  addIf(out, t.boundaryEdges, "boundary edges (holes: the surface is not closed)");
  addIf(out, t.nonManifoldEdges, "non-manifold edges (shared by three or more faces)");
  addIf(out, duplicateVertices, "duplicate vertices");
  addIf(out, repeatedVertexFaces, "faces with a repeated vertex");
  addIf(out, duplicateFaces, "duplicate faces");
  addIf(out, zeroAreaFaces, "zero-area faces");
  addIf(out, inconsistentEdges, "edges with inconsistently oriented faces");
  if (selfIntersections > 0) out.push_back(std::to_string(selfIntersections) + " self-intersecting face pairs");
  if (inward) out.push_back("faces oriented inward");
  if (t.components > 1) out.push_back(plural(t.components, "component") + " (a genus-0 surface is one piece)");
  if (t.closed() && t.genus() > 0)
    out.push_back("genus " + std::to_string(t.genus()) + " (" + plural(size_t(t.genus()), "handle") + ")");
  return out;
}

} // namespace hepatica
