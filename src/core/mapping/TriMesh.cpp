#include "mapping/TriMesh.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

namespace hepatica {

namespace {

struct RawTriangles {
  std::vector<std::array<int, 3>> tris;
  std::vector<int> cell;
  size_t fanned = 0, dropped = 0;
};

RawTriangles collectTriangles(vtkPolyData* poly) {
  RawTriangles raw;
  vtkCellArray* polys = poly->GetPolys();
  if (!polys) return raw;
  auto it = vtk::TakeSmartPointer(polys->NewIterator());
  int cellId = 0;
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++cellId) {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    if (n > 3) ++raw.fanned;
    for (vtkIdType k = 1; k + 1 < n; ++k) {
      std::array<int, 3> t{int(ids[0]), int(ids[k]), int(ids[k + 1])};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        ++raw.dropped; // a repeated vertex has no area and breaks the cotangent weights
        continue;
      }
      raw.tris.push_back(t);
      raw.cell.push_back(cellId);
    }
  }
  return raw;
}

// Points with identical coordinates (OBJ exports split vertices at texture
// seams) -> the first of them, in input order; identity when none repeat.
std::vector<int> weldExactDuplicates(vtkPolyData* poly, size_t& merged) {
  const vtkIdType n = poly->GetNumberOfPoints();
  std::vector<std::array<double, 3>> x(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) poly->GetPoint(i, x[size_t(i)].data());
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return x[size_t(a)] < x[size_t(b)]; });
  std::vector<int> rep(static_cast<size_t>(n));
  std::iota(rep.begin(), rep.end(), 0);
  merged = 0;
  for (size_t k = 1; k < order.size(); ++k)
    if (x[size_t(order[k])] == x[size_t(order[k - 1])]) {
      rep[size_t(order[k])] = rep[size_t(order[k - 1])];
      ++merged;
    }
  return rep;
}

// Makes neighbouring faces traverse their shared edge in opposite directions
// (breadth-first over manifold edges), flipping the smaller part of each
// component. Returns the number of faces flipped.
size_t orientConsistently(Faces& F) {
  const int nf = int(F.rows());
  std::vector<std::tuple<std::uint64_t, int, bool>> edges; // key, face, forward (min -> max)
  edges.reserve(size_t(3) * nf);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = std::uint32_t(F(f, k)), b = std::uint32_t(F(f, (k + 1) % 3));
      edges.emplace_back(std::min(a, b) << 32 | std::max(a, b), f, a < b);
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<std::pair<int, bool>>> next(static_cast<size_t>(nf)); // neighbour, same direction
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    if (std::get<0>(edges[i]) != std::get<0>(edges[i + 1])) continue;
    if (i + 2 < edges.size() && std::get<0>(edges[i + 2]) == std::get<0>(edges[i])) continue; // non-manifold
    if (i > 0 && std::get<0>(edges[i - 1]) == std::get<0>(edges[i])) continue;
    const int f = std::get<1>(edges[i]), g = std::get<1>(edges[i + 1]);
    const bool same = std::get<2>(edges[i]) == std::get<2>(edges[i + 1]);
    next[size_t(f)].emplace_back(g, same);
    next[size_t(g)].emplace_back(f, same);
  }
  std::vector<signed char> flip(static_cast<size_t>(nf), -1);
  size_t flipped = 0;
  for (int seed = 0; seed < nf; ++seed) {
    if (flip[size_t(seed)] >= 0) continue;
    std::vector<int> component{seed};
    flip[size_t(seed)] = 0;
    for (size_t head = 0; head < component.size(); ++head) {
      const int f = component[head];
      for (auto [g, same] : next[size_t(f)])
        if (flip[size_t(g)] < 0) {
          flip[size_t(g)] = static_cast<signed char>(same ? !flip[size_t(f)] : flip[size_t(f)]);
          component.push_back(g);
        }
    }
    size_t count = 0;
    for (int f : component) count += flip[size_t(f)];
    const bool invert = 2 * count > component.size();
    for (int f : component)
      if ((flip[size_t(f)] != 0) != invert) {
        std::swap(F(f, 1), F(f, 2));
        ++flipped;
      }
  }
  return flipped;
}

} // namespace

