#pragma once
// Repair of a raw triangle surface into a closed, outward-oriented 2-manifold
// (MeshFix's job in the paper's pipeline), with a report of every fix, and a
// check that names the defects of a surface without changing it.
#include <stdexcept>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "mesh/CgalMeshOps.h"
#include "mesh/MeshTopology.h"
#include "mesh/VolumetricRebuild.h"
#include "util/Progress.h"

class vtkPolyData;

namespace hepatica {

struct MeshRepairOptions {
  /// Keep only the component with the largest area; otherwise keep all
  /// (and refuse when genus 0 is required, as a genus-0 surface is one piece).
  bool keepLargestComponent = true;
  bool removeSelfIntersections = true;
  /// With removeSelfIntersections: also cut out and refill pleats, faces
  /// folded back onto their neighbours (docs/surface.md).
  bool cutPleats = true;
  bool fillHoles = true;
  /// Fair the hole patches (smooth fill matching the surroundings) rather
  /// than only triangulating and refining them.
  bool fairHoles = true;
  /// Refuse (std::invalid_argument) a result that is not one closed genus-0 surface.
  bool requireGenusZero = true;
  /// Cutting out the self-intersections may lose at most maxAreaLoss of the
  /// area; beyond it (sheets folded through each other, as decimation leaves
  /// them) the surface is rebuilt from a winding-number voxelisation of the
  /// uncut surface (volumetricFallback; off: refused). It runs only where the
  /// surface would otherwise be refused; off by default until measured on all
  /// the livers (slow: minutes under load; docs/surface.md, session 8).
  bool volumetricFallback = false;
  double maxAreaLoss = 0.03;
  /// Rebuild from voxels even where the cut-and-refill repair would do.
  bool alwaysRebuild = false;
  VolumetricRebuildOptions voxels;
  /// With requireGenusZero: cut handles whose shortest loop is at most
  /// maxHandleLoopLength (mm) and close both sides; a longer one is refused.
  /// Runs only on a result that is otherwise closed, one piece, genus > 0;
  /// off by default for the same reason as volumetricFallback.
  bool cutHandles = false;
  double maxHandleLoopLength = 60;
  int maxHandles = 4;
};

/// What repair did (the counts of cgal::RepairCounts) and what came out.
struct MeshRepairReport : cgal::RepairCounts {
  size_t inputVertices = 0, inputFaces = 0;
  size_t outputVertices = 0, outputFaces = 0;
  MeshTopology topologyBefore, topologyAfter;
  long eulerCharacteristic = 0; // after
  long genus = -1;              // after; -1 when not closed
  bool closed = false;          // after
  double volume = 0, area = 0;  // after (signed volume: > 0 = outward)
  /// Area lost by cutting out self-intersections (fraction of the area before).
  double areaLossOfCut = 0;
  bool volumetricRebuild = false; // rebuilt from a voxelisation (see options)
  double voxelSize = 0;
  VolumetricRebuildReport rebuild;
  double volumeBeforeRebuild = 0; ///< of the uncut closed surface (its winding-number integral)
  SurfaceDistance distanceToInput; ///< A = the output, B = the input (only after a rebuild or a handle cut)
  std::vector<double> handleLoopLengths; ///< of the handles cut, in order
  double refusedHandleLoopLength = 0;    ///< shortest loop of a handle left uncut (over the limit)
  std::string handleCutFailure;
  double seconds = 0;
  /// Did any step change the mesh?
  bool changed() const;
  /// One line per fix that was applied, for logs and the CLI.
  std::vector<std::string> fixes() const;
};

/// Thrown when the repaired surface cannot be genus 0; what() names the reason.
class MeshRepairRefused : public std::invalid_argument {
public:
  MeshRepairRefused(const std::string& message, MeshRepairReport report)
      : std::invalid_argument(message), report(std::move(report)) {}
  MeshRepairReport report;
};

struct MeshRepairResult {
  vtkSmartPointer<vtkPolyData> mesh;
  MeshRepairReport report;
};

/// Steps and their order in docs/surface.md. Throws MeshRepairRefused (an
/// std::invalid_argument) when options.requireGenusZero and the result is
/// not one closed genus-0 surface, std::invalid_argument for an empty mesh.
MeshRepairResult repairMesh(vtkPolyData* input, const MeshRepairOptions& options = {},
                            Progress& progress = noProgress());

/// The defects of a surface as it is (nothing is changed).
struct SurfaceDefects {
  MeshTopology topology;
  size_t unusedVertices = 0;    // points no face uses (not a defect: harmless)
  size_t duplicateVertices = 0; // points at exactly the position of another used point
  size_t repeatedVertexFaces = 0;
  size_t duplicateFaces = 0;
  size_t zeroAreaFaces = 0;
  size_t inconsistentEdges = 0; // edges both of whose faces run the same way
  long selfIntersections = -1; // intersecting face pairs; -1 = not checked
  bool inward = false;          // closed, consistent, but facing inward
  /// Defects that stop the mesh from being a closed outward 2-manifold, and
  /// genus / component counts other than one genus-0 piece, as phrases.
  std::vector<std::string> list() const;
  bool genusZeroClosed() const { return list().empty(); }
};

SurfaceDefects findSurfaceDefects(vtkPolyData* mesh, bool checkSelfIntersections = true);

} // namespace hepatica
