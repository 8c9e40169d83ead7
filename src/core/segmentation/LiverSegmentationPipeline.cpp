#include "segmentation/LiverSegmentationPipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <vtkImageData.h>
#include <vtkPointData.h>

#include "scene/MarkupsNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "segmentation/SeedCheck.h"

namespace hepatica {

// ---------------------------------------------------------------- presets

LiverSegmentationParameters LiverSegmentationParameters::paper() {
  LiverSegmentationParameters p;
  p.graphCut.mode = GraphCutMode::Slice2D;
  p.graphCut.neighbourhood = 8;
  p.compensateWindow = false;
  p.seedModel.covarianceScale = 1.0;
  p.postProcessing.concavityMarginDeg = -1;  // the paper's eq. 12 and T_c only
  p.postProcessing.maxNoduleFraction = 0.5;
  p.postProcessing.maxHoleAreaMM2 = 0;
  p.postProcessing.seedProtectionMM = -1;
  return p;
}

LiverSegmentationParameters LiverSegmentationParameters::best() {
  LiverSegmentationParameters p = paper();
  p.compensateWindow = true;
  p.seedModel.covarianceScale = 4.0;
  p.postProcessing.bottleneckRatio = 0.4;
  p.postProcessing.maxNoduleFraction = 0.15;
  p.postProcessing.maxHoleAreaMM2 = 0;  // 250 measured: VOE equal, ASD worse (docs)
  p.postProcessing.seedProtectionMM = 20;  // docs: seed protection
  p.postProcessing.interSliceFromSeeds = true;  // docs: third round (full grid 13.00 -> see table)
  p.postProcessing.splitPieceHU = 3;  // docs: sixth round A (full grid VOE 10.49 -> 9.74 %)
  // docs: eighth round A: the growth from an even, brighter cut-off piece at the liver's left end
  // (the spleen; full grid VOE 8.74 -> 7.45 %, ASD 2.20 -> 1.76 mm; real CT unchanged)
  p.postProcessing.pieceContrastHU = 3;
  p.postProcessing.pieceReachMM = 30;
  p.postProcessing.pieceMaxSpreadHU = 6;
  p.postProcessing.pieceMinLeftPosition = 0.75;
  // docs: ninth round A: the same growth from a bright, posterior part at the left end where no
  // neck was cut (harness full grid VOE 7.45 -> 6.81 %, ASD 1.76 -> 1.63 mm; real CT unchanged)
  p.postProcessing.leftCoreMinVolumeMM3 = 10000;
  p.postProcessing.leftCoreEdgeHU = 3;
  p.postProcessing.leftCoreMinPosteriorPosition = 0.25;
  // docs: tenth round A: the organ pieces the post-processing erased stay out of the refinement's growth
  // (harness full grid VOE 6.30 -> 5.62 %, ASD 1.58 -> 1.39 mm; real CT unchanged)
  p.postProcessing.guardOrganHU = 2;
  // docs: session 10: the kidney the graph cut took at the liver's inferior, posterior end goes
  // (bench full grid VOE 5.62 -> 5.26 %, ASD 1.39 -> 1.25 mm, score 65.8 -> 68.5; real CT identical)
  p.postProcessing.brightPartHU = 15;
  // docs: session 10 (seg-seed): every seed's mu widened to 1.5 x the grown region's spread, kept
  // inside the region's range (bench full grid VOE 5.62 -> 5.27 %, ASD 1.39 -> 1.31 mm; real CT not worse)
  p.seedModel.meanSpreadFromRegion = 1.5;
  p.seedModel.meanSpreadWithinRegion = 1;
  p.adaptiveModel.enabled = true;  // docs: fourth round (real CT; the phantoms' seeds need no global model)
  // docs: seventh round B (full grid VOE 9.74 -> 8.74 %, ASD 2.64 -> 2.20 mm; real CT DICOM 12.88 -> 8.44 %)
  p.refinement.enabled = p.refinement.twoSided = p.refinement.splitForeign = true;
  p.refinement.localRadiusMM = 2.5;
  p.refinement.edgeStopSigma = 3;
  // docs: ninth round B: the liver-like class capped at 20 HU where its width is noise (harness full
  // grid VOE 6.81 -> 6.30 %; example_ct_sm / example_ct better, the DICOM series unchanged)
  p.refinement.liverClassMaxHU = 20;
  p.refinement.liverClassTissueMM = 3;
  return p;
}

// ---------------------------------------------------------------- JSON

namespace {
std::string modeName(GraphCutMode m) { return m == GraphCutMode::Slice2D ? "slice2d" : "volume3d"; }
GraphCutMode modeFromName(const std::string& s) {
  if (s == "slice2d") return GraphCutMode::Slice2D;
  if (s == "volume3d") return GraphCutMode::Volume3D;
  throw std::invalid_argument("graphCut.mode must be \"slice2d\" or \"volume3d\", not \"" + s + "\"");
}

// Reads j[key] into v when present; records the key as known.
struct Reader {
  const nlohmann::json& j;
  std::string section;
  std::vector<std::string> known;
  template <class T>
  void operator()(const char* key, T& v) {
    known.push_back(key);
    if (!j.contains(key)) return;
    try {
      v = j.at(key).get<T>();
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument("parameter " + section + key + ": " + e.what());
    }
  }
  void finish() const {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::find(known.begin(), known.end(), it.key()) == known.end())
        throw std::invalid_argument("unknown segmentation parameter \"" + section + it.key() + "\"");
  }
};

template <class F>
void readSection(const nlohmann::json& j, const char* name, F&& f) {
  if (!j.contains(name)) return;
  if (!j.at(name).is_object()) throw std::invalid_argument(std::string("parameter section ") + name + " must be an object");
  Reader r{j.at(name), std::string(name) + ".", {}};
  f(r);
  r.finish();
}
} // namespace

