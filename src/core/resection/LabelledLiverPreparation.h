#pragma once
// A liver mesh with curves given as labelled edges (MeshCNN style, the
// tsmcn livers) made ready for projection: the curves are read on the raw
// mesh, whose vertex ids the .edges file uses, then the surface is repaired
// and remeshed (mesh/SurfacePreparation) and mapped to the sphere, and the
// curves carried onto the prepared surface by closest point
// (resection/CurveSnapping). A remeshed decimated liver occasionally gets a
// conformal map that folds a few triangles; another tessellation of the same
// surface usually does not, so other vertex counts are tried before giving up.
#include <stdexcept>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

#include "resection/CurveSnapping.h"
#include "resection/projection/CurveProjection.h"

class vtkPolyData;

namespace hepatica {

struct LabelledLiverOptions {
  int vertices = 6000;                        ///< remeshing target of the first attempt
  std::vector<double> vertexFactors{1.0, 1.5, 2.0}; ///< attempts: vertices x factor, in order
  /// The mesh is in RAS (x to the patient's right, y anterior; the tsmcn
  /// meshes are): negate x and y (a rotation) to bring it to LPS.
  bool rasToLps = true;
  double snapSpacing = 1.0;                   ///< mm between curve samples on the prepared surface
  /// The repair's voxel rebuild and handle cutting (docs/surface.md, session 8);
  /// off keeps the set of livers the projection study was measured on.
  bool repairFallbacks = false;
};

struct LabelledCurveSpec {
  int label = 0;
  std::string name;
};

struct LabelledLiver {
  vtkSmartPointer<vtkPolyData> surface;      ///< prepared: closed, genus 0, LPS
  MappedLiver mapped;                        ///< its mesh and conformal map
  std::vector<SnappedCurve> curves;          ///< one per spec, in order, on `surface`
  std::vector<double> rawLengths;            ///< curve lengths on the raw mesh (mm)
  size_t inputVertices = 0;                  ///< "v" lines of the OBJ
  int attempts = 0;                          ///< remeshing attempts used (1 = the first vertex count)
};

/// Why a liver could not be prepared; what() is "<obj path>: <reason>".
struct LiverPreparationRefused : std::invalid_argument {
  enum class Stage { Curves, Repair, Map };
  LiverPreparationRefused(Stage stage, const std::string& message) : std::invalid_argument(message), stage(stage) {}
  Stage stage; ///< Curves: a label has no edges; Repair: not one closed genus-0 piece; Map: folds at every vertex count
};

/// Throws io::IOError for unreadable or mismatched files and
/// LiverPreparationRefused (naming `objPath` and the reason) for a liver
/// that cannot be prepared.
LabelledLiver prepareLabelledLiver(const std::string& objPath, const std::string& edgesPath, const std::string& esegPath,
                                   const std::vector<LabelledCurveSpec>& curves, const LabelledLiverOptions& options = {});

/// The "v" lines of an OBJ file in file order (the ids labelled edges refer
/// to; a general mesh reader may split vertices whose normals differ per face).
Matrix3Xr readObjVertices(const std::string& path);

} // namespace hepatica
