#include "mesh/MeshRepair.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "mesh/LabelSurface.h"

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
         facesRemovedAroundDefects || volumetricRebuild ||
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
    out.push_back("rebuilt from a " + std::to_string(voxelSize).substr(0, 4) +
                  " mm winding-number voxelisation (cutting out the self-intersections lost " +
                  std::to_string(int(100 * areaLossOfCut + 0.5)) + "% of the area)");
  return out;
}

// ---- volumetric rebuild -----------------------------------------------------

namespace {

struct Grid {
  std::array<double, 3> origin{};
  double h = 1;
  std::array<int, 3> dims{};
};

Grid gridAround(const TriangleSoup& soup, int resolution) {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : soup.points)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  Grid g;
  g.h = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / resolution;
  for (int k = 0; k < 3; ++k) {
    g.origin[k] = lo[k] - 2 * g.h;
    g.dims[k] = int(std::ceil((hi[k] - lo[k]) / g.h)) + 5;
  }
  return g;
}

/// Inside = winding number >= 1 along +z rays through the voxel columns: the
/// union of overlapping sheets, where parity would cancel them. Column
/// centres are offset by an irrational fraction so rays miss edges.
vtkSmartPointer<vtkImageData> windingMask(const TriangleSoup& soup, const Grid& g) {
  auto mask = vtkSmartPointer<vtkImageData>::New();
  mask->SetDimensions(g.dims.data());
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* voxels = static_cast<std::uint8_t*>(mask->GetScalarPointer());
  std::fill(voxels, voxels + mask->GetNumberOfPoints(), 0);
  const double jitter = 1e-4 * std::sqrt(2.0);
  std::vector<std::vector<std::pair<double, int>>> columns(size_t(g.dims[0]) * g.dims[1]);
  for (const auto& t : soup.triangles) {
    const auto &a = soup.points[size_t(t[0])], &b = soup.points[size_t(t[1])], &c = soup.points[size_t(t[2])];
    const double det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (det == 0) continue; // seen edge-on: no ray crosses it
    const int sign = det > 0 ? -1 : 1; // an outward face seen from below is entered
    const int i0 = std::max(0, int(std::floor((std::min({a[0], b[0], c[0]}) - g.origin[0]) / g.h)));
    const int i1 = std::min(g.dims[0] - 1, int(std::ceil((std::max({a[0], b[0], c[0]}) - g.origin[0]) / g.h)));
    const int j0 = std::max(0, int(std::floor((std::min({a[1], b[1], c[1]}) - g.origin[1]) / g.h)));
    const int j1 = std::min(g.dims[1] - 1, int(std::ceil((std::max({a[1], b[1], c[1]}) - g.origin[1]) / g.h)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double x = g.origin[0] + (i + jitter) * g.h, y = g.origin[1] + (j + jitter * 1.7) * g.h;
        const double u = ((b[0] - x) * (c[1] - y) - (c[0] - x) * (b[1] - y)) / det;
        const double v = ((c[0] - x) * (a[1] - y) - (a[0] - x) * (c[1] - y)) / det;
        const double w = 1 - u - v;
        if (u < 0 || v < 0 || w < 0) continue;
        columns[size_t(j) * g.dims[0] + i].push_back({u * a[2] + v * b[2] + w * c[2], sign});
      }
  }
  for (int j = 0; j < g.dims[1]; ++j)
    for (int i = 0; i < g.dims[0]; ++i) {
      auto& hits = columns[size_t(j) * g.dims[0] + i];
      std::sort(hits.begin(), hits.end());
      int winding = 0;
      size_t next = 0;
      for (int k = 0; k < g.dims[2]; ++k) {
        const double z = g.origin[2] + k * g.h;
        while (next < hits.size() && hits[next].first < z) winding += hits[next++].second;
        voxels[(size_t(k) * g.dims[1] + j) * g.dims[0] + i] = winding >= 1;
      }
    }
  return mask;
}

/// The closed, consistently oriented (possibly self-intersecting) surface as
/// a mask, back to a surface (LabelSurface: smoothed marching cubes).
TriangleSoup volumetricRebuild(const TriangleSoup& closed, int resolution, double& voxelSize) {
  TriangleSoup oriented = closed;
  if (signedVolume(oriented) < 0)
    for (auto& t : oriented.triangles) std::swap(t[1], t[2]);
  const Grid g = gridAround(oriented, resolution);
  voxelSize = g.h;
  ImageGeometry geometry;
  geometry.origin = {g.origin[0], g.origin[1], g.origin[2]};
  geometry.spacing = {g.h, g.h, g.h};
  LabelSurfaceOptions options;
  options.computeNormals = false;
  return soupFromPolyData(surfaceFromMask(windingMask(oriented, g), geometry, options));
}

cgal::RepairSettings settingsOf(const MeshRepairOptions& o) {
  cgal::RepairSettings s;
  s.keepLargestComponent = o.keepLargestComponent;
  s.removeSelfIntersections = o.removeSelfIntersections;
  s.cutPleats = o.cutPleats;
  s.fillHoles = o.fillHoles;
  s.fairHoles = o.fairHoles;
  return s;
}

/// Where cutting out the intersections lost too much area, redo the repair
/// on a voxel rebuild of the uncut (closed) surface.
void rebuildIfCutLostTooMuch(const TriangleSoup& input, const MeshRepairOptions& options, TriangleSoup& soup,
                             MeshRepairReport& r, Progress& progress) {
  if (r.facesRemovedAroundDefects == 0) return;
  cgal::RepairSettings uncut = settingsOf(options);
  uncut.removeSelfIntersections = false;
  TriangleSoup closed = input;
  const cgal::RepairCounts before = cgal::repair(closed, uncut, noProgress());
  const double areaBefore = surfaceArea(closed);
  r.areaLossOfCut = areaBefore > 0 ? 1 - surfaceArea(soup) / areaBefore : 0;
  if (!options.volumetricFallback || r.areaLossOfCut <= options.maxAreaLoss) return;
  if (analyzeTopology(polyDataFromSoup(closed)).boundaryEdges > 0) return; // no inside to voxelise
  progress.report(0.5, "rebuilding from a voxelisation");
  double voxelSize = 0;
  TriangleSoup rebuilt = volumetricRebuild(closed, options.voxelResolution, voxelSize);
  cgal::RepairSettings clean = settingsOf(options);
  const cgal::RepairCounts after = cgal::repair(rebuilt, clean, noProgress());
  // Keep the counts of the input's own defects; the rebuild adds its note.
  const size_t cut = r.facesRemovedAroundDefects;
  static_cast<cgal::RepairCounts&>(r) = before;
  r.facesRemovedAroundDefects = cut;
  r.facesDroppedWithComponents += after.facesDroppedWithComponents;
  r.selfIntersectionsRemaining = after.selfIntersectionsRemaining;
  r.volumetricRebuild = true;
  r.voxelSize = voxelSize;
  r.notes.push_back("cutting out the self-intersections lost " + std::to_string(int(100 * r.areaLossOfCut + 0.5)) +
                    "% of the area: rebuilt from a winding-number voxelisation instead");
  soup = std::move(rebuilt);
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
