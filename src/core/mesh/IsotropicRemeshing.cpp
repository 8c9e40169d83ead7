#include "mesh/IsotropicRemeshing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include <vtkPolyData.h>

#include "mesh/CgalMeshOps.h"
#include "mesh/MeshTopology.h"

namespace hepatica {

double edgeLengthForVertexCount(double area, int vertices) {
  return std::sqrt(4.0 * area / (std::sqrt(3.0) * 2.0 * double(vertices)));
}

namespace {

void validate(const RemeshOptions& o, const MeshTopology& t) {
  if (o.targetEdgeLength < 0 || !std::isfinite(o.targetEdgeLength))
    throw std::invalid_argument("target edge length must be a positive number");
  if (o.targetEdgeLength == 0 && o.targetVertices < 4) throw std::invalid_argument("target vertex count must be >= 4");
  if (o.iterations < 1 || o.maxAttempts < 1) throw std::invalid_argument("remeshing needs at least one iteration");
  if (!t.closed())
    throw std::invalid_argument("remeshing needs a closed 2-manifold surface (" + std::to_string(t.boundaryEdges) +
                                " boundary, " + std::to_string(t.nonManifoldEdges) +
                                " non-manifold edges): repair the surface first");
}

struct Attempt {
  TriangleSoup soup;
  double edgeLength = 0;
  double deviation = 1e300; // |achieved / target - 1|
};

/// Remeshes with the area-based edge length, then corrects it from the
/// achieved count until within tolerance; keeps the best try. V ~ L^-k with
/// k = 2 in theory; from the second try on, k is fitted to the last two
/// tries (splits and collapses make the count respond less than that).
Attempt remeshToCount(const TriangleSoup& soup, const RemeshOptions& o, int& attempts, Progress& progress) {
  double length = edgeLengthForVertexCount(surfaceArea(soup), o.targetVertices);
  double previousLength = 0, previousCount = 0;
  Attempt best;
  for (attempts = 1; attempts <= o.maxAttempts; ++attempts) {
    progress.report(double(attempts - 1) / o.maxAttempts, "remeshing (edge length " + std::to_string(length) + ")");
    TriangleSoup out = cgal::isotropicRemesh(soup, length, o.iterations);
    const double count = double(out.points.size());
    const double ratio = count / o.targetVertices;
    if (std::abs(ratio - 1) < best.deviation) best = {std::move(out), length, std::abs(ratio - 1)};
    if (best.deviation <= o.tolerance) break;
    double k = 2;
    if (previousCount > 0 && count != previousCount && length != previousLength)
      k = std::clamp(-std::log(count / previousCount) / std::log(length / previousLength), 0.5, 4.0);
    previousLength = length;
    previousCount = count;
    length *= std::pow(ratio, 1.0 / k);
  }
  attempts = std::min(attempts, o.maxAttempts);
  return best;
}

} // namespace

vtkSmartPointer<vtkPolyData> remeshIsotropic(vtkPolyData* mesh, const RemeshOptions& options, RemeshReport* report,
                                             Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const MeshTopology before = analyzeTopology(mesh);
  validate(options, before);
  const TriangleSoup soup = soupFromPolyData(mesh);
  Attempt result;
  int attempts = 1;
  if (options.targetEdgeLength > 0) {
    progress.report(0.0, "remeshing");
    result = {cgal::isotropicRemesh(soup, options.targetEdgeLength, options.iterations), options.targetEdgeLength, 0};
  } else {
    result = remeshToCount(soup, options, attempts, progress);
  }
  auto out = polyDataFromSoup(result.soup);
  const MeshTopology after = analyzeTopology(out);
  if (!after.closed() || after.genus() != before.genus() || after.components != before.components)
    throw std::runtime_error("remeshing changed the topology (genus " + std::to_string(before.genus()) + " -> " +
                             std::to_string(after.genus()) + ")");
  if (report) {
    report->targetVertices = options.targetEdgeLength > 0 ? 0 : options.targetVertices;
    report->edgeLength = result.edgeLength;
    report->vertices = result.soup.points.size();
    report->faces = result.soup.triangles.size();
    report->attempts = attempts;
    report->withinTolerance = options.targetEdgeLength > 0 || result.deviation <= options.tolerance;
    report->volumeBefore = signedVolume(soup);
    report->volumeAfter = signedVolume(result.soup);
    report->genus = after.genus();
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  progress.report(1.0, "remeshed");
  return out;
}

} // namespace hepatica
