// All of Hepatica's CGAL code, in one translation unit because CGAL's
// templates take minutes to compile. Surface_mesh over the EPICK kernel:
// exact predicates (self-intersection tests must not lie) with double
// coordinates (no exact constructions needed for repair and remeshing).
#include "mesh/CgalMeshOps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

namespace hepatica {

// ---- plain soup helpers (no CGAL) -------------------------------------------

TriangleSoup soupFromPolyData(vtkPolyData* mesh) {
  TriangleSoup soup;
  if (!mesh || !mesh->GetPoints()) return soup;
  soup.points.resize(size_t(mesh->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i) mesh->GetPoint(i, soup.points[size_t(i)].data());
  if (!mesh->GetPolys()) return soup;
  auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    for (vtkIdType k = 1; k + 1 < n; ++k) soup.triangles.push_back({ids[0], ids[k], ids[k + 1]});
  }
  return soup;
}

vtkSmartPointer<vtkPolyData> polyDataFromSoup(const TriangleSoup& soup) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(soup.points.size()));
  for (size_t i = 0; i < soup.points.size(); ++i) points->SetPoint(vtkIdType(i), soup.points[i].data());
  vtkNew<vtkCellArray> polys;
  polys->AllocateExact(vtkIdType(soup.triangles.size()), vtkIdType(3 * soup.triangles.size()));
  for (const auto& t : soup.triangles) {
    const vtkIdType ids[3] = {vtkIdType(t[0]), vtkIdType(t[1]), vtkIdType(t[2])};
    polys->InsertNextCell(3, ids);
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(points);
  out->SetPolys(polys);
  return out;
}