void to_json(nlohmann::json& j, const LiverSegmentationParameters& p) {
  const auto& s = p.seedModel;
  const auto& a = p.anisotropy;
  const auto& g = p.graphCut;
  const auto& q = p.postProcessing;
  j = nlohmann::json{
      {"seedModel", {{"window", s.window}, {"windowMM", s.windowMM}, {"covarianceFloor", s.covarianceFloor}, {"covarianceScale", s.covarianceScale}, {"meanSpreadFromRegion", s.meanSpreadFromRegion}, {"meanSpreadWithinRegion", s.meanSpreadWithinRegion}}},
      {"mrl", {{"iterations", p.mrl.iterations}}},
      {"anisotropy",
       {{"window", a.window}, {"kernelRadius", a.kernelRadius}, {"lambda", a.lambda},
        {"intensityScale", a.intensityScale}, {"flatTrace", a.flatTrace}}},
      {"graphCut",
       {{"mode", modeName(g.mode)}, {"neighbourhood", g.neighbourhood}, {"alpha", g.alpha},
        {"noiseSigma", g.noiseSigma}, {"useAnisotropy", g.useAnisotropy}, {"seedRadius", g.seedRadius},
        {"bandRadius", g.bandRadius}, {"bandLow", g.bandLow}, {"bandHigh", g.bandHigh}}},
      {"postProcessing",
       {{"bottleneck", q.bottleneck}, {"bottleneckRatio", q.bottleneckRatio}, {"outerAngleDeg", q.outerAngleDeg},
        {"concavityMarginDeg", q.concavityMarginDeg}, {"maxNoduleFraction", q.maxNoduleFraction},
        {"minArcPixels", q.minArcPixels},
        {"approxEpsilonPixels", q.approxEpsilonPixels}, {"maxCutsPerContour", q.maxCutsPerContour},
        {"interSlice", q.interSlice}, {"overlapBase", q.overlapBase}, {"overlapPerMM", q.overlapPerMM},
        {"fillHoles", q.fillHoles}, {"maxHoleAreaMM2", q.maxHoleAreaMM2},
        {"openHoleMinAreaMM2", q.openHoleMinAreaMM2}, {"openHoleContrastHU", q.openHoleContrastHU},
        {"largestComponent", q.largestComponent}, {"sliceConsistency", q.sliceConsistency},
        {"consistencyOverlap", q.consistencyOverlap}, {"restoreOverlap", q.restoreOverlap},
        {"seedProtectionMM", q.seedProtectionMM}, {"regionProtectFraction", q.regionProtectFraction},
        {"sameTissueHU", q.sameTissueHU}, {"sameTissueRadiusMM", q.sameTissueRadiusMM},
        {"interSliceFromSeeds", q.interSliceFromSeeds}, {"pieceContrastHU", q.pieceContrastHU},
        {"pieceSmoothingMM", q.pieceSmoothingMM}, {"pieceReachMM", q.pieceReachMM},
        {"pieceMinVolumeMM3", q.pieceMinVolumeMM3}, {"pieceMaxSpreadHU", q.pieceMaxSpreadHU},
        {"pieceWindowHU", q.pieceWindowHU}, {"pieceMinLeftPosition", q.pieceMinLeftPosition},
        {"leftCoreMinVolumeMM3", q.leftCoreMinVolumeMM3}, {"leftCoreEdgeHU", q.leftCoreEdgeHU},
        {"leftCoreRingMM", q.leftCoreRingMM}, {"leftCoreMinPosteriorPosition", q.leftCoreMinPosteriorPosition},
        {"splitPieceHU", q.splitPieceHU},
        {"splitPieceLowHU", q.splitPieceLowHU}, {"splitPieceErodeMM", q.splitPieceErodeMM},
        {"splitPieceSmoothingMM", q.splitPieceSmoothingMM},
        {"splitPieceMinFraction", q.splitPieceMinFraction}, {"guardOrganHU", q.guardOrganHU},
        {"guardMinLeftPosition", q.guardMinLeftPosition},
        {"guardMinPosteriorPosition", q.guardMinPosteriorPosition}, {"guardVoxelHU", q.guardVoxelHU},
        {"brightPartHU", q.brightPartHU}, {"brightPartMinVolumeMM3", q.brightPartMinVolumeMM3},
        {"brightPartMaxSuperiorPosition", q.brightPartMaxSuperiorPosition},
        {"brightPartMinPosteriorPosition", q.brightPartMinPosteriorPosition}}},
      {"separation",
       {{"enabled", p.separation.enabled}, {"coreRadiusMM", p.separation.coreRadiusMM},
        {"mergeRatio", p.separation.mergeRatio}, {"removeRegions", p.separation.removeRegions}}},
      {"refinement",
       {{"enabled", p.refinement.enabled}, {"bandInsideMM", p.refinement.bandInsideMM},
        {"bandOutsideMM", p.refinement.bandOutsideMM}, {"smoothingMM", p.refinement.smoothingMM},
        {"outlierSigma", p.refinement.outlierSigma}, {"beta", p.refinement.beta},
        {"edgeScale", p.refinement.edgeScale}, {"interiorMM", p.refinement.interiorMM},
        {"twoSided", p.refinement.twoSided}, {"localRadiusMM", p.refinement.localRadiusMM},
        {"splitForeign", p.refinement.splitForeign}, {"fatHU", p.refinement.fatHU},
        {"keepErasedOut", p.refinement.keepErasedOut}, {"edgeStopSigma", p.refinement.edgeStopSigma},
        {"erasedBrighterHU", p.refinement.erasedBrighterHU}, {"liverClassMaxHU", p.refinement.liverClassMaxHU},
        {"liverClassTissueMM", p.refinement.liverClassTissueMM},
        {"liverClassTissueSigma", p.refinement.liverClassTissueSigma}}},
      {"voi", {{"threshold", p.voiThreshold}, {"marginMM", p.voiMarginMM}, {"stride", p.voiStride}}},
      {"seedCheck", {{"minHU", p.minSeedHU}, {"maxHU", p.maxSeedHU}}},
      {"adaptiveModel",
       {{"enabled", p.adaptiveModel.enabled}, {"iterations", p.adaptiveModel.iterations},
        {"threshold", p.adaptiveModel.threshold}, {"spreadScale", p.adaptiveModel.spreadScale},
        {"textureFromSeeds", p.adaptiveModel.textureFromSeeds}, {"minGrowth", p.adaptiveModel.minGrowth}}},
      {"compensateWindow", p.compensateWindow},
      {"windowCompensation",
       {{"gateSigmas", p.windowCompensation.gateSigmas}, {"gateWindow", p.windowCompensation.gateWindow}}},
      {"threads", p.threads},
      {"keepIntermediateMaps", p.keepIntermediateMaps},
      {"computeSurface", p.computeSurface},
      {"surface",
       {{"maskSmoothingVoxels", p.surface.maskSmoothingVoxels}, {"smoothingIterations", p.surface.smoothingIterations},
        {"passBand", p.surface.passBand}, {"targetVertices", p.surface.targetVertices}}}};
}

