// hepatica-cli evaluate: SLIVER07 metrics (VOE, RVD, ASD, RMSD, MSD and
// scores) of a segmentation against a reference, for one pair or a CSV of
// cases (docs/evaluation.md).
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "CliSupport.h"
#include "evaluation/EvaluationReport.h"
#include "evaluation/SegmentationMetrics.h"
#include "io/IOCommon.h"
#include "io/TextFile.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "plot/PngWriter.h"
#include "plot/SvgWriter.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

#include <vtkImageData.h>

namespace hepatica::cli {

namespace {

namespace fs = std::filesystem;

struct EvaluateArgs {
  std::string reference, segmentation, batch, table, json, plots, html;
  int referenceLabel = 0, segmentationLabel = 0, threads = 0;
  bool quiet = false;
};

/// A binary mask read from a file, with its grid.
struct Mask {
  std::vector<std::uint8_t> voxels;
  std::array<int, 3> dims{0, 0, 0};
  ImageGeometry geometry;
};

bool segmentHasLabel(const Segment& s, int label) {
  auto original = s.tags.find("OriginalLabelValue");
  if (original != s.tags.end()) return original->second == std::to_string(label);
  return s.labelValue == label;
}

/// .seg.nrrd and friends: the union of the segments with the label (all when 0).
Mask maskFromSegmentation(const std::string& path, int label) {
  io::SegmentationReadOptions options;
  options.labelValue = label;
  auto node = io::readSegmentation(path, options);
  if (!node->hasGrid()) throw io::IOError(path, "segmentation has no voxel grid");
  Mask m;
  node->dimensions(m.dims.data());
  m.geometry = node->geometry();
  m.voxels.assign(size_t(m.dims[0]) * m.dims[1] * m.dims[2], 0);
  int used = 0;
  for (const Segment& s : node->segments()) {
    if (label != 0 && !segmentHasLabel(s, label)) continue;
    auto segMask = node->segmentMask(s.id);
    const auto* p = static_cast<const std::uint8_t*>(segMask->GetScalarPointer());
    for (size_t i = 0; i < m.voxels.size(); ++i) m.voxels[i] |= p[i];
    ++used;
  }
  if (label != 0 && used == 0) throw io::IOError(path, "no segment with label " + std::to_string(label));
  return m;
}

/// Labelmap volumes (any voxel type, DICOM included): voxels equal to the
/// label, or nonzero when it is 0.
Mask maskFromVolume(const std::string& path, int label) {
  auto volume = io::readVolume(path);
  vtkImageData* image = volume->imageData();
  if (image->GetNumberOfScalarComponents() != 1) throw io::IOError(path, "a labelmap needs one scalar component");
  Mask m;
  image->GetDimensions(m.dims.data());
  m.geometry = volume->geometry();
  m.voxels = labelMask(image, label);
  if (label != 0 && std::find(m.voxels.begin(), m.voxels.end(), 1) == m.voxels.end())
    throw io::IOError(path, "label " + std::to_string(label) + " not found in labelmap");
  return m;
}

Mask readMask(const std::string& path, int label) {
  switch (io::detectFileKind(path)) {
  case io::FileKind::Segmentation: return maskFromSegmentation(path, label);
  case io::FileKind::Volume:
  case io::FileKind::DicomDirectory: return maskFromVolume(path, label);
  default: break;
  }
  io::detail::requireReadableFile(path);
  throw io::IOError(path, "not a labelmap (supported: .seg.nrrd, .nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd, DICOM)");
}

struct Case {
  std::string name, reference, segmentation;
};

SegmentationMetrics evaluateCase(const Case& c, const EvaluateArgs& a, Progress& progress) {
  const Mask ref = readMask(c.reference, a.referenceLabel);
  const Mask seg = readMask(c.segmentation, a.segmentationLabel);
  requireSameGrid(seg.dims, seg.geometry, ref.dims, ref.geometry);
  EvaluationOptions options;
  options.threads = a.threads;
  return evaluateMasks(seg.voxels.data(), ref.voxels.data(), seg.dims, seg.geometry.spacing, options, progress);
}

/// JSON numbers; infinite values (empty masks) become null, as JSON has no infinity.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

const char* const kKeys[] = {"VOE", "RVD", "ASD", "RMSD", "MSD"};

std::array<double, 5> errorsOf(const SegmentationMetrics& m) { return metricErrors(m); }
std::array<double, 6> scoresOf(const SegmentationMetrics& m) { return metricScores(m); }

nlohmann::json metricsJson(const std::array<double, 5>& errors, const std::array<double, 6>& scores) {
  nlohmann::json j;
  for (int i = 0; i < 5; ++i) j[kKeys[i]] = number(errors[i]);
  j["scores"] = nlohmann::json::object();
  for (int i = 0; i < 5; ++i) j["scores"][kKeys[i]] = number(scores[i]);
  j["scores"]["total"] = number(scores[5]);
  return j;
}

nlohmann::json caseJson(const Case& c, const SegmentationMetrics& m) {
  nlohmann::json j = metricsJson(errorsOf(m), scoresOf(m));
  j["name"] = c.name;
  j["reference"] = c.reference;
  j["segmentation"] = c.segmentation;
  j["voxels"] = {{"segmentation", m.segmentationVoxels}, {"reference", m.referenceVoxels},
                 {"intersection", m.intersectionVoxels}};
  j["borderVoxels"] = {{"segmentation", m.segmentationBorderVoxels}, {"reference", m.referenceBorderVoxels}};
  if (m.msdVoxel[0] >= 0) {
    j["largestError"] = {{"voxel", m.msdVoxel}, {"on", m.msdOnSegmentation ? "segmentation" : "reference"}};
  }
  return j;
}

std::string formatNumber(double v, int precision = 2) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

void printMetrics(std::ostream& out, const SegmentationMetrics& m) {
  const auto e = errorsOf(m);
  const auto s = scoresOf(m);
  const char* units[] = {"%", "%", "mm", "mm", "mm"};
  char line[128];
  std::snprintf(line, sizeof line, "%-6s %10s %-3s %7s\n", "metric", "value", "", "score");
  out << line;
  for (int i = 0; i < 5; ++i) {
    std::snprintf(line, sizeof line, "%-6s %10s %-3s %7s\n", kKeys[i], formatNumber(e[i]).c_str(), units[i],
                  formatNumber(s[i], 1).c_str());
    out << line;
  }
  std::snprintf(line, sizeof line, "%-6s %10s %-3s %7s\n", "total", "", "", formatNumber(s[5], 1).c_str());
  out << line;
}

// ---- batch ----------------------------------------------------------------

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (ch == '"') {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"') fields.back() += line[++i];
      else quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      fields.emplace_back();
    } else if (ch != '\r') {
      fields.back() += ch;
    }
  }
  for (auto& f : fields) {
    f.erase(0, f.find_first_not_of(" \t"));
    f.erase(f.find_last_not_of(" \t") + 1);
  }
  return fields;
}

