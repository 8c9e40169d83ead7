#include "resection/HepatectomyPlan.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <vtkImageData.h>

#include "mesh/LabelSurface.h"
#include "scene/SegmentationNode.h"

namespace hepatica {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void checkVessel(const Mask& vessel, const Mask& liver, const std::string& what, double minInside) {
  if (!vessel.sameGrid(liver)) throw std::invalid_argument(what + ": not on the liver's voxel grid");
  size_t total = 0, inside = 0;
  for (size_t v = 0; v < vessel.size(); ++v)
    if (vessel.data[v]) ++total, inside += liver.data[v] ? 1 : 0;
  if (total == 0) throw std::invalid_argument(what + ": the vessel mask is empty (no voxel on the liver's grid)");
  const double fraction = double(inside) / double(total);
  if (fraction < minInside)
    throw std::invalid_argument(what + ": only " + std::to_string(int(std::round(100 * fraction))) +
                                "% of the vessel lies inside the liver (vessels outside the liver: check that both "
                                "are in the same coordinate frame)");
}

} // namespace

HepatectomyPlan planHepatectomy(const HepatectomyInputs& in, const HepatectomyOptions& options, Progress& progress) {
  const size_t liverVoxels = countNonZero(in.liver.mask);
  if (liverVoxels == 0) throw std::invalid_argument("liver: the mask is empty");
  checkVessel(in.portal, in.liver.mask, "portal veins", options.minVesselInsideFraction);
  checkVessel(in.hepatic, in.liver.mask, "hepatic veins", options.minVesselInsideFraction);
  HepatectomyPlan plan;
  auto t = Clock::now();
  auto skeleton = [&](const Mask& m, const std::string& what, double a, double b) {
    PlacedMask placed{m, in.liver.geometry};
    Progress sub = progress.sub(a, b);
    SkeletonResult r = skeletonizeVessels(placed, what, options.skeleton, sub);
    if (r.droppedVoxels > 0.05 * r.vesselVoxels)
      plan.warnings.push_back(what + ": " + std::to_string(int(std::round(100.0 * r.droppedVoxels / r.vesselVoxels))) +
                              "% of the voxels are not connected to the largest piece and were left out");
    return r.skeleton;
  };
  VesselSkeleton portal = skeleton(in.portal, "portal veins", 0.0, 0.15);
  const std::vector<uint8_t> inside = insideFlags(portal, in.liver);
  plan.portal = identifyPortalBranches(std::move(portal), inside, options.rules);
  plan.hepatic = identifyHepaticVeins(skeleton(in.hepatic, "hepatic veins", 0.15, 0.3), options.rules);
  plan.skeletonSeconds = since(t);
  t = Clock::now();
  Progress segProgress = progress.sub(0.3, 0.8);
  plan.segments = computeFunctionalSegments(in.liver, plan.portal, plan.hepatic, options.segments, segProgress);
  plan.segmentSeconds = since(t);
  if (options.segments.umbilicalFissure && !plan.segments.frame.umbilicalBoundary)
    plan.warnings.push_back("left portal vein: no umbilical portion found (its main stem never runs anteriorly for " +
                            std::to_string(int(options.segments.umbilicalMinLengthMM)) +
                            " mm); segment IV is separated from II/III by the left hepatic vein");
  for (int s = 1; s <= 8; ++s)
    if (plan.segments.volumeML[s] <= 0) plan.warnings.push_back(std::string("segment ") + segmentName(s) + " is empty");
  t = Clock::now();
  progress.report(0.8, "resection paths");
  vtkSmartPointer<vtkPolyData> surface = in.liverSurface;
  if (!surface) {
    LabelSurfaceOptions so;
    so.computeNormals = false;
    surface = surfaceFromMask(imageFromMask(in.liver.mask), in.liver.geometry, so);
  }
  plan.surface = fromPolyData(surface);
  const std::vector<int> labels = vertexSegments(plan.surface, plan.segments.labels);
  for (const PathDefinition& def : standardResectionPaths()) {
    std::vector<SurfaceCurve> pieces = boundaryCurves(plan.surface, labels, def);
    if (pieces.empty()) {
      plan.warnings.push_back(def.name + ": the segments on its two sides do not meet on the surface (no path)");
      continue;
    }
    SurfaceCurve c = pieces.front();
    c.points = resamplePolyline(c.points, c.closed, options.pathPointSpacingMM);
    plan.paths.push_back(std::move(c));
  }
  plan.pathSeconds = since(t);
  progress.report(1.0);
  return plan;
}

vtkSmartPointer<SegmentationNode> segmentsToNode(const FunctionalSegments& segments) {
  // Couinaud colours as in common atlases (one hue per segment).
  static const Color colours[9] = {{0, 0, 0},         {0.95, 0.85, 0.35}, {0.55, 0.75, 0.95}, {0.35, 0.55, 0.9},
                                   {0.6, 0.85, 0.55}, {0.95, 0.6, 0.45}, {0.85, 0.45, 0.75}, {0.55, 0.4, 0.85},
                                   {0.95, 0.45, 0.5}};
  auto node = vtkSmartPointer<SegmentationNode>::Take(SegmentationNode::New());
  node->setName("Functional segments");
  std::vector<Segment> list;
  for (int s = 1; s <= 8; ++s) {
    Segment seg;
    seg.id = std::string("Segment_") + segmentName(s);
    seg.name = segmentName(s);
    seg.color = colours[s];
    seg.labelValue = s;
    seg.layer = 0;
    list.push_back(seg);
  }
  std::vector<vtkSmartPointer<vtkImageData>> layers{imageFromMask(segments.labels.mask)};
  node->setContent(layers, list, segments.labels.geometry);
  return node;
}

} // namespace hepatica