LiverSegmentationParameters withParameterPatch(const LiverSegmentationParameters& base, const nlohmann::json& patch) {
  if (!patch.is_object()) throw std::invalid_argument("segmentation parameters must be a JSON object");
  // The patch alone first, so an unknown key is named as the user wrote it.
  LiverSegmentationParameters check = base;
  from_json(patch, check);
  nlohmann::json merged = base;
  merged.merge_patch(patch);
  return merged.get<LiverSegmentationParameters>();
}

void from_json(const nlohmann::json& j, LiverSegmentationParameters& p) {
  if (!j.is_object()) throw std::invalid_argument("segmentation parameters must be a JSON object");
  readSection(j, "seedModel", [&](Reader& r) {
    r("window", p.seedModel.window);
    r("windowMM", p.seedModel.windowMM);
    r("covarianceFloor", p.seedModel.covarianceFloor);
    r("covarianceScale", p.seedModel.covarianceScale);
    r("meanSpreadFromRegion", p.seedModel.meanSpreadFromRegion);
    r("meanSpreadWithinRegion", p.seedModel.meanSpreadWithinRegion);
  });
  readSection(j, "mrl", [&](Reader& r) { r("iterations", p.mrl.iterations); });
  readSection(j, "anisotropy", [&](Reader& r) {
    r("window", p.anisotropy.window);
    r("kernelRadius", p.anisotropy.kernelRadius);
    r("lambda", p.anisotropy.lambda);
    r("intensityScale", p.anisotropy.intensityScale);
    r("flatTrace", p.anisotropy.flatTrace);
  });
  readSection(j, "graphCut", [&](Reader& r) {
    std::string mode = modeName(p.graphCut.mode);
    r("mode", mode);
    p.graphCut.mode = modeFromName(mode);
    r("neighbourhood", p.graphCut.neighbourhood);
    r("alpha", p.graphCut.alpha);
    r("noiseSigma", p.graphCut.noiseSigma);
    r("useAnisotropy", p.graphCut.useAnisotropy);
    r("seedRadius", p.graphCut.seedRadius);
    r("bandRadius", p.graphCut.bandRadius);
    r("bandLow", p.graphCut.bandLow);
    r("bandHigh", p.graphCut.bandHigh);
  });
  readSection(j, "postProcessing", [&](Reader& r) {
    auto& q = p.postProcessing;
    r("bottleneck", q.bottleneck);
    r("bottleneckRatio", q.bottleneckRatio);
    r("outerAngleDeg", q.outerAngleDeg);
    r("concavityMarginDeg", q.concavityMarginDeg);
    r("maxNoduleFraction", q.maxNoduleFraction);
    r("minArcPixels", q.minArcPixels);
    r("approxEpsilonPixels", q.approxEpsilonPixels);
    r("maxCutsPerContour", q.maxCutsPerContour);
    r("interSlice", q.interSlice);
    r("overlapBase", q.overlapBase);
    r("overlapPerMM", q.overlapPerMM);
    r("fillHoles", q.fillHoles);
    r("maxHoleAreaMM2", q.maxHoleAreaMM2);
    r("largestComponent", q.largestComponent);
    r("openHoleMinAreaMM2", q.openHoleMinAreaMM2);
    r("openHoleContrastHU", q.openHoleContrastHU);
    r("sliceConsistency", q.sliceConsistency);
    r("consistencyOverlap", q.consistencyOverlap);
    r("restoreOverlap", q.restoreOverlap);
    r("seedProtectionMM", q.seedProtectionMM);
    r("regionProtectFraction", q.regionProtectFraction);
    r("sameTissueHU", q.sameTissueHU);
    r("sameTissueRadiusMM", q.sameTissueRadiusMM);
    r("interSliceFromSeeds", q.interSliceFromSeeds);
    r("pieceContrastHU", q.pieceContrastHU);
    r("pieceSmoothingMM", q.pieceSmoothingMM);
    r("pieceReachMM", q.pieceReachMM);
    r("pieceMinVolumeMM3", q.pieceMinVolumeMM3);
    r("pieceMaxSpreadHU", q.pieceMaxSpreadHU);
    r("pieceWindowHU", q.pieceWindowHU);
    r("pieceMinLeftPosition", q.pieceMinLeftPosition);
    r("leftCoreMinVolumeMM3", q.leftCoreMinVolumeMM3);
    r("leftCoreEdgeHU", q.leftCoreEdgeHU);
    r("leftCoreRingMM", q.leftCoreRingMM);
    r("leftCoreMinPosteriorPosition", q.leftCoreMinPosteriorPosition);
    r("splitPieceHU", q.splitPieceHU);
    r("splitPieceLowHU", q.splitPieceLowHU);
    r("splitPieceErodeMM", q.splitPieceErodeMM);
    r("splitPieceSmoothingMM", q.splitPieceSmoothingMM);
    r("splitPieceMinFraction", q.splitPieceMinFraction);
    r("guardOrganHU", q.guardOrganHU);
    r("guardMinLeftPosition", q.guardMinLeftPosition);
    r("guardMinPosteriorPosition", q.guardMinPosteriorPosition);
    r("guardVoxelHU", q.guardVoxelHU);
    r("brightPartHU", q.brightPartHU);
    r("brightPartMinVolumeMM3", q.brightPartMinVolumeMM3);
    r("brightPartMaxSuperiorPosition", q.brightPartMaxSuperiorPosition);
    r("brightPartMinPosteriorPosition", q.brightPartMinPosteriorPosition);
  });
  readSection(j, "separation", [&](Reader& r) {
    r("enabled", p.separation.enabled);
    r("coreRadiusMM", p.separation.coreRadiusMM);
    r("mergeRatio", p.separation.mergeRatio);
    r("removeRegions", p.separation.removeRegions);
  });
  readSection(j, "refinement", [&](Reader& r) {
    auto& q = p.refinement;
    r("enabled", q.enabled);
    r("bandInsideMM", q.bandInsideMM);
    r("bandOutsideMM", q.bandOutsideMM);
    r("smoothingMM", q.smoothingMM);
    r("outlierSigma", q.outlierSigma);
    r("beta", q.beta);
    r("edgeScale", q.edgeScale);
    r("interiorMM", q.interiorMM);
    r("twoSided", q.twoSided);
    r("localRadiusMM", q.localRadiusMM);
    r("splitForeign", q.splitForeign);
    r("fatHU", q.fatHU);
    r("keepErasedOut", q.keepErasedOut);
    r("edgeStopSigma", q.edgeStopSigma);
    r("erasedBrighterHU", q.erasedBrighterHU);
    r("liverClassMaxHU", q.liverClassMaxHU);
    r("liverClassTissueMM", q.liverClassTissueMM);
    r("liverClassTissueSigma", q.liverClassTissueSigma);
  });
  readSection(j, "adaptiveModel", [&](Reader& r) {
    r("enabled", p.adaptiveModel.enabled);
    r("iterations", p.adaptiveModel.iterations);
    r("threshold", p.adaptiveModel.threshold);
    r("spreadScale", p.adaptiveModel.spreadScale);
    r("textureFromSeeds", p.adaptiveModel.textureFromSeeds);
    r("minGrowth", p.adaptiveModel.minGrowth);
  });
  readSection(j, "windowCompensation", [&](Reader& r) {
    r("gateSigmas", p.windowCompensation.gateSigmas);
    r("gateWindow", p.windowCompensation.gateWindow);
  });
  readSection(j, "voi", [&](Reader& r) {
    r("threshold", p.voiThreshold);
    r("marginMM", p.voiMarginMM);
    r("stride", p.voiStride);
  });
  readSection(j, "seedCheck", [&](Reader& r) {
    r("minHU", p.minSeedHU);
    r("maxHU", p.maxSeedHU);
  });
  readSection(j, "surface", [&](Reader& r) {
    r("maskSmoothingVoxels", p.surface.maskSmoothingVoxels);
    r("smoothingIterations", p.surface.smoothingIterations);
    r("passBand", p.surface.passBand);
    r("targetVertices", p.surface.targetVertices);
  });
  Reader top{j, "", {"seedModel", "mrl", "anisotropy", "graphCut", "separation", "postProcessing", "refinement", "windowCompensation", "adaptiveModel", "voi", "seedCheck", "surface"}};
  top("compensateWindow", p.compensateWindow);
  top("threads", p.threads);
  top("keepIntermediateMaps", p.keepIntermediateMaps);
  top("computeSurface", p.computeSurface);
  top.finish();
}

