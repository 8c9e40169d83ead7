// CGAL's Surface_mesh_topology lives in this translation unit only (slow
// templates, like CgalMeshOps.cpp); the cut and refill itself is
// CgalMeshOps' (cgal::cutAroundAndRefill).
#include "mesh/HandleCutting.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include <vtkPolyData.h>

#include <CGAL/Curves_on_surface_topology.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Path_on_surface.h>
#include <CGAL/Surface_mesh.h>

#include "mesh/MeshTopology.h"

namespace hepatica {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Topology = CGAL::Surface_mesh_topology::Curves_on_surface_topology<Mesh>;
using Path = CGAL::Surface_mesh_topology::Path_on_surface<Mesh>;
using EdgeLength = CGAL::Surface_mesh_topology::Euclidean_length_weight_functor<Mesh>;

/// Vertex indices stay the soup's.
Mesh meshOf(const TriangleSoup& soup) {
  Mesh mesh;
  for (const auto& p : soup.points) mesh.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
  for (const auto& t : soup.triangles)
    if (mesh.add_face(Mesh::Vertex_index(std::uint32_t(t[0])), Mesh::Vertex_index(std::uint32_t(t[1])),
                      Mesh::Vertex_index(std::uint32_t(t[2]))) == Mesh::null_face())
      throw std::invalid_argument("handle search needs a manifold, consistently oriented mesh");
  if (!CGAL::is_closed(mesh)) throw std::invalid_argument("handle search needs a closed mesh");
  return mesh;
}

double distance(const TriangleSoup& soup, std::int64_t a, std::int64_t b) {
  const auto &p = soup.points[size_t(a)], &q = soup.points[size_t(b)];
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

/// The path's vertices in walking order (each once) and its length.
HandleLoop loopOf(const Mesh& mesh, const Path& path, const TriangleSoup& soup) {
  HandleLoop loop;
  std::set<std::int64_t> seen;
  for (std::size_t i = 0; i < path.length(); ++i) {
    const auto h = path[i];
    const std::int64_t a = mesh.source(h).idx(), b = mesh.target(h).idx();
    loop.length += distance(soup, a, b);
    for (std::int64_t v : {a, b})
      if (seen.insert(v).second) loop.vertices.push_back(v);
  }
  return loop;
}

} // namespace

HandleLoop shortestHandleLoop(const TriangleSoup& soup, size_t maxBasePoints, Progress& progress) {
  const Mesh mesh = meshOf(soup);
  const Topology topology(mesh);
  const EdgeLength weight(mesh);
  const size_t n = mesh.number_of_vertices();
  const size_t stride = maxBasePoints > 0 && n > maxBasePoints ? (n + maxBasePoints - 1) / maxBasePoints : 1;
  HandleLoop best;
  for (size_t v = 0; v < n; v += stride) {
    if (v % (64 * stride) == 0) progress.report(double(v) / double(n), "looking for the shortest handle loop");
    const auto h = mesh.halfedge(Mesh::Vertex_index(std::uint32_t(v)));
    if (h == Mesh::null_halfedge()) continue;
    const Path path = topology.compute_shortest_non_contractible_cycle_with_base_point(h, weight);
    if (path.length() == 0) return {}; // genus 0: nothing is non-contractible
    HandleLoop loop = loopOf(mesh, path, soup);
    if (best.vertices.empty() || loop.length < best.length) best = std::move(loop);
  }
  return best;
}

namespace {

MeshTopology topologyOf(const TriangleSoup& soup) { return analyzeTopology(polyDataFromSoup(soup)); }

} // namespace

HandleCutReport cutHandles(TriangleSoup& soup, const HandleCutOptions& options, Progress& progress) {
  HandleCutReport report;
  for (int i = 0; i < options.maxHandles; ++i) {
    const MeshTopology before = topologyOf(soup);
    if (!before.closed() || before.components != 1 || before.genus() <= 0) break;
    Progress search = progress.sub(double(i) / options.maxHandles, (i + 0.8) / options.maxHandles);
    const HandleLoop loop = shortestHandleLoop(soup, options.maxBasePoints, search);
    if (loop.vertices.empty()) break;
    if (loop.length > options.maxLoopLength) {
      report.refusedLoopLength = loop.length;
      break;
    }
    TriangleSoup cut = soup;
    cgal::RepairCounts counts;
    try {
      counts = cgal::cutAroundAndRefill(cut, loop.vertices, options.refill);
    } catch (const std::invalid_argument& e) {
      report.failure = e.what();
      break;
    }
    if (counts.selfIntersectionsRemaining > 0) {
      report.failure = "the patches closing the " + std::to_string(int(loop.length + 0.5)) +
                       " mm loop's cut intersect the surface";
      break;
    }
    const MeshTopology after = topologyOf(cut);
    if (!after.closed() || after.components != 1 || after.genus() != before.genus() - 1) {
      report.failure = "cutting the " + std::to_string(int(loop.length + 0.5)) +
                       " mm loop did not remove one handle (genus " + std::to_string(after.genus()) + ", " +
                       std::to_string(after.components) + " pieces" + (after.closed() ? "" : ", open") + ")";
      break;
    }
    soup = std::move(cut);
    report.loopLengths.push_back(loop.length);
    report.facesRemoved += counts.facesRemovedAroundDefects;
    report.facesAdded += counts.holeFacesAdded;
  }
  progress.report(1.0);
  return report;
}

} // namespace hepatica