TriMesh fromPolyData(vtkPolyData* poly, TriMeshConversion* conversion) {
  if (!poly || !poly->GetPoints()) throw std::invalid_argument("mesh has no points");
  RawTriangles raw = collectTriangles(poly);
  if (raw.tris.empty()) throw std::invalid_argument("mesh has no triangles");
  size_t merged = 0, collapsed = 0;
  const std::vector<int> rep = weldExactDuplicates(poly, merged);
  if (merged > 0) {
    std::vector<std::array<int, 3>> kept;
    std::vector<int> keptCell;
    for (size_t f = 0; f < raw.tris.size(); ++f) {
      std::array<int, 3> t{rep[size_t(raw.tris[f][0])], rep[size_t(raw.tris[f][1])], rep[size_t(raw.tris[f][2])]};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        ++collapsed;
        continue;
      }
      kept.push_back(t);
      keptCell.push_back(raw.cell[f]);
    }
    raw.tris.swap(kept);
    raw.cell.swap(keptCell);
  }
  const vtkIdType nPoints = poly->GetNumberOfPoints();
  std::vector<int> newIndex(nPoints, -1);
  for (const auto& t : raw.tris)
    for (int v : t) newIndex[v] = 0;
  std::vector<int> original;
  for (vtkIdType p = 0; p < nPoints; ++p)
    if (newIndex[p] == 0) {
      newIndex[p] = int(original.size());
      original.push_back(int(p));
    }
  TriMesh mesh;
  mesh.V.resize(Eigen::Index(original.size()), 3);
  for (size_t i = 0; i < original.size(); ++i) {
    double x[3];
    poly->GetPoint(original[i], x);
    mesh.V.row(Eigen::Index(i)) << x[0], x[1], x[2];
  }
  mesh.F.resize(Eigen::Index(raw.tris.size()), 3);
  for (size_t f = 0; f < raw.tris.size(); ++f)
    for (int k = 0; k < 3; ++k) mesh.F(Eigen::Index(f), k) = newIndex[raw.tris[f][k]];
  const size_t reoriented = orientConsistently(mesh.F);
  if (conversion) {
    conversion->changes.clear();
    if (reoriented) conversion->changes.push_back("reoriented " + std::to_string(reoriented) + " triangles consistently");
    if (raw.fanned) conversion->changes.push_back("triangulated " + std::to_string(raw.fanned) + " polygons");
    if (merged) conversion->changes.push_back("merged " + std::to_string(merged) + " duplicate points");
    if (collapsed) conversion->changes.push_back("dropped " + std::to_string(collapsed) + " triangles collapsed by merging");
    if (raw.dropped) conversion->changes.push_back("dropped " + std::to_string(raw.dropped) + " triangles with a repeated vertex");
    const vtkIdType unused = nPoints - vtkIdType(original.size()) - vtkIdType(merged);
    if (unused > 0) conversion->changes.push_back("dropped " + std::to_string(unused) + " points used by no triangle");
    if (poly->GetNumberOfCells() != poly->GetNumberOfPolys())
      conversion->changes.push_back("ignored " + std::to_string(poly->GetNumberOfCells() - poly->GetNumberOfPolys()) +
                                    " vertex/line/strip cells");
    conversion->originalPoint = std::move(original);
    conversion->originalCell = std::move(raw.cell);
  }
  return mesh;
}

vtkSmartPointer<vtkPolyData> toPolyData(const Matrix3Xr& V, const Faces& F) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) points->SetPoint(i, V(i, 0), V(i, 1), V(i, 2));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->AllocateExact(F.rows(), 3 * F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const vtkIdType ids[3] = {F(f, 0), F(f, 1), F(f, 2)};
    cells->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(cells);
  return poly;
}

vtkSmartPointer<vtkPolyData> toPolyData(const TriMesh& mesh) { return toPolyData(mesh.V, mesh.F); }

