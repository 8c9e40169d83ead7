#include "mesh/MeshTopology.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <vector>

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkIdList.h>
#include <vtkPolyData.h>

namespace hepatica {

namespace {
// Union-find over faces to count connected components.
struct DisjointSets {
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  size_t find(size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(size_t a, size_t b) { parent[find(a)] = find(b); }
  std::vector<size_t> parent;
};
} // namespace

MeshTopology analyzeTopology(vtkPolyData* mesh) {
  MeshTopology t;
  if (!mesh || !mesh->GetPolys()) return t;
  std::vector<std::vector<vtkIdType>> triangles;
  vtkCellArray* polys = mesh->GetPolys();
  auto it = vtk::TakeSmartPointer(polys->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    for (vtkIdType k = 1; k + 1 < n; ++k) triangles.push_back({ids[0], ids[k], ids[k + 1]});
  }
  t.faces = triangles.size();
  std::unordered_map<unsigned long long, std::pair<int, size_t>> edgeFaces; // count, first face
  std::vector<char> used(mesh->GetNumberOfPoints(), 0);
  DisjointSets sets(triangles.size());
  for (size_t f = 0; f < triangles.size(); ++f) {
    for (int e = 0; e < 3; ++e) {
      vtkIdType a = triangles[f][e], b = triangles[f][(e + 1) % 3];
      used[a] = 1;
      auto key = (static_cast<unsigned long long>(std::min(a, b)) << 32) | static_cast<unsigned long long>(std::max(a, b));
      auto [pos, inserted] = edgeFaces.try_emplace(key, 0, f);
      if (!inserted) sets.unite(f, pos->second.second);
      ++pos->second.first;
    }
  }
  t.vertices = static_cast<size_t>(std::count(used.begin(), used.end(), 1));
  t.edges = edgeFaces.size();
  for (auto& [key, info] : edgeFaces) {
    if (info.first == 1) ++t.boundaryEdges;
    else if (info.first > 2) ++t.nonManifoldEdges;
  }
  for (size_t f = 0; f < triangles.size(); ++f)
    if (sets.find(f) == f) ++t.components;
  t.eulerCharacteristic = long(t.vertices) - long(t.edges) + long(t.faces);
  return t;
}

} // namespace hepatica