std::string stemOf(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  for (const char* ext : {".seg.nrrd", ".nii.gz", ".nrrd", ".nhdr", ".nii", ".mha", ".mhd"})
    if (io::detail::endsWith(io::detail::lower(name), ext)) return name.substr(0, name.size() - std::strlen(ext));
  return name;
}

/// Column order from an optional header row "reference,segmentation[,name]"
/// (any order); relative paths are relative to the CSV's folder.
std::vector<Case> readCases(const std::string& csvPath) {
  io::detail::requireReadableFile(csvPath);
  std::ifstream in(csvPath);
  const fs::path base = fs::path(csvPath).parent_path();
  auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (base / p).string(); };
  int refCol = 0, segCol = 1, nameCol = 2;
  std::vector<Case> cases;
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    auto f = splitCsvLine(line);
    if (f.size() == 1 && f[0].empty()) continue;
    if (!f[0].empty() && f[0][0] == '#') continue;
    if (cases.empty() && (io::detail::lower(f[0]) == "reference" || io::detail::lower(f[0]) == "segmentation" ||
                          io::detail::lower(f[0]) == "name")) {
      for (int c = 0; c < int(f.size()); ++c) {
        const std::string h = io::detail::lower(f[c]);
        if (h == "reference") refCol = c;
        else if (h == "segmentation") segCol = c;
        else if (h == "name") nameCol = c;
      }
      continue;
    }
    if (int(f.size()) <= std::max(refCol, segCol) || f[refCol].empty() || f[segCol].empty())
      throw io::IOError(csvPath, "line " + std::to_string(lineNo) + ": needs the columns reference,segmentation[,name]");
    Case c{int(f.size()) > nameCol ? f[nameCol] : "", resolve(f[refCol]), resolve(f[segCol])};
    if (c.name.empty()) c.name = stemOf(c.segmentation);
    cases.push_back(c);
  }
  if (cases.empty()) throw io::IOError(csvPath, "no cases (expected lines reference,segmentation[,name])");
  return cases;
}

struct CaseResult {
  Case c;
  bool ok = false;
  SegmentationMetrics metrics;
  std::string error;
};

using Summary = EvaluationSummary;

std::vector<EvaluatedCase> evaluatedCases(const std::vector<CaseResult>& results) {
  std::vector<EvaluatedCase> out;
  for (const auto& r : results) out.push_back({r.c.name, r.c.reference, r.c.segmentation, r.ok, r.metrics, r.error});
  return out;
}