// ---------------------------------------------------------------- helpers

double LiverSegmentationResult::totalSeconds() const {
  double t = 0;
  for (const auto& s : timings) t += s.seconds;
  return t;
}

nlohmann::json LiverSegmentationResult::report() const {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : timings) stages.push_back({{"stage", s.stage}, {"seconds", s.seconds}});
  return {{"timings", stages},
          {"totalSeconds", totalSeconds()},
          {"voi", {{"lo", voi.lo}, {"hi", voi.hi}}},
          {"noiseSigma", noiseSigma},
          {"graphNodes", graphNodes},
          {"liverVoxels", countNonZero(mask)}};
}

Volume<float> expandToGrid(const Volume<float>& voiMap, const Box& voi, int nx, int ny, int nz) {
  Volume<float> out(nx, ny, nz, voiMap.spacing, 0.f);
  if (voiMap.size()) paste(voiMap, voi, out);
  return out;
}

namespace {
using Clock = std::chrono::steady_clock;

class StageTimer {
public:
  StageTimer(LiverSegmentationResult& r, Progress& p) : r_(r), p_(p) {}
  void begin(const std::string& name, double fraction) {
    end();
    p_.report(fraction, name);
    name_ = name;
    t0_ = Clock::now();
  }
  void end() {
    if (name_.empty()) return;
    r_.timings.push_back({name_, std::chrono::duration<double>(Clock::now() - t0_).count()});
    name_.clear();
  }

private:
  LiverSegmentationResult& r_;
  Progress& p_;
  std::string name_;
  Clock::time_point t0_;
};

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

void checkIsCT(const Volume<float>& ct) {
  if (ct.size() == 0) throw std::invalid_argument("the CT volume is empty");
  if (ct.nx < 9 || ct.ny < 9) throw std::invalid_argument("the CT slices are too small (need at least 9x9 voxels)");
  const auto mm = std::minmax_element(ct.data.begin(), ct.data.end());
  // Every abdominal CT shows air (outside the body, lungs, bowel gas) near
  // -1000 HU; MR, PET or a labelmap do not have negative values at all.
  if (*mm.first > -300.f || *mm.second > 40000.f)
    throw std::invalid_argument("the volume does not look like a CT in Hounsfield units (values " + fmt(*mm.first) +
                                " .. " + fmt(*mm.second) + "; a CT shows air near -1000 HU)");
}

std::vector<std::array<int, 3>> seedVoxels(const Volume<float>& ct, const ImageGeometry& g,
                                           const std::vector<Vec3>& seedsLPS, const LiverSegmentationParameters& p) {
  if (seedsLPS.empty()) throw std::invalid_argument("no seeds: place at least one seed inside the liver");
  std::vector<std::array<int, 3>> out;
  for (size_t i = 0; i < seedsLPS.size(); ++i) {
    const SeedCheck c = checkSeed(ct, g, int(i), seedsLPS[i], p.seedModel.window, p.minSeedHU, p.maxSeedHU);
    if (!c.ok()) throw std::invalid_argument(c.message);
    out.push_back(c.voxel);
  }
  return out;
}
} // namespace