double signedVolume(const TriangleSoup& soup) {
  double v = 0;
  for (const auto& t : soup.triangles) {
    const auto &a = soup.points[size_t(t[0])], &b = soup.points[size_t(t[1])], &c = soup.points[size_t(t[2])];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6.0;
}

double surfaceArea(const TriangleSoup& soup) {
  double area = 0;
  for (const auto& t : soup.triangles) {
    const auto &a = soup.points[size_t(t[0])], &b = soup.points[size_t(t[1])], &c = soup.points[size_t(t[2])];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
  return area;
}

namespace cgal {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Face = Mesh::Face_index;
using Halfedge = Mesh::Halfedge_index;
namespace PMP = CGAL::Polygon_mesh_processing;
// orient_polygon_soup needs resizable polygons.
using Polygons = std::vector<std::vector<std::size_t>>;

void toCgalSoup(const TriangleSoup& soup, std::vector<Point>& points, Polygons& polygons) {
  points.clear();
  polygons.clear();
  points.reserve(soup.points.size());
  for (const auto& p : soup.points) points.emplace_back(p[0], p[1], p[2]);
  polygons.reserve(soup.triangles.size());
  for (const auto& t : soup.triangles) {
    for (auto i : t)
      if (i < 0 || size_t(i) >= soup.points.size()) throw std::invalid_argument("a face refers to a missing vertex");
    polygons.push_back({size_t(t[0]), size_t(t[1]), size_t(t[2])});
  }
}

TriangleSoup fromMesh(Mesh& mesh) {
  mesh.collect_garbage(); // indices become 0..n-1
  TriangleSoup soup;
  soup.points.resize(mesh.number_of_vertices());
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    soup.points[v.idx()] = {p.x(), p.y(), p.z()};
  }
  soup.triangles.reserve(mesh.number_of_faces());
  for (Face f : mesh.faces()) {
    Halfedge h = mesh.halfedge(f);
    soup.triangles.push_back({std::int64_t(mesh.target(h).idx()), std::int64_t(mesh.target(mesh.next(h)).idx()),
                              std::int64_t(mesh.target(mesh.next(mesh.next(h))).idx())});
  }
  return soup;
}

bool toMesh(const TriangleSoup& soup, Mesh& mesh) {
  std::vector<Point> points;
  Polygons polygons;
  toCgalSoup(soup, points, polygons);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) return false;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  return true;
}

// A triangle with a repeated vertex index cannot enter a halfedge mesh.
size_t removeRepeatedIndexTriangles(Polygons& polygons) {
  const size_t before = polygons.size();
  polygons.erase(std::remove_if(polygons.begin(), polygons.end(),
                                [](const std::vector<size_t>& p) { return p[0] == p[1] || p[1] == p[2] || p[0] == p[2]; }),
                 polygons.end());
  return before - polygons.size();
}

// orient_polygon_soup reverses polygons in place (and may re-point corners
// at duplicated points): compare corner positions with the original order.
size_t countReversed(const std::vector<std::array<Point, 3>>& original, const std::vector<Point>& points,
                     const Polygons& polygons) {
  if (original.size() != polygons.size()) return 0;
  size_t reversed = 0;
  for (size_t f = 0; f < polygons.size(); ++f) {
    const Point& first = points[polygons[f][0]];
    const Point& second = points[polygons[f][1]];
    for (int k = 0; k < 3; ++k)
      if (original[f][k] == first) {
        if (original[f][(k + 2) % 3] == second) ++reversed;
        break;
      }
  }
  return reversed;
}

/// Exact duplicates, repeated indices, duplicate faces, unused points, then a
/// consistent orientation (duplicating points where the soup is not manifold).
void repairSoup(std::vector<Point>& points, Polygons& polygons, RepairCounts& c) {
  c.mergedVertices = PMP::merge_duplicate_points_in_polygon_soup(points, polygons);
  c.degenerateFaces += removeRepeatedIndexTriangles(polygons);
  c.duplicateFaces = PMP::merge_duplicate_polygons_in_polygon_soup(points, polygons);
  c.isolatedVertices = PMP::remove_isolated_points_in_polygon_soup(points, polygons);
  if (polygons.empty()) throw std::invalid_argument("the mesh has no non-degenerate triangle");
  std::vector<std::array<Point, 3>> original(polygons.size());
  for (size_t f = 0; f < polygons.size(); ++f)
    for (int k = 0; k < 3; ++k) original[f][k] = points[polygons[f][k]];
  const size_t pointsBefore = points.size();
  if (!PMP::orient_polygon_soup(points, polygons))
    c.notes.push_back("points duplicated where the surface was not manifold or not orientable");
  c.nonManifoldVertices += points.size() - pointsBefore;
  c.reorientedFaces = countReversed(original, points, polygons);
}

size_t removeZeroAreaFaces(Mesh& mesh, RepairCounts& c) {
  std::vector<Face> degenerate;
  PMP::degenerate_faces(mesh, std::back_inserter(degenerate));
  if (degenerate.empty()) return 0;
  try {
    if (!PMP::remove_degenerate_faces(mesh)) c.notes.push_back("some zero-area faces could not be removed");
  } catch (const std::exception& e) {
    c.notes.push_back(std::string("zero-area face removal failed: ") + e.what());
  }
  mesh.collect_garbage();
  return degenerate.size();
}

/// Keeps the component with the largest area (face counts mislead where one
/// piece is finely and another coarsely triangulated).
void keepLargestComponent(Mesh& mesh, bool keepOnlyLargest, RepairCounts& c) {
  auto ccMap = mesh.add_property_map<Face, std::size_t>("f:hepatica_cc", 0).first;
  const size_t count = PMP::connected_components(mesh, ccMap);
  c.componentsBefore = c.componentsAfter = count;
  if (count > 1 && keepOnlyLargest) {
    std::vector<double> area(count, 0.0);
    for (Face f : mesh.faces()) area[ccMap[f]] += PMP::face_area(f, mesh);
    const size_t best = size_t(std::max_element(area.begin(), area.end()) - area.begin());
    const size_t facesBefore = mesh.number_of_faces();
    c.areaDroppedWithComponents = 0;
    for (size_t i = 0; i < count; ++i)
      if (i != best) c.areaDroppedWithComponents += area[i];
    PMP::keep_connected_components(mesh, std::vector<std::size_t>{best}, ccMap);
    mesh.collect_garbage();
    c.facesDroppedWithComponents = facesBefore - mesh.number_of_faces();
    c.componentsAfter = 1;
  }
  mesh.remove_property_map(ccMap);
}

size_t countSelfIntersections(const Mesh& mesh) {
  std::vector<std::pair<Face, Face>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  return pairs.size();
}

/// A fan of triangles round a new vertex at the border's centroid: where
/// every triangulation of the border's own vertices would repeat an edge the
/// mesh already has (a small hole whose diagonal exists on the other side,
/// 3Dircadb-8), a new vertex makes only new edges. Intersections the fan
/// makes are left to the caller's self-intersection clean-up.
bool fillHoleWithFan(Mesh& mesh, Halfedge border, RepairCounts& c) {
  double sum[3] = {0, 0, 0};
  size_t n = 0;
  for (Halfedge h : CGAL::halfedges_around_face(border, mesh)) {
    const Point& p = mesh.point(mesh.target(h));
    sum[0] += p.x(), sum[1] += p.y(), sum[2] += p.z(), ++n;
  }
  if (n < 3) return false;
  CGAL::Euler::fill_hole(border, mesh); // one polygon on the border's halfedges
  const Halfedge spoke = CGAL::Euler::add_center_vertex(border, mesh);
  mesh.point(mesh.target(spoke)) = Point(sum[0] / double(n), sum[1] / double(n), sum[2] / double(n));
  c.holeFacesAdded += n;
  c.notes.push_back("a hole of " + std::to_string(n) + " edges that no triangulation of its own vertices closes was closed with a fan round its centroid");
  return true;
}

/// Fills one hole; returns false when CGAL found no triangulation for it.
bool fillHole(Mesh& mesh, Halfedge border, bool fair, bool fan, RepairCounts& c) {
  std::vector<Face> faces;
  std::vector<Mesh::Vertex_index> vertices;
  bool faired = true;
  if (fair) {
    faired = std::get<0>(PMP::triangulate_refine_and_fair_hole(mesh, border, std::back_inserter(faces),
                                                               std::back_inserter(vertices)));
  } else {
    PMP::triangulate_and_refine_hole(mesh, border, std::back_inserter(faces), std::back_inserter(vertices));
  }
  if (faces.empty()) return fan && fillHoleWithFan(mesh, border, c);
  if (!faired) ++c.holesFairingFailed;
  c.holeFacesAdded += faces.size();
  return true;
}

/// `fan`: close what no triangulation closes with a fan (fillHoleWithFan);
/// only for the input's own holes, so that the cut-and-refill rounds of
/// meshes that prepared before stay as they were.
void fillHoles(Mesh& mesh, bool fair, RepairCounts& c, bool fan = false) {
  std::vector<Halfedge> borders;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(borders));
  c.holesFound += borders.size();
  for (Halfedge h : borders) {
    if (!mesh.is_border(h)) continue; // closed together with an earlier cycle
    try {
      if (fillHole(mesh, h, fair, fan, c)) ++c.holesClosed;
    } catch (const std::exception& e) {
      c.notes.push_back(std::string("hole filling failed: ") + e.what());
    }
  }
}

