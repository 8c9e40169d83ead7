#pragma once
// The JSON report of a hepatectomy plan and of a virtual resection, one
// format for `hepatica-cli resection --json` and the Resection module's
// "Save report" (docs/resection.md lists the keys).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "resection/HepatectomyPlan.h"
#include "resection/VirtualResection.h"

namespace hepatica {

/// liver_volume_ml, segments, paths, method, segments_file, path_details,
/// portal_bifurcation_lps, hepatic_confluence_lps, grid_spacing_mm,
/// unreached_voxels, warnings, seconds {skeletons, segments, paths}.
nlohmann::json planReport(const HepatectomyPlan& plan);

/// How a virtual resection was chosen: the removed segments, or "plane" /
/// "curves" with the names of the nodes that defined it.
struct ResectionChoice {
  std::vector<int> removedSegments; ///< 1-8; empty for a plane or curves
  std::string by = "segments";      ///< "segments", "plane", "curves"
  std::vector<std::string> sources; ///< plane / curve names
};

/// removed_segments (segments only) or by + sources, resected_ml,
/// remnant_ml, tumour_ml, flrv_ml, flrv_percent; with `segments` also
/// segments_split: [{name, resected_ml, remnant_ml}].
nlohmann::json virtualResectionReport(const VirtualResection& r, const ResectionChoice& choice,
                                      const PlacedMask* segments = nullptr);

} // namespace hepatica