namespace {
// Bounding box [lo, hi] (inclusive, grid indices) of the voxels of `m` == 1
// 26-connected to the seeds (the seeds' own voxels always count).
std::array<std::array<int, 3>, 2> seedConnectedBox(Mask& m, const std::vector<std::array<int, 3>>& seeds,
                                                   const Progress& progress) {
  std::vector<size_t> stack;
  for (const auto& s : seeds) {
    const size_t i = m.index(s[0], s[1], s[2]);
    m.data[i] = 2;
    stack.push_back(i);
  }
  std::array<int, 3> lo{m.nx, m.ny, m.nz}, hi{-1, -1, -1};
  for (size_t popped = 0; !stack.empty(); ++popped) {
    if (popped % m.sliceSize() == 0) progress.check();
    const size_t i = stack.back();
    stack.pop_back();
    const int x = int(i % m.nx), y = int((i / m.nx) % m.ny), z = int(i / m.sliceSize());
    lo = {std::min(lo[0], x), std::min(lo[1], y), std::min(lo[2], z)};
    hi = {std::max(hi[0], x), std::max(hi[1], y), std::max(hi[2], z)};
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!m.contains(x + dx, y + dy, z + dz)) continue;
          uint8_t& c = m.at(x + dx, y + dy, z + dz);
          if (c == 1) {
            c = 2;
            stack.push_back(m.index(x + dx, y + dy, z + dz));
          }
        }
  }
  return {lo, hi};
}

