#include "mesh/MeshRepair.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "mesh/HandleCutting.h"

namespace hepatica {

namespace {

std::string plural(size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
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
           " (tunnels through it) that were not cut; a spherical map needs genus 0";
  return {};
}

} // namespace

bool MeshRepairReport::changed() const {
  return mergedVertices || degenerateFaces || duplicateFaces || isolatedVertices || reorientedFaces ||
         nonManifoldVertices || facesDroppedWithComponents || selfIntersectionsFound || holesClosed ||
         facesRemovedAroundDefects || volumetricRebuild || !handleLoopLengths.empty() ||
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
  addIf(out, stitchedEdges, "border edges sewn back together");
  if (componentsBefore > componentsAfter)
    out.push_back(plural(componentsBefore - componentsAfter, "smaller component") + " dropped (" +
                  plural(facesDroppedWithComponents, "face") + ")");
  if (selfIntersectionsFound)
    out.push_back(plural(selfIntersectionsFound, "self-intersecting face pair") + " found, " +
                  std::to_string(selfIntersectionsRemaining) + " left");
  if (pleatFacesFound)
    out.push_back(plural(pleatFacesFound, "face") + " at pleats (folded back onto their neighbours) found");
  if (facesRemovedAroundDefects)
    out.push_back(plural(facesRemovedAroundDefects, "face") + " around self-intersections, pinches and pleats cut out " +
                  "and refilled (" + plural(size_t(cleanupRounds), "round") + ")");
  if (holesFound) out.push_back(plural(holesClosed, "hole") + " closed of " + std::to_string(holesFound));
  if (orientationReversed) out.push_back("orientation reversed to face outward");
  if (volumetricRebuild)
    out.push_back("rebuilt from a " + fixed(voxelSize, 2) + " mm winding-number voxelisation (cutting out the " +
                  "self-intersections lost " + std::to_string(int(100 * areaLossOfCut + 0.5)) + "% of the area)");
  if (!handleLoopLengths.empty()) {
    std::string loops;
    for (double l : handleLoopLengths) loops += (loops.empty() ? "" : ", ") + fixed(l, 1);
    out.push_back(plural(handleLoopLengths.size(), "handle") + " cut along the shortest loop around it and closed (" +
                  loops + " mm)");
  }
  if (volumetricRebuild || !handleLoopLengths.empty())
    out.push_back("distance to the input: mean " + fixed(distanceToInput.meanAtoB, 2) + " mm, max " +
                  fixed(distanceToInput.maxAtoB, 2) + " mm (input to output: mean " +
                  fixed(distanceToInput.meanBtoA, 2) + ", max " + fixed(distanceToInput.maxBtoA, 2) + " mm)");
  return out;
}

// ---- volumetric rebuild and handles -----------------------------------------

namespace {

cgal::RepairSettings settingsOf(const MeshRepairOptions& o) {
  cgal::RepairSettings s;
  s.keepLargestComponent = o.keepLargestComponent;
  s.removeSelfIntersections = o.removeSelfIntersections;
  s.cutPleats = o.cutPleats;
  s.fillHoles = o.fillHoles;
  s.fairHoles = o.fairHoles;
  return s;
}

/// Where cutting out the intersections lost too much area (or when asked),
/// redo the repair on a voxel rebuild of the uncut (closed) surface.
void rebuildIfCutLostTooMuch(const TriangleSoup& input, const MeshRepairOptions& options, TriangleSoup& soup,
                             MeshRepairReport& r, Progress& progress) {
  if (r.facesRemovedAroundDefects == 0 && !options.alwaysRebuild) return;
  cgal::RepairSettings uncut = settingsOf(options);
  uncut.removeSelfIntersections = false;
  TriangleSoup closed = input;
  const cgal::RepairCounts before = cgal::repair(closed, uncut, noProgress());
  const double areaBefore = surfaceArea(closed);
  if (r.facesRemovedAroundDefects > 0) r.areaLossOfCut = areaBefore > 0 ? 1 - surfaceArea(soup) / areaBefore : 0;
  const bool refused = options.volumetricFallback && r.areaLossOfCut > options.maxAreaLoss;
  if (!refused && !options.alwaysRebuild) return;
  if (analyzeTopology(polyDataFromSoup(closed)).boundaryEdges > 0) return; // no inside to voxelise
  Progress sub = progress.sub(0.5, 0.8);
  TriangleSoup rebuilt = volumetricRebuild(closed, options.voxels, r.rebuild, sub);
  const cgal::RepairCounts after = cgal::repair(rebuilt, settingsOf(options), noProgress());
  // Keep the counts of the input's own defects; the rebuild adds its note.
  const size_t cut = r.facesRemovedAroundDefects;
  const size_t found = r.selfIntersectionsFound;
  static_cast<cgal::RepairCounts&>(r) = before;
  r.selfIntersectionsFound = std::max(found, before.selfIntersectionsFound);
  r.facesRemovedAroundDefects = cut;
  r.facesDroppedWithComponents += after.facesDroppedWithComponents;
  r.selfIntersectionsRemaining = after.selfIntersectionsRemaining;
  r.volumetricRebuild = true;
  r.voxelSize = r.rebuild.voxelSize;
  r.volumeBeforeRebuild = std::abs(signedVolume(closed));
  r.notes.push_back(refused ? "cutting out the self-intersections lost " + std::to_string(int(100 * r.areaLossOfCut + 0.5)) +
                                  "% of the area: rebuilt from a winding-number voxelisation instead"
                            : "rebuilt from a winding-number voxelisation (asked for)");
  soup = std::move(rebuilt);
}

/// A closed single piece of genus > 0: cut its short handles.
void cutShortHandles(const MeshRepairOptions& options, TriangleSoup& soup, MeshRepairReport& r, Progress& progress) {
  if (!options.cutHandles || !options.requireGenusZero) return;
  const MeshTopology t = analyzeTopology(polyDataFromSoup(soup));
  if (!t.closed() || t.components != 1 || t.genus() <= 0) return;
  HandleCutOptions o;
  o.maxLoopLength = options.maxHandleLoopLength;
  o.maxHandles = options.maxHandles;
  o.refill = settingsOf(options);
  Progress sub = progress.sub(0.8, 0.95);
  const HandleCutReport cut = cutHandles(soup, o, sub);
  r.handleLoopLengths = cut.loopLengths;
  r.refusedHandleLoopLength = cut.refusedLoopLength;
  r.handleCutFailure = cut.failure;
  r.holeFacesAdded += cut.facesAdded;
  if (!cut.failure.empty()) r.notes.push_back(cut.failure);
}

} // namespace

MeshRepairResult repairMesh(vtkPolyData* input, const MeshRepairOptions& options, Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const TriangleSoup original = soupFromPolyData(input);
  if (original.triangles.empty()) throw std::invalid_argument("the mesh has no triangles to repair");
  TriangleSoup soup = original;
  MeshRepairResult result;
  MeshRepairReport& r = result.report;
  r.topologyBefore = analyzeTopology(input);
  r.inputVertices = soup.points.size();
  r.inputFaces = soup.triangles.size();
  Progress first = progress.sub(0.0, 0.5);
  static_cast<cgal::RepairCounts&>(r) = cgal::repair(soup, settingsOf(options), first);
  rebuildIfCutLostTooMuch(original, options, soup, r, progress);
  cutShortHandles(options, soup, r, progress);
  if (r.volumetricRebuild || !r.handleLoopLengths.empty()) r.distanceToInput = surfaceDistance(soup, original);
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
  progress.report(1.0, "repaired");
  std::string reason = refusalReason(r.topologyAfter);
  if (!reason.empty() && r.refusedHandleLoopLength > 0)
    reason += " (its shortest loop is " + std::to_string(int(r.refusedHandleLoopLength + 0.5)) + " mm, over the " +
              std::to_string(int(options.maxHandleLoopLength + 0.5)) + " mm limit for cutting a handle)";
  if (reason.empty() && !r.volumetricRebuild && r.areaLossOfCut > options.maxAreaLoss)
    reason = "cutting out " + plural(r.selfIntersectionsFound, "self-intersecting face pair") + " lost " +
             std::to_string(int(100 * r.areaLossOfCut + 0.5)) + "% of the area (limit " +
             std::to_string(int(100 * options.maxAreaLoss + 0.5)) +
             "%): the surface folds through itself over large regions (re-export it, or allow the volumetric rebuild)";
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