MeshTopology topologyOf(const TriMesh& mesh) {
  MeshTopology t;
  const int nf = mesh.faceCount();
  t.faces = size_t(nf);
  // Undirected edges bucketed by their smaller vertex (counting sort), each
  // bucket sorted by the other vertex: runs are the faces of one edge. A
  // vertex has few edges, so this is linear in practice (3x faster than
  // sorting all 3F edges at 50k vertices).
  const size_t nv = size_t(mesh.vertexCount());
  std::vector<int> start(nv + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++start[size_t(std::min(mesh.F(f, k), mesh.F(f, (k + 1) % 3))) + 1];
  for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::pair<int, int>> edges(size_t(3) * nf); // (larger vertex, face)
  std::vector<int> fill(start.begin(), start.end() - 1);
  std::vector<char> used(nv, 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      used[size_t(a)] = 1;
      edges[size_t(fill[size_t(std::min(a, b))]++)] = {std::max(a, b), f};
    }
  std::vector<int> parent(static_cast<size_t>(nf));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (size_t v = 0; v < nv; ++v) {
    const size_t end = size_t(start[v + 1]);
    std::sort(edges.begin() + start[v], edges.begin() + long(end));
    for (size_t i = size_t(start[v]); i < end;) {
      size_t j = i + 1;
      while (j < end && edges[j].first == edges[i].first) {
        parent[find(edges[j].second)] = find(edges[i].second);
        ++j;
      }
      ++t.edges;
      if (j - i == 1) ++t.boundaryEdges;
      else if (j - i > 2) ++t.nonManifoldEdges;
      i = j;
    }
  }
  t.vertices = size_t(std::count(used.begin(), used.end(), 1));
  for (int f = 0; f < nf; ++f)
    if (find(f) == f) ++t.components;
  t.eulerCharacteristic = long(t.vertices) - long(t.edges) + long(t.faces);
  return t;
}

void requireGenusZero(const TriMesh& mesh, const std::string& what) {
  const MeshTopology t = topologyOf(mesh);
  const std::string fix = "; repair it first (hepatica-cli surface --repair)";
  if (t.faces == 0) throw std::invalid_argument(what + " has no triangles");
  if (t.components > 1)
    throw std::invalid_argument(what + " has " + std::to_string(t.components) +
                                " components, a spherical map needs exactly one closed genus-0 surface" + fix);
  if (t.nonManifoldEdges > 0)
    throw std::invalid_argument(what + " is not a 2-manifold: " + std::to_string(t.nonManifoldEdges) +
                                " edges are shared by three or more triangles" + fix);
  if (t.boundaryEdges > 0)
    throw std::invalid_argument(what + " is not closed: it has " + std::to_string(t.boundaryEdges) +
                                " boundary edges (holes)" + fix);
  if (t.genus() != 0)
    throw std::invalid_argument(what + " has genus " + std::to_string(t.genus()) +
                                " (Euler characteristic " + std::to_string(t.eulerCharacteristic) +
                                "), a spherical map needs genus 0" + fix);
  if (t.vertices != size_t(mesh.vertexCount()))
    throw std::invalid_argument(what + " has " + std::to_string(mesh.vertexCount() - long(t.vertices)) +
                                " vertices used by no triangle");
}

Eigen::VectorXd faceAreas(const Matrix3Xr& V, const Faces& F) {
  Eigen::VectorXd a(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p = V.row(F(f, 0)), q = V.row(F(f, 1)), r = V.row(F(f, 2));
    a[f] = 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

double meanEdgeLength(const Matrix3Xr& V, const Faces& F) {
  if (F.rows() == 0) return 0.0;
  double sum = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) sum += (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
  return sum / double(3 * F.rows()); // every interior edge counted twice, which cancels in the mean
}

double signedVolume(const Matrix3Xr& V, const Faces& F) {
  double sum = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p = V.row(F(f, 0)), q = V.row(F(f, 1)), r = V.row(F(f, 2));
    sum += p.dot(q.cross(r));
  }
  return sum / 6.0;
}

} // namespace hepatica