using FaceSet = std::set<Face>;

FaceSet selfIntersectingFaces(const Mesh& mesh) {
  std::vector<std::pair<Face, Face>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  FaceSet faces;
  for (const auto& [a, b] : pairs) faces.insert({a, b});
  return faces;
}

/// Distinct vertices at one position (pinches split by the soup repair):
/// the surface touches itself there, so their faces are cut out too.
FaceSet facesAtCoincidentVertices(const Mesh& mesh) {
  std::map<Point, Mesh::Vertex_index> seen;
  std::set<Mesh::Vertex_index> pinched;
  for (auto v : mesh.vertices()) {
    auto [it, inserted] = seen.emplace(mesh.point(v), v);
    if (!inserted) pinched.insert({v, it->second});
  }
  FaceSet faces;
  for (Face f : mesh.faces())
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      if (pinched.count(v)) faces.insert(f);
  return faces;
}

double faceQuality(const Mesh& mesh, Face f) {
  const Halfedge h = mesh.halfedge(f);
  const Point &a = mesh.point(mesh.source(h)), &b = mesh.point(mesh.target(h)),
              &c = mesh.point(mesh.target(mesh.next(h)));
  const double lengths = CGAL::squared_distance(a, b) + CGAL::squared_distance(b, c) + CGAL::squared_distance(c, a);
  return lengths > 0 ? 4 * std::sqrt(3.0) * std::sqrt(Kernel::Compute_squared_area_3()(a, b, c)) / lengths : 0;
}

