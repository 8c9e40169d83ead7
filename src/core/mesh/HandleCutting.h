#pragma once
// Handles (tunnels) of a closed surface: the shortest loop around one, found
// with CGAL's Surface_mesh_topology (the only user of that package; its
// templates stay in HandleCutting.cpp), and the repair that cuts a surface
// along such loops and closes both sides (docs/surface.md "Handles").
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/CgalMeshOps.h"
#include "util/Progress.h"

namespace hepatica {

/// A closed edge path on the surface that cannot be shrunk to a point.
struct HandleLoop {
  std::vector<std::int64_t> vertices; ///< in path order, each once; empty when there is none (genus 0)
  double length = 0;                  ///< sum of its edge lengths (mesh units, mm)
};

/// The shortest non-contractible cycle of a closed, manifold, consistently
/// oriented soup, edges weighted by their length (CGAL 5.5
/// Curves_on_surface_topology). The exact search runs one Dijkstra per
/// vertex; above `maxBasePoints` vertices only that many evenly spread base
/// points are tried, so the loop found may be a little longer than the
/// shortest. Throws std::invalid_argument for a soup that is not a closed
/// manifold mesh.
HandleLoop shortestHandleLoop(const TriangleSoup& soup, size_t maxBasePoints = 500,
                              Progress& progress = noProgress());

struct HandleCutOptions {
  /// Only loops up to this length are cut (mm): a liver's real tunnels
  /// (vessel bridges, export defects) are short; a longer one is refused.
  double maxLoopLength = 60;
  int maxHandles = 4;
  size_t maxBasePoints = 500;
  cgal::RepairSettings refill; ///< hole filling and the clean-up after the cut
};

struct HandleCutReport {
  std::vector<double> loopLengths; ///< of the handles cut, in order
  double refusedLoopLength = 0;    ///< the shortest loop of the first handle left uncut (> limit), 0 = none
  std::string failure;             ///< why a cut was undone ("" = none)
  size_t facesRemoved = 0, facesAdded = 0;
};

/// While the surface has genus > 0 and its shortest handle loop is within
/// the limit: remove the faces around the loop, fill the two holes (faired),
/// and keep the cut only when the genus fell by one with one closed piece
/// left. `soup` must be one closed manifold piece; it is replaced by the cut
/// surface (unchanged when nothing was cut).
HandleCutReport cutHandles(TriangleSoup& soup, const HandleCutOptions& options, Progress& progress = noProgress());

} // namespace hepatica