// A box of cells of size (sx, sy, sz) on the fine grid, grown by the margin and clipped.
// `slack` voxels more on each side: a strided sample stands for the voxels
// up to stride - 1 away on both sides.
Box fineBox(const std::array<std::array<int, 3>, 2>& cells, const std::array<int, 3>& cell,
            const std::array<int, 3>& dims, const std::array<double, 3>& spacing, double marginMM, int slack) {
  Box b;
  for (int a = 0; a < 3; ++a) {
    const int m = int(std::ceil(marginMM / spacing[a])) + slack;
    b.lo[a] = std::max(0, cells[0][a] * cell[a] - m);
    b.hi[a] = std::min(dims[a], (cells[1][a] + 1) * cell[a] + m);
  }
  return b;
}
} // namespace

/// Bounding box (+ margin) of the region of prob > t 26-connected to a seed,
/// found on a 2x2x1 max-pooled grid for speed.
Box volumeOfInterest(const Volume<float>& prob, const std::vector<std::array<int, 3>>& seeds, double t,
                     double marginMM, Progress& progress) {
  Mask coarse((prob.nx + 1) / 2, (prob.ny + 1) / 2, prob.nz, prob.spacing, 0);
  ProgressCounter slices(progress, size_t(std::max(0, prob.nz)), "volume of interest");
  for (int z = 0; z < prob.nz; ++z) {
    for (int y = 0; y < prob.ny; ++y)
      for (int x = 0; x < prob.nx; ++x)
        if (prob.at(x, y, z) > t) coarse.at(x / 2, y / 2, z) = 1;
    slices.done();
  }
  std::vector<std::array<int, 3>> cs;
  for (const auto& s : seeds) cs.push_back({s[0] / 2, s[1] / 2, s[2]});
  return fineBox(seedConnectedBox(coarse, cs, progress), {2, 2, 1}, {prob.nx, prob.ny, prob.nz}, prob.spacing,
                 marginMM, 0);
}

Box volumeOfInterestStrided(const Volume<float>& coarse, int stride, const std::array<int, 3>& dims,
                            const std::array<double, 3>& spacing, const std::vector<std::array<int, 3>>& seeds,
                            double t, double marginMM, Progress& progress) {
  Mask m(coarse.nx, coarse.ny, coarse.nz, coarse.spacing, 0);
  ProgressCounter slices(progress, size_t(std::max(0, m.nz)), "volume of interest");
  for (int z = 0; z < m.nz; ++z) {
    for (size_t i = m.index(0, 0, z), e = i + m.sliceSize(); i < e; ++i) m.data[i] = coarse.data[i] > t;
    slices.done();
  }
  std::vector<std::array<int, 3>> cs;
  for (const auto& s : seeds) cs.push_back({s[0] / stride, s[1] / stride, s[2] / stride});
  // A sample stands for the stride^3 cell that starts at it.
  return fineBox(seedConnectedBox(m, cs, progress), {stride, stride, stride}, dims, spacing, marginMM, stride - 1);
}