Kernel::Vector_3 unitNormal(const Mesh& mesh, Face f) {
  const Halfedge h = mesh.halfedge(f);
  const Point &a = mesh.point(mesh.source(h)), &b = mesh.point(mesh.target(h)),
              &c = mesh.point(mesh.target(mesh.next(h)));
  const Kernel::Vector_3 n = CGAL::cross_product(b - a, c - a);
  const double length = std::sqrt(n.squared_length());
  return length > 0 ? n / length : n;
}

/// Faces on either side of a pleat: an edge where the surface turns back on
/// itself, its two faces' normals more than 150 degrees apart, or more than
/// 120 with a sliver (quality < 0.1) among them. Exports leave them where a
/// few triangles are folded over their neighbours (3Dircadb-20), and the
/// outer surface of crossing sheets keeps slivers of the folded faces (sofa
/// liver-smooth.obj). The remesher keeps them, and the conformal map folds
/// there; sharp but honest edges of coarse meshes turn by 120-148 degrees
/// between well-shaped faces (docs/surface.md).
FaceSet pleatFaces(const Mesh& mesh) {
  static const double cos120 = -0.5, cos150 = -std::sqrt(3.0) / 2;
  FaceSet faces;
  for (auto e : mesh.edges()) {
    const Halfedge h = mesh.halfedge(e);
    if (mesh.is_border(e)) continue;
    const Face f = mesh.face(h), g = mesh.face(mesh.opposite(h));
    const double turn = unitNormal(mesh, f) * unitNormal(mesh, g);
    if (turn < cos150 || (turn < cos120 && std::min(faceQuality(mesh, f), faceQuality(mesh, g)) < 0.1))
      faces.insert({f, g});
  }
  return faces;
}

void growByOneRing(const Mesh& mesh, FaceSet& faces) {
  FaceSet grown = faces;
  for (Face f : faces)
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      for (Face g : CGAL::faces_around_target(mesh.halfedge(v), mesh))
        if (g != Mesh::null_face()) grown.insert(g);
  faces.swap(grown);
}

size_t removeFaces(Mesh& mesh, const FaceSet& faces) {
  size_t removed = 0;
  for (Face f : faces)
    if (!mesh.is_removed(f)) {
      CGAL::Euler::remove_face(mesh.halfedge(f), mesh);
      ++removed;
    }
  return removed;
}

/// Removing faces can leave vertices joining two fans; duplicating them would
/// make new pinches, so their faces go as well (until none are left).
size_t removeNonManifoldFans(Mesh& mesh) {
  size_t removed = 0;
  for (int pass = 0; pass < 10; ++pass) {
    std::set<Mesh::Vertex_index> bad;
    for (auto v : mesh.vertices())
      if (PMP::is_non_manifold_vertex(v, mesh)) bad.insert(v);
    if (bad.empty()) break;
    FaceSet faces;
    for (Face f : mesh.faces())
      for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
        if (bad.count(v)) faces.insert(f);
    removed += removeFaces(mesh, faces);
  }
  return removed;
}

