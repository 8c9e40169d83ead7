#pragma once
// Summaries of a batch of evaluated cases: mean and sd per metric, the
// Figure 3 style plot (distribution of VOE, RVD, ASD, RMSD, MSD and the total
// score over the cases) and a self-contained HTML report.
#include <array>
#include <string>
#include <vector>

#include "evaluation/SegmentationMetrics.h"
#include "plot/Figure.h"

namespace hepatica {

struct EvaluatedCase {
  std::string name, reference, segmentation;
  bool ok = false; // false: `error` says why there are no metrics
  SegmentationMetrics metrics;
  std::string error;
};

/// VOE, RVD, ASD, RMSD, MSD.
std::array<double, 5> metricErrors(const SegmentationMetrics& m);
/// Scores of VOE, RVD, ASD, RMSD, MSD and the total.
std::array<double, 6> metricScores(const SegmentationMetrics& m);

/// Mean and sample standard deviation (n - 1; 0 for one case, NaN for none)
/// of each error and score over the cases that succeeded; a non-finite error
/// (an empty mask) makes its mean and sd infinite or NaN.
struct EvaluationSummary {
  std::array<double, 5> meanErrors{}, sdErrors{};
  std::array<double, 6> meanScores{}, sdScores{};
  int count = 0;
  int worst = -1; // index (into the cases) of the lowest total score; -1 if none succeeded
};
EvaluationSummary summarizeCases(const std::vector<EvaluatedCase>& cases);

/// Six panels, (a) VOE .. (e) MSD and (f) total score: a box and one point per
/// case (labelled with the case name), the mean ± sd under each box.
plot::Figure metricsFigure(const std::vector<EvaluatedCase>& cases);

/// A standalone HTML page (inline CSS and SVG, no external resources): the
/// summary table (mean ± sd, median, range), the figure, one row per case with
/// the worst case marked and the largest error per metric emphasised, and the
/// failed cases with their errors.
std::string evaluationReportHtml(const std::vector<EvaluatedCase>& cases, const std::string& title);

} // namespace hepatica