namespace {
// The seeds' models, and the grown global model when enabled (on its own
// stride-2 statistics when the VOI map is not strided).
std::vector<SeedGaussian> liverModels(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                                      const LiverSegmentationParameters& p, int threads, LocalStatistics* coarse,
                                      double& growth, AdaptiveModelInfo* regionInfo, Progress& progress) {
  auto models = fitSeedModels(ct, seeds, p.seedModel);
  if (!p.adaptiveModel.enabled) return models;
  const int stride = std::max(2, p.voiStride);
  LocalStatistics st = localStatisticsStrided(ct, p.seedModel.window, stride, threads, progress);
  std::vector<std::array<int, 3>> cs;
  for (const auto& s : seeds) cs.push_back({s[0] / stride, s[1] / stride, s[2] / stride});
  AdaptiveModelInfo info;
  const SeedGaussian global = growGlobalModel(st, cs, models, p.adaptiveModel, p.seedModel.covarianceFloor, &info);
  progress.check();  // the region growing itself has no check
  growth = double(info.regionSamples) / double(std::max<size_t>(1, info.seedRegionSamples));
  if (p.seedModel.meanSpreadFromRegion > 0)
    for (auto& m : models)
      widenMeanVariance(m, std::pow(regionMeanDeviationFloor(m.mean[0], info, p.seedModel.meanSpreadFromRegion,
                                                             p.seedModel.meanSpreadWithinRegion),
                                    2));
  if (regionInfo) *regionInfo = info;
  if (growth >= p.adaptiveModel.minGrowth) models.push_back(global);
  if (coarse && stride == p.voiStride) *coarse = std::move(st);
  return models;
}

Volume<float> probabilityOf(const LocalStatistics& st, const std::vector<SeedGaussian>& models, int threads,
                            Progress& progress) {
  Volume<float> out(st.mean.nx, st.mean.ny, st.mean.nz, st.mean.spacing, 0.f);
  ProgressCounter slices(progress, size_t(std::max(0, out.nz)), "seed probability (strided)");
  parallelFor(0, out.nz, threads, [&](int z) {
    for (size_t i = out.index(0, 0, z), e = i + out.sliceSize(); i < e; ++i)
      out.data[i] = float(maxNormalisedDensity(models, st.mean.data[i], st.stddev.data[i]));
    slices.done();
  });
  return out;
}

// The seed probability on the volume of interest, and the VOI: either from
// the full-resolution map (voiStride 1, the first version) or from a strided
// map, then at full resolution only inside it.
Volume<float> probabilityOnVoi(const Volume<float>& ct, const std::vector<std::array<int, 3>>& seeds,
                               const LiverSegmentationParameters& p, int threads, Box& voi, Volume<float>& ctVoi,
                               StageTimer& timer, std::vector<SeedGaussian>& models, double& growth,
                               AdaptiveModelInfo* regionInfo, Progress& progress) {
  const int window = p.seedModel.window;
  if (p.voiStride <= 1) {
    timer.begin("seed probability", 0.02);
    Progress modelProgress = progress.sub(0.02, 0.05);
    models = liverModels(ct, seeds, p, threads, nullptr, growth, regionInfo, modelProgress);
    Progress sub = progress.sub(0.05, 0.15);
    Volume<float> prob = seedProbability(ct, models, window, threads, nullptr, sub);
    timer.begin("volume of interest", 0.15);
    Progress searchProgress = progress.sub(0.15, 0.2);
    voi = volumeOfInterest(prob, seeds, p.voiThreshold, p.voiMarginMM, searchProgress);
    ctVoi = crop(ct, voi);
    return crop(prob, voi);
  }
  timer.begin("volume of interest", 0.02);
  LocalStatistics st;
  Progress modelProgress = progress.sub(0.02, 0.06);
  models = liverModels(ct, seeds, p, threads, &st, growth, regionInfo, modelProgress);
  Progress coarseProgress = progress.sub(0.06, 0.09);
  const Volume<float> coarse = st.mean.size() ? probabilityOf(st, models, threads, coarseProgress)
                                              : seedProbabilityStrided(ct, models, window, p.voiStride, threads,
                                                                       coarseProgress);
  Progress searchProgress = progress.sub(0.09, 0.1);
  voi = volumeOfInterestStrided(coarse, p.voiStride, {ct.nx, ct.ny, ct.nz}, ct.spacing, seeds, p.voiThreshold,
                                p.voiMarginMM, searchProgress);
  timer.begin("seed probability", 0.1);
  Progress sub = progress.sub(0.1, 0.2);
  ctVoi = crop(ct, voi);
  return seedProbability(ctVoi, models, window, threads, nullptr, sub);
}
} // namespace

