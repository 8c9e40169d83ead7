#include "resection/LabelledLiverPreparation.h"

#include <fstream>
#include <sstream>

#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "io/IOCommon.h"
#include "io/ModelIO.h"
#include "mesh/SurfacePreparation.h"
#include "resection/EdgeLabelCurves.h"
#include "scene/ModelNode.h"

namespace hepatica {

namespace {

void toLps(vtkPolyData* poly) {
  vtkPoints* pts = poly->GetPoints();
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i) {
    double p[3];
    pts->GetPoint(i, p);
    p[0] = -p[0], p[1] = -p[1];
    pts->SetPoint(i, p);
  }
  poly->Modified();
}

using Stage = LiverPreparationRefused::Stage;

} // namespace

Matrix3Xr readObjVertices(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io::IOError(path, "cannot open the file");
  std::vector<Vec3> v;
  std::string line;
  for (size_t n = 1; std::getline(in, line); ++n)
    if (line.size() > 2 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) {
      Vec3 p{};
      std::istringstream s(line.substr(2));
      if (!(s >> p[0] >> p[1] >> p[2])) throw io::IOError(path, "line " + std::to_string(n) + ": a vertex needs x y z");
      v.push_back(p);
    }
  if (v.empty()) throw io::IOError(path, "no vertex ('v' line)");
  Matrix3Xr m(Eigen::Index(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.row(Eigen::Index(i)) << v[i][0], v[i][1], v[i][2];
  return m;
}

LabelledLiver prepareLabelledLiver(const std::string& objPath, const std::string& edgesPath, const std::string& esegPath,
                                   const std::vector<LabelledCurveSpec>& specs, const LabelledLiverOptions& options) {
  Matrix3Xr raw = readObjVertices(objPath);
  if (options.rasToLps) raw.col(0) *= -1.0, raw.col(1) *= -1.0;
  const LabelledEdges edges = readMeshCnnEdges(edgesPath, esegPath);
  std::vector<SurfaceCurve> curves;
  LabelledLiver out;
  out.inputVertices = size_t(raw.rows());
  for (const LabelledCurveSpec& spec : specs) {
    try {
      curves.push_back(labelledCurve(raw, edges, spec.label, spec.name));
    } catch (const std::invalid_argument& e) {
      throw LiverPreparationRefused(Stage::Curves, objPath + ": " + e.what());
    }
    out.rawLengths.push_back(curves.back().length());
  }
  vtkSmartPointer<vtkPolyData> input = io::readModel(objPath)->polyData();
  if (options.rasToLps) toLps(input);
  std::string lastFold;
  for (const double factor : options.vertexFactors) {
    ++out.attempts;
    SurfacePreparationOptions prep;
    prep.remeshOptions.targetVertices = int(factor * options.vertices);
    prep.repairOptions.volumetricFallback = prep.repairOptions.cutHandles = options.repairFallbacks;
    try {
      out.surface = prepareSurface(input, prep).mesh;
    } catch (const std::invalid_argument& e) {
      throw LiverPreparationRefused(Stage::Repair, objPath + ": " + e.what());
    }
    try {
      out.mapped = mapLiver(fromPolyData(out.surface), noProgress(), objPath);
    } catch (const std::runtime_error& e) { // folded: try the next tessellation
      lastFold = e.what();
      continue;
    }
    for (const SurfaceCurve& c : curves) out.curves.push_back(snapCurveToSurface(c, out.surface, options.snapSpacing));
    return out;
  }
  throw LiverPreparationRefused(Stage::Map, objPath + ": the conformal map folds at every tried vertex count (last: " +
                                                lastFold + ")");
}

} // namespace hepatica