Summary summarize(const std::vector<CaseResult>& results) { return summarizeCases(evaluatedCases(results)); }

/// DIR/metrics.png and DIR/metrics.svg (the folder is created).
void writePlots(const std::vector<CaseResult>& results, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw io::IOError(dir, "cannot create the plot folder");
  const plot::Figure figure = metricsFigure(evaluatedCases(results));
  plot::writePng(figure, (fs::path(dir) / "metrics.png").string());
  plot::writeSvg(figure, (fs::path(dir) / "metrics.svg").string());
}

void writeHtml(const std::vector<CaseResult>& results, const std::string& title, const std::string& path,
               const std::vector<std::string>& inputs) {
  const std::string text = evaluationReportHtml(evaluatedCases(results), title);
  io::WriteOptions options;
  options.protectedInputs = inputs;
  io::writeTextFile(path, text, options);
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string csvNumber(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string csvRow(const std::string& name, const std::string& ref, const std::string& seg,
                   const std::array<double, 5>& e, const std::array<double, 6>& s, const std::string& error) {
  std::string row = csvField(name) + "," + csvField(ref) + "," + csvField(seg);
  for (double v : e) row += "," + csvNumber(v);
  for (double v : s) row += "," + csvNumber(v);
  return row + "," + csvField(error) + "\n";
}

void writeTable(const std::vector<CaseResult>& results, const Summary* summary, const std::string& path,
                const std::vector<std::string>& inputs) {
  std::string text = "name,reference,segmentation,VOE,RVD,ASD,RMSD,MSD,"
                     "score_VOE,score_RVD,score_ASD,score_RMSD,score_MSD,score_total,error\n";
  const std::array<double, 5> noErrors{NAN, NAN, NAN, NAN, NAN};
  const std::array<double, 6> noScores{NAN, NAN, NAN, NAN, NAN, NAN};
  for (const auto& r : results)
    text += r.ok ? csvRow(r.c.name, r.c.reference, r.c.segmentation, errorsOf(r.metrics), scoresOf(r.metrics), "")
                 : csvRow(r.c.name, r.c.reference, r.c.segmentation, noErrors, noScores, r.error);
  if (summary) {
    text += csvRow("mean", "", "", summary->meanErrors, summary->meanScores, "");
    text += csvRow("sd", "", "", summary->sdErrors, summary->sdScores, "");
  }
  io::WriteOptions options;
  options.protectedInputs = inputs;
  io::writeTextFile(path, text, options);
}

nlohmann::json batchJson(const std::vector<CaseResult>& results, const Summary& s) {
  nlohmann::json cases = nlohmann::json::array();
  for (const auto& r : results) {
    if (r.ok) cases.push_back(caseJson(r.c, r.metrics));
    else cases.push_back({{"name", r.c.name}, {"reference", r.c.reference}, {"segmentation", r.c.segmentation},
                          {"error", r.error}});
  }
  return {{"cases", cases},
          {"summary",
           {{"count", s.count},
            {"failed", int(results.size()) - s.count},
            {"mean", metricsJson(s.meanErrors, s.meanScores)},
            {"sd", metricsJson(s.sdErrors, s.sdScores)}}}};
}

void printBatch(std::ostream& out, const std::vector<CaseResult>& results, const Summary& s) {
  char line[256];
  std::snprintf(line, sizeof line, "%-20s %8s %8s %8s %8s %8s %7s\n", "case", "VOE%", "RVD%", "ASD", "RMSD", "MSD",
                "score");
  out << line;
  for (const auto& r : results) {
    if (!r.ok) {
      out << r.c.name << ": error: " << r.error << "\n";
      continue;
    }
    const auto e = errorsOf(r.metrics);
    std::snprintf(line, sizeof line, "%-20s %8s %8s %8s %8s %8s %7s\n", r.c.name.c_str(), formatNumber(e[0]).c_str(),
                  formatNumber(e[1]).c_str(), formatNumber(e[2]).c_str(), formatNumber(e[3]).c_str(),
                  formatNumber(e[4]).c_str(), formatNumber(r.metrics.scores.total, 1).c_str());
    out << line;
  }
  auto pm = [&](double m, double sd, int p) { return formatNumber(m, p) + "±" + formatNumber(sd, p); };
  out << "mean ± sd over " << s.count << " case(s):";
  for (int i = 0; i < 5; ++i) out << " " << kKeys[i] << " " << pm(s.meanErrors[i], s.sdErrors[i], 2);
  out << " score " << pm(s.meanScores[5], s.sdScores[5], 1) << "\n";
  if (s.worst >= 0)
    out << "worst case: " << results[size_t(s.worst)].c.name << " (score "
        << formatNumber(results[size_t(s.worst)].metrics.scores.total, 1) << ")\n";
}

int runBatch(const EvaluateArgs& a, StderrProgress& progress) {
  const std::vector<Case> cases = readCases(a.batch);
  std::vector<CaseResult> results;
  for (size_t i = 0; i < cases.size(); ++i) {
    progress.progress().report(double(i) / cases.size(), "case " + cases[i].name);
    CaseResult r;
    r.c = cases[i];
    try {
      r.metrics = evaluateCase(cases[i], a, noProgress());
      r.ok = true;
    } catch (const io::IOError& e) {
      r.error = e.what();
    } catch (const std::invalid_argument& e) {
      r.error = e.what();
    }
    results.push_back(r);
  }
  progress.progress().report(1.0, "done");
  const Summary summary = summarize(results);
  if (!a.table.empty()) writeTable(results, &summary, a.table, {a.batch});
  if (!a.json.empty()) writeJson(batchJson(results, summary), a.json);
  if (!a.plots.empty() && summary.count > 0) writePlots(results, a.plots);
  if (!a.plots.empty() && summary.count == 0) std::cerr << "hepatica-cli evaluate: no case succeeded, no plots written\n";
  if (!a.html.empty()) writeHtml(results, "Segmentation evaluation: " + fs::path(a.batch).filename().string(), a.html, {a.batch});
  if (a.json != "-") printBatch(std::cout, results, summary);
  const int failed = int(results.size()) - summary.count;
  if (failed == 0) return Success;
  std::cerr << "hepatica-cli evaluate: " << failed << " of " << results.size() << " case(s) failed\n";
  return BadInput;
}

int runSingle(const EvaluateArgs& a, StderrProgress& progress) {
  const Case c{stemOf(a.segmentation), a.reference, a.segmentation};
  const SegmentationMetrics m = evaluateCase(c, a, progress.progress());
  if (!a.table.empty()) writeTable({CaseResult{c, true, m, ""}}, nullptr, a.table, {a.reference, a.segmentation});
  if (!a.json.empty()) writeJson(caseJson(c, m), a.json);
  if (a.json != "-") printMetrics(std::cout, m);
  return Success;
}

int runEvaluate(const EvaluateArgs& a) {
  const bool single = !a.reference.empty() || !a.segmentation.empty();
  if (a.batch.empty() && (a.reference.empty() || a.segmentation.empty()))
    throw BadInputError("give --reference and --segmentation, or --batch CASES.csv");
  if (!a.batch.empty() && single) throw BadInputError("--batch cannot be combined with --reference/--segmentation");
  if (a.batch.empty() && (!a.plots.empty() || !a.html.empty()))
    throw BadInputError("--plots and --html show distributions over cases: they need --batch CASES.csv");
  if (a.referenceLabel < 0 || a.segmentationLabel < 0) throw BadInputError("label values must be >= 0");
  StderrProgress progress("evaluate", a.quiet);
  return a.batch.empty() ? runSingle(a, progress) : runBatch(a, progress);
}

} // namespace

void addEvaluateCommand(CLI::App& app, int& exitCode) {
  auto* cmd = app.add_subcommand("evaluate", "SLIVER07 metrics (VOE, RVD, ASD, RMSD, MSD, scores) of a segmentation "
                                             "against a reference, or of a CSV of cases");
  auto a = std::make_shared<EvaluateArgs>();
  cmd->add_option("--reference", a->reference, "Reference labelmap (.seg.nrrd, .nii.gz, .nrrd, .mha, DICOM ...)");
  cmd->add_option("--segmentation", a->segmentation, "Segmentation labelmap on the same grid");
  cmd->add_option("--reference-label", a->referenceLabel, "Label of the reference to use (0 = any nonzero)")
      ->capture_default_str();
  cmd->add_option("--segmentation-label", a->segmentationLabel, "Label of the segmentation to use (0 = any nonzero)")
      ->capture_default_str();
  cmd->add_option("--batch", a->batch, "CSV of cases: reference,segmentation[,name] (relative to the CSV's folder)");
  cmd->add_option("--table", a->table, "Write a CSV table of the metrics (batch: plus mean and sd rows)");
  cmd->add_option("--json", a->json, "Write the metrics as JSON ('-' = stdout)");
  cmd->add_option("--plots", a->plots, "Batch: write DIR/metrics.png and DIR/metrics.svg (distribution of each metric "
                                       "and the total score over the cases)");
  cmd->add_option("--html", a->html, "Batch: write a self-contained HTML report (summary, figure, per-case table)");
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No progress on stderr");
  cmd->callback([a, &exitCode] { exitCode = runGuarded("evaluate", [&] { return runEvaluate(*a); }); });
}

} // namespace hepatica::cli