/// MeshFix's loop (Attene 2010): cut out the faces of every self-intersection
/// and pinch with a ring around them, drop the pieces that come loose, refill
/// the holes with faired patches; repeat, with wider rings while it does not
/// converge. (CGAL 5.5's experimental::remove_self_intersections made the
/// 3D-IRCADb exports worse: docs/surface.md.)
void cutAndRefill(Mesh& mesh, const RepairSettings& settings, RepairCounts& c, Progress& progress) {
  size_t previous = std::numeric_limits<size_t>::max();
  int rings = 1;
  for (int round = 0; round < settings.maxCleanupRounds; ++round) {
    progress.check();
    FaceSet bad = selfIntersectingFaces(mesh);
    const FaceSet pinched = facesAtCoincidentVertices(mesh);
    bad.insert(pinched.begin(), pinched.end());
    const FaceSet pleats = settings.cutPleats ? pleatFaces(mesh) : FaceSet{};
    if (round == 0) c.pleatFacesFound = pleats.size();
    bad.insert(pleats.begin(), pleats.end());
    if (bad.empty()) break;
    if (bad.size() >= previous) ++rings; // not converging: cut wider
    previous = bad.size();
    for (int r = 0; r < rings; ++r) growByOneRing(mesh, bad);
    c.facesRemovedAroundDefects += removeFaces(mesh, bad);
    c.facesRemovedAroundDefects += removeNonManifoldFans(mesh);
    mesh.collect_garbage();
    if (mesh.number_of_faces() == 0) throw std::invalid_argument("nothing left after removing the self-intersections");
    RepairCounts pieces;
    keepLargestComponent(mesh, true, pieces);
    c.facesRemovedAroundDefects += pieces.facesDroppedWithComponents;
    // The refilled cut-outs are not the input's holes: count only their faces.
    RepairCounts refill;
    if (settings.fillHoles) fillHoles(mesh, settings.fairHoles, refill);
    c.holeFacesAdded += refill.holeFacesAdded;
    c.holesFairingFailed += refill.holesFairingFailed;
    c.notes.insert(c.notes.end(), refill.notes.begin(), refill.notes.end());
    c.cleanupRounds = round + 1;
  }
}

/// Crossing sheets (thin parts folded through each other by decimation)
/// are best resolved by autorefinement: split the faces along their
/// intersections and keep the outer surface. Only accepted when the result
/// is a closed mesh free of intersections.
bool autorefineOuterSurface(Mesh& mesh, RepairCounts& c) {
  if (!CGAL::is_closed(mesh) || !facesAtCoincidentVertices(mesh).empty()) return false;
  Mesh copy = mesh;
  try {
    PMP::orient_to_bound_a_volume(copy);
    if (!PMP::experimental::autorefine_and_remove_self_intersections(copy)) return false;
  } catch (const std::exception& e) {
    c.notes.push_back(std::string("autorefinement failed: ") + e.what());
    return false;
  }
  copy.collect_garbage();
  if (!copy.is_valid(false) || !CGAL::is_closed(copy) || countSelfIntersections(copy) != 0) return false;
  // The outer surface of crossing sheets can gain handles: keep the topology.
  auto euler = [](const Mesh& m) {
    return long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
  };
  if (euler(copy) != euler(mesh)) return false;
  mesh = std::move(copy);
  c.notes.push_back("self-intersections resolved by autorefinement (the outer surface is kept)");
  return true;
}

/// Autorefinement first where it works; the cut-and-refill loop then takes
/// what is left: intersections, pinches, and the pleats either can leave.
void removeSelfIntersections(Mesh& mesh, const RepairSettings& settings, RepairCounts& c, Progress& progress) {
  if (countSelfIntersections(mesh) > 0) autorefineOuterSurface(mesh, c);
  cutAndRefill(mesh, settings, c, progress);
}

void orientOutward(Mesh& mesh, RepairCounts& c) {
  if (!CGAL::is_closed(mesh)) {
    c.notes.push_back("not closed: orientation made consistent but not checked outward");
    return;
  }
  const bool outward = PMP::is_outward_oriented(mesh);
  PMP::orient_to_bound_a_volume(mesh);
  c.orientationReversed = !outward && PMP::is_outward_oriented(mesh);
}

size_t borderEdges(const Mesh& mesh) {
  size_t n = 0;
  for (auto h : mesh.halfedges())
    if (mesh.is_border(h)) ++n;
  return n;
}

} // namespace

