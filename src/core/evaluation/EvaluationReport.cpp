#include "evaluation/EvaluationReport.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "plot/BoxStatistics.h"
#include "plot/SvgWriter.h"

namespace hepatica {

std::array<double, 5> metricErrors(const SegmentationMetrics& m) { return {m.voe, m.rvd, m.asd, m.rmsd, m.msd}; }

std::array<double, 6> metricScores(const SegmentationMetrics& m) {
  const SliverScores& s = m.scores;
  return {s.voe, s.rvd, s.asd, s.rmsd, s.msd, s.total};
}

namespace {

const char* const kNames[] = {"VOE", "RVD", "ASD", "RMSD", "MSD"};
const char* const kUnits[] = {"%", "%", "mm", "mm", "mm"};

template <size_t N>
void meanSd(const std::vector<std::array<double, N>>& rows, std::array<double, N>& mean, std::array<double, N>& sd) {
  const double n = double(rows.size());
  for (size_t k = 0; k < N; ++k) {
    double sum = 0, sq = 0;
    for (const auto& r : rows) sum += r[k];
    mean[k] = rows.empty() ? std::nan("") : sum / n;
    for (const auto& r : rows) sq += (r[k] - mean[k]) * (r[k] - mean[k]);
    sd[k] = rows.size() < 2 ? (rows.empty() ? std::nan("") : 0.0) : std::sqrt(sq / (n - 1));
  }
}

std::string fixed(double v, int precision) {
  if (std::isnan(v)) return "–";
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

std::string plusMinus(double mean, double sd, int precision) {
  return fixed(mean, precision) + " ± " + fixed(sd, precision);
}

/// Column k of the successful cases: errors 0..4, total score 5.
std::vector<double> column(const std::vector<EvaluatedCase>& cases, int k) {
  std::vector<double> v;
  for (const auto& c : cases)
    if (c.ok) v.push_back(k < 5 ? metricErrors(c.metrics)[k] : c.metrics.scores.total);
  return v;
}

} // namespace

EvaluationSummary summarizeCases(const std::vector<EvaluatedCase>& cases) {
  std::vector<std::array<double, 5>> errors;
  std::vector<std::array<double, 6>> scores;
  EvaluationSummary s;
  for (size_t i = 0; i < cases.size(); ++i) {
    if (!cases[i].ok) continue;
    errors.push_back(metricErrors(cases[i].metrics));
    scores.push_back(metricScores(cases[i].metrics));
    if (s.worst < 0 || cases[i].metrics.scores.total < cases[size_t(s.worst)].metrics.scores.total) s.worst = int(i);
  }
  s.count = int(errors.size());
  meanSd(errors, s.meanErrors, s.sdErrors);
  meanSd(scores, s.meanScores, s.sdScores);
  return s;
}

plot::Figure metricsFigure(const std::vector<EvaluatedCase>& cases) {
  const EvaluationSummary s = summarizeCases(cases);
  std::vector<std::string> names;
  for (const auto& c : cases)
    if (c.ok) names.push_back(c.name);
  plot::Figure f;
  f.title = "Distribution over " + std::to_string(s.count) + " case(s)";
  f.columns = 3;
  for (int k = 0; k < 6; ++k) {
    plot::Panel p;
    const std::string letter = std::string("(") + char('a' + k) + ") ";
    p.title = letter + (k < 5 ? kNames[k] : "Total score");
    p.yLabel = k < 5 ? std::string(kNames[k]) + " [" + kUnits[k] + "]" : "score";
    const double mean = k < 5 ? s.meanErrors[size_t(k)] : s.meanScores[5];
    const double sd = k < 5 ? s.sdErrors[size_t(k)] : s.sdScores[5];
    p.categories = {"mean " + plusMinus(mean, sd, k == 5 ? 1 : 2)};
    plot::Distribution d;
    d.name = k < 5 ? kNames[k] : "total score";
    d.values = column(cases, k);
    d.pointLabels = names;
    d.color = plot::paletteColor(k == 5 ? 2 : 0);
    p.distributions.push_back(d);
    f.panels.push_back(p);
  }
  return f;
}

namespace {

const char* const kStyle = R"(body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;margin:2em;color:#222}
table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #ccc;padding:3px 8px;text-align:right}
th{background:#f2f2f2}td.name,th.name{text-align:left}tr.worst{background:#fde2d4}td.extreme{font-weight:bold;color:#b03000}
tr.failed td{color:#888}.figure{margin:1em 0}p.note{color:#555})";

std::string esc(const std::string& s) { return plot::escapeXml(s); }

std::string summaryTable(const std::vector<EvaluatedCase>& cases, const EvaluationSummary& s) {
  std::ostringstream h;
  h << "<table class=\"summary\">\n<tr><th class=\"name\">metric</th><th>mean ± sd</th><th>median</th><th>min</th>"
       "<th>max</th><th>score mean ± sd</th></tr>\n";
  for (int k = 0; k < 6; ++k) {
    const plot::BoxStatistics b = plot::boxStatistics(column(cases, k));
    const int p = k == 5 ? 1 : 2;
    const std::string name = k < 5 ? std::string(kNames[k]) + " [" + kUnits[k] + "]" : "total score";
    const std::string meanSd = k < 5 ? plusMinus(s.meanErrors[size_t(k)], s.sdErrors[size_t(k)], p)
                                     : plusMinus(s.meanScores[5], s.sdScores[5], p);
    const bool any = b.count > 0;
    h << "<tr><td class=\"name\">" << esc(name) << "</td><td>" << meanSd << "</td><td>"
      << (any ? fixed(b.median, p) : "–") << "</td><td>" << (any ? fixed(b.min, p) : "–") << "</td><td>"
      << (any ? fixed(b.max, p) : "–") << "</td><td>"
      << (k < 5 ? plusMinus(s.meanScores[size_t(k)], s.sdScores[size_t(k)], 1) : meanSd) << "</td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

/// Per metric, the index of the case with the lowest score (the largest error
/// relative to the rater's), -1 when no case succeeded.
std::array<int, 6> extremeCases(const std::vector<EvaluatedCase>& cases) {
  std::array<int, 6> worst;
  worst.fill(-1);
  for (size_t i = 0; i < cases.size(); ++i) {
    if (!cases[i].ok) continue;
    const auto sc = metricScores(cases[i].metrics);
    for (int k = 0; k < 6; ++k)
      if (worst[size_t(k)] < 0 || sc[size_t(k)] < metricScores(cases[size_t(worst[size_t(k)])].metrics)[size_t(k)])
        worst[size_t(k)] = int(i);
  }
  return worst;
}

std::string caseTable(const std::vector<EvaluatedCase>& cases, const EvaluationSummary& s) {
  const std::array<int, 6> extreme = extremeCases(cases);
  std::ostringstream h;
  h << "<table class=\"cases\">\n<tr><th class=\"name\">case</th>";
  for (int k = 0; k < 5; ++k) h << "<th>" << kNames[k] << " [" << kUnits[k] << "]</th>";
  for (int k = 0; k < 5; ++k) h << "<th>score " << kNames[k] << "</th>";
  h << "<th>total</th><th class=\"name\">error</th></tr>\n";
  for (size_t i = 0; i < cases.size(); ++i) {
    const EvaluatedCase& c = cases[i];
    const char* cls = !c.ok ? "failed" : int(i) == s.worst ? "worst" : "case";
    h << "<tr class=\"" << cls << "\"><td class=\"name\" title=\"" << esc(c.segmentation) << "\">" << esc(c.name)
      << "</td>";
    if (!c.ok) {
      h << "<td colspan=\"11\"></td><td class=\"name\">" << esc(c.error) << "</td></tr>\n";
      continue;
    }
    const auto e = metricErrors(c.metrics);
    const auto sc = metricScores(c.metrics);
    auto mark = [&](int k) { return extreme[size_t(k)] == int(i) ? " class=\"extreme\"" : ""; };
    for (int k = 0; k < 5; ++k) h << "<td" << mark(k) << ">" << fixed(e[size_t(k)], 2) << "</td>";
    for (int k = 0; k < 5; ++k) h << "<td>" << fixed(sc[size_t(k)], 1) << "</td>";
    h << "<td" << mark(5) << ">" << fixed(sc[5], 1) << "</td><td class=\"name\"></td></tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

} // namespace

std::string evaluationReportHtml(const std::vector<EvaluatedCase>& cases, const std::string& title) {
  const EvaluationSummary s = summarizeCases(cases);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << esc(title)
    << "</title>\n<style>\n" << kStyle << "\n</style>\n</head>\n<body>\n<h1>" << esc(title) << "</h1>\n";
  h << "<p class=\"counts\">" << s.count << " of " << cases.size() << " case(s) evaluated";
  if (s.count < int(cases.size())) h << ", " << int(cases.size()) - s.count << " failed";
  h << ". SLIVER07 metrics; scores 100 for a perfect segmentation, 75 for the rater's error (docs/evaluation.md).</p>\n";
  if (s.worst >= 0) {
    const EvaluatedCase& w = cases[size_t(s.worst)];
    h << "<p class=\"worst\">Worst case: <b>" << esc(w.name) << "</b> (total score " << fixed(w.metrics.scores.total, 1)
      << "; VOE " << fixed(w.metrics.voe, 2) << " %, ASD " << fixed(w.metrics.asd, 2) << " mm, MSD "
      << fixed(w.metrics.msd, 2) << " mm).</p>\n";
  }
  h << "<h2>Summary</h2>\n" << summaryTable(cases, s);
  if (s.count > 0) h << "<div class=\"figure\">\n" << plot::svgElement(metricsFigure(cases)) << "</div>\n";
  h << "<h2>Cases</h2>\n<p class=\"note\">Highlighted row: the lowest total score; bold: the lowest score of each "
       "metric.</p>\n"
    << caseTable(cases, s) << "</body>\n</html>\n";
  return h.str();
}

} // namespace hepatica
