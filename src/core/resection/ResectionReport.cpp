#include "resection/ResectionReport.h"

namespace hepatica {

nlohmann::json planReport(const HepatectomyPlan& plan) {
  nlohmann::json segments = nlohmann::json::array();
  for (int s = 1; s <= 8; ++s) segments.push_back({{"name", segmentName(s)}, {"volume_ml", plan.segments.volumeML[s]}});
  nlohmann::json paths = nlohmann::json::array(), pathInfo = nlohmann::json::array();
  for (const SurfaceCurve& c : plan.paths) {
    paths.push_back(c.name);
    pathInfo.push_back({{"name", c.name}, {"points", c.points.size()}, {"length_mm", c.length()}, {"closed", c.closed},
                        {"file", c.name + ".mrk.json"}});
  }
  const Vec3 b = plan.portal.bifurcationPoint(), c = plan.hepatic.confluence();
  nlohmann::json umbilical = nullptr;
  if (const CouinaudFrame& f = plan.segments.frame; f.umbilicalBoundary) {
    const Vec3 &p = f.umbilicalPlane.point, &n = f.umbilicalPlane.normal;
    const Vec3 &s = f.umbilicalPortion.front(), &e = f.umbilicalPortion.back();
    umbilical = {{"point_lps", {p[0], p[1], p[2]}}, {"normal", {n[0], n[1], n[2]}},
                 {"portion_start_lps", {s[0], s[1], s[2]}}, {"portion_end_lps", {e[0], e[1], e[2]}}};
  }
  return {{"liver_volume_ml", plan.segments.liverVolumeML},
          {"segments", segments},
          {"paths", paths},
          {"method", toString(plan.segments.method)},
          {"left_boundary", plan.segments.frame.umbilicalBoundary ? "umbilical fissure" : "left hepatic vein"},
          {"umbilical_plane", umbilical},
          {"segments_file", "segments.seg.nrrd"},
          {"path_details", pathInfo},
          {"portal_bifurcation_lps", {b[0], b[1], b[2]}},
          {"hepatic_confluence_lps", {c[0], c[1], c[2]}},
          {"grid_spacing_mm", plan.segments.labels.geometry.spacing},
          {"unreached_voxels", plan.segments.unreachedVoxels},
          {"warnings", plan.warnings},
          {"seconds", {{"skeletons", plan.skeletonSeconds}, {"segments", plan.segmentSeconds}, {"paths", plan.pathSeconds}}}};
}

nlohmann::json virtualResectionReport(const VirtualResection& r, const ResectionChoice& choice,
                                      const PlacedMask* segments) {
  nlohmann::json out;
  if (choice.by == "segments") {
    nlohmann::json names = nlohmann::json::array();
    for (int s : choice.removedSegments) names.push_back(segmentName(s));
    out["removed_segments"] = names;
  } else {
    out["by"] = choice.by;
    out["sources"] = choice.sources;
  }
  out["resected_ml"] = r.volumes.resectedML;
  out["remnant_ml"] = r.volumes.remnantML;
  out["tumour_ml"] = r.volumes.tumourML;
  out["flrv_ml"] = r.volumes.flrvML;
  out["flrv_percent"] = r.volumes.flrvPercent;
  if (segments) {
    nlohmann::json split = nlohmann::json::array();
    const SegmentSplit s = splitBySegment(r, *segments);
    for (int k = 1; k <= 8; ++k)
      split.push_back({{"name", segmentName(k)}, {"resected_ml", s.resectedML[k]}, {"remnant_ml", s.remnantML[k]}});
    out["segments_split"] = split;
  }
  return out;
}

} // namespace hepatica