LiverSegmentationResult segmentLiver(const Volume<float>& ct, const ImageGeometry& geometry,
                                     const std::vector<Vec3>& seedsLPS, const LiverSegmentationParameters& params,
                                     Progress& progress) {
  // Every stage below sees the window in voxels for this CT's spacing.
  LiverSegmentationParameters p = params;
  p.seedModel.window = windowVoxels(params.seedModel, std::min(ct.spacing[0], ct.spacing[1]));
  p.seedModel.windowMM = 0;
  LiverSegmentationResult r;
  StageTimer timer(r, progress);
  const int threads = resolveThreads(p.threads);
  timer.begin("input checks", 0.0);
  checkIsCT(ct);
  const auto seeds = seedVoxels(ct, geometry, seedsLPS, p);

  Volume<float> ctVoi;
  Volume<float> probVoi =
      probabilityOnVoi(ct, seeds, p, threads, r.voi, ctVoi, timer, r.models, r.modelGrowth, &r.modelRegion, progress);
  const Box& voi = r.voi;
  std::vector<std::array<int, 3>> seedsVoi;
  for (const auto& s : seeds) seedsVoi.push_back({s[0] - voi.lo[0], s[1] - voi.lo[1], s[2] - voi.lo[2]});

  if (p.compensateWindow)
    compensateWindow(probVoi, ctVoi, seedsVoi, p.seedModel.window / 2, p.seedModel.window, p.windowCompensation,
                     threads);

  timer.begin("relaxation labeling", 0.2);
  Progress mrlProgress = progress.sub(0.2, 0.35);
  Volume<float> mrl = relaxationLabeling(p.keepIntermediateMaps ? Volume<float>(probVoi) : std::move(probVoi), p.mrl,
                                         threads, mrlProgress);

  timer.begin("anisotropy", 0.35);
  Volume<float> g;
  Progress anisotropyProgress = progress.sub(0.35, 0.45);
  if (p.graphCut.useAnisotropy) g = localAnisotropy(ctVoi, p.anisotropy, false, threads, anisotropyProgress).g;

  timer.begin("graph cut", 0.45);
  GraphCutInfo info;
  Progress cutProgress = progress.sub(0.45, 0.7);
  Mask cut = liverGraphCut(ctVoi, mrl, p.graphCut.useAnisotropy ? &g : nullptr, seedsVoi, p.graphCut, threads, &info,
                           cutProgress);
  r.noiseSigma = info.noiseSigma;
  r.graphNodes = info.nodes;

  timer.begin("post-processing", 0.75);
  Mask liver = cut;
  Mask liverRegion;
  if (p.separation.enabled) {
    timer.begin("organ separation", 0.7);
    // Vessel holes would make the liver look thin: fill them first.
    if (p.postProcessing.fillHoles) fillHolesVolume(liver, p.postProcessing, threads, &ctVoi);
    liverRegion = seedRegions(liver, seedsVoi, p.separation, threads);
    const bool any = std::find(liverRegion.data.begin(), liverRegion.data.end(), uint8_t(1)) != liverRegion.data.end();
    for (size_t i = 0; i < liver.size(); ++i) {
      if (any && p.separation.removeRegions && liverRegion.data[i] == 2) liver.data[i] = 0;
      liverRegion.data[i] = liverRegion.data[i] == 1;
    }
    timer.begin("post-processing", 0.75);
  }
  Progress postProgress = progress.sub(0.75, 0.8);
  anatomicalPostProcessing(liver, p.postProcessing, threads, &ctVoi, &seedsVoi,
                           liverRegion.size() ? &liverRegion : nullptr, postProgress, geometry.direction[0],
                           geometry.direction[1], geometry.direction[2]);
  // The refinement grows the erased pieces back where they are liver-like; the organ ones stay out.
  const Mask organ = p.refinement.enabled ? erasedOrganPieces(cut, liver, ctVoi, p.postProcessing,
                                                              geometry.direction[0], geometry.direction[1], threads)
                                          : Mask();
  if (p.refinement.enabled) {
    timer.begin("boundary refinement", 0.8);
    Progress refineProgress = progress.sub(0.8, 0.85);
    refineBoundary(ctVoi, liver, p.refinement, threads, nullptr, &cut, refineProgress);
    keepOrganOut(liver, organ);
    if (p.postProcessing.fillHoles) fillHolesVolume(liver, p.postProcessing, threads, &ctVoi);
    if (p.postProcessing.largestComponent) keepLargestComponent(liver);
  }
  if (countNonZero(liver) == 0)
    throw std::invalid_argument("the segmentation is empty: check that the seeds lie inside the liver");
  r.mask = Mask(ct.nx, ct.ny, ct.nz, ct.spacing, 0);
  paste(liver, voi, r.mask);

  if (p.computeSurface) {
    timer.begin("surface", 0.85);
    ImageGeometry sub = geometry;
    sub.origin = geometry.indexToPhysical({double(voi.lo[0]), double(voi.lo[1]), double(voi.lo[2])});
    Progress sp = progress.sub(0.85, 1.0);
    r.surface = surfaceFromMask(imageFromMask(liver), sub, p.surface, sp);
  }
  timer.end();
  if (p.keepIntermediateMaps) {
    r.probability = std::move(probVoi);
    r.mrl = std::move(mrl);
    r.anisotropy = std::move(g);
    r.graphCut = std::move(cut);
  }
  progress.report(1.0, "done");
  return r;
}

LiverSegmentationResult segmentLiver(const VolumeNode& ct, const std::vector<Vec3>& seedsLPS,
                                     const LiverSegmentationParameters& p, Progress& progress) {
  vtkImageData* img = ct.imageData();
  if (!img || !img->GetPointData()->GetScalars()) throw std::invalid_argument("the CT volume has no image data");
  if (img->GetScalarType() == VTK_UNSIGNED_CHAR)
    throw std::invalid_argument("the volume is 8-bit (a labelmap or screenshot?), not a CT in HU");
  return segmentLiver(volumeFromNode(ct), ct.geometry(), seedsLPS, p, progress);
}

LiverSegmentationResult segmentLiver(const VolumeNode& ct, const MarkupsNode& seeds,
                                     const LiverSegmentationParameters& p, Progress& progress) {
  std::vector<Vec3> pts;
  for (const auto& cp : seeds.points())
    if (cp.status == PositionStatus::Defined) pts.push_back(cp.position);
  return segmentLiver(ct, pts, p, progress);
}

vtkSmartPointer<SegmentationNode> liverSegmentationNode(const VolumeNode& ct, const Mask& mask,
                                                        const std::string& segmentName) {
  // The label layer straight from the mask in one pass (setGrid's zero-fill,
  // then setSegmentMask's overlap scan, clear and write, were four more).
  auto layer = vtkSmartPointer<vtkImageData>::New();
  layer->SetDimensions(mask.nx, mask.ny, mask.nz);
  layer->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* label = static_cast<uint8_t*>(layer->GetScalarPointer());
  adviseHugePages(label, mask.size());
  std::transform(mask.data.begin(), mask.data.end(), label, [](uint8_t v) { return uint8_t(v != 0); });
  Segment liver;  // what addSegment gives the first segment of a new node
  liver.id = "Segment_1";
  liver.name = segmentName;
  liver.color = Color{0.86, 0.46, 0.2};
  auto seg = vtkSmartPointer<SegmentationNode>::New();
  seg->setContent({layer}, {liver}, ct.geometry());
  return seg;
}

} // namespace hepatica