RepairCounts repair(TriangleSoup& soup, const RepairSettings& settings, Progress& progress) {
  RepairCounts c;
  std::vector<Point> points;
  Polygons polygons;
  progress.report(0.0, "cleaning the triangle soup");
  toCgalSoup(soup, points, polygons);
  repairSoup(points, polygons, c);
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  // The soup orientation splits more points than needed: sew back the
  // border edges and vertices that can be joined without a pinch.
  c.stitchedEdges = PMP::stitch_borders(mesh);
  progress.report(0.15, "removing degenerate faces");
  c.degenerateFaces += removeZeroAreaFaces(mesh, c);
  progress.report(0.25, "connected components");
  keepLargestComponent(mesh, settings.keepLargestComponent, c);
  c.nonManifoldVertices += PMP::duplicate_non_manifold_vertices(mesh);
  progress.report(0.35, "closing holes");
  c.selfIntersectionsFound = c.selfIntersectionsRemaining = countSelfIntersections(mesh);
  if (settings.fillHoles && borderEdges(mesh) > 0) fillHoles(mesh, settings.fairHoles, c, true);
  progress.report(0.45, "self-intersections");
  if (settings.removeSelfIntersections) {
    Progress sub = progress.sub(0.45, 0.9);
    removeSelfIntersections(mesh, settings, c, sub);
    c.selfIntersectionsRemaining = countSelfIntersections(mesh);
  }
  progress.report(0.9, "orienting outward");
  orientOutward(mesh, c);
  soup = fromMesh(mesh);
  progress.report(1.0, "repaired");
  return c;
}

RepairCounts cutAroundAndRefill(TriangleSoup& soup, const std::vector<std::int64_t>& vertices,
                                const RepairSettings& settings) {
  RepairCounts c;
  Mesh mesh;
  if (!toMesh(soup, mesh)) throw std::invalid_argument("cutting needs a manifold, consistently oriented mesh");
  FaceSet band;
  for (std::int64_t i : vertices) {
    const Mesh::Vertex_index v{std::uint32_t(i)};
    for (Face f : CGAL::faces_around_target(mesh.halfedge(v), mesh))
      if (f != Mesh::null_face()) band.insert(f);
  }
  c.facesRemovedAroundDefects = removeFaces(mesh, band);
  c.facesRemovedAroundDefects += removeNonManifoldFans(mesh);
  mesh.collect_garbage();
  if (mesh.number_of_faces() == 0) throw std::invalid_argument("nothing left after cutting the handle");
  RepairCounts pieces;
  keepLargestComponent(mesh, true, pieces);
  c.facesRemovedAroundDefects += pieces.facesDroppedWithComponents;
  fillHoles(mesh, settings.fairHoles, c);
  if (settings.removeSelfIntersections) {
    cutAndRefill(mesh, settings, c, noProgress());
    c.selfIntersectionsRemaining = countSelfIntersections(mesh);
  }
  orientOutward(mesh, c);
  soup = fromMesh(mesh);
  return c;
}

GeometryCheck checkGeometry(const TriangleSoup& soup, bool selfIntersections) {
  GeometryCheck g;
  Mesh mesh;
  if (!toMesh(soup, mesh)) return g;
  g.isPolygonMesh = true;
  std::vector<Face> degenerate;
  PMP::degenerate_faces(mesh, std::back_inserter(degenerate));
  g.degenerateFaces = degenerate.size();
  if (selfIntersections) g.selfIntersections = countSelfIntersections(mesh);
  if (CGAL::is_closed(mesh)) g.outward = PMP::is_outward_oriented(mesh);
  return g;
}

TriangleSoup isotropicRemesh(const TriangleSoup& soup, double edgeLength, int iterations) {
  Mesh mesh;
  if (!toMesh(soup, mesh)) throw std::invalid_argument("remeshing needs a manifold, consistently oriented mesh");
  // Coincident distinct vertices (pinches) crash CGAL 5.5's tangential relaxation.
  if (!facesAtCoincidentVertices(mesh).empty())
    throw std::invalid_argument("remeshing needs a surface without pinched (coincident) vertices: repair it first");
  PMP::isotropic_remeshing(faces(mesh), edgeLength, mesh, PMP::parameters::number_of_iterations(iterations));
  return fromMesh(mesh);
}

} // namespace cgal
} // namespace hepatica
