// Cross-individual curve projection on real livers (docs/resection.md,
// "Validation on real livers"): the tsmcn meshes (3D-IRCADb and LiTS
// livers of different patients, falciform ligament and ridge labelled on
// their edges) are prepared for mapping, paired, and each pair's curves
// projected A -> B (directly, and through a reference liver A -> R -> B) and
// compared with B's own curves (symmetric Hausdorff statistics).
//
//   tsmcn_projection_bench --data ../shared/data/tsmcn-liver-meshes --out DIR
//       [--pairs 60] [--seed 1] [--vertices 6000] [--gamma 1] [--sets a,b,...]
//       [--reference-sets a,b,...|none] [--max-livers N] [--worst 5] [--pair A:B ...]
//       [--dump-flash DIR]   (each direct route's FLASH input as a case file for flash_robustness_bench)
//       [--shape-sets a,b,...] [--shape-reference-sets a,b,...]   (the same sets again with the
//        shape-feature refinement after FLASH, routes "direct+shape" / "reference+shape")
//       [--shape-iterations 20] [--shape-step 1] [--shape-smoothing 16] [--shape-field-smoothing 2]
//       [--shape-landmark-weight 0.5] [--shape-channels depth,0.1,0.05,0.025] [--shape-levels 64,16,0]
//       [--learn-from 8] [--learn-points 5] [--learn-choice nearest|random]   (sets "*learned*": points along the ligament and ridge of 8 OTHER livers,
//        never A or B, transferred and fused onto each liver, AnnotationTransfer.h)
//       [--atlas-folds 3] [--atlas-iterations 2] [--atlas-sets a,b,...]   (route "atlas": A -> mean-shape atlas -> B,
//        the atlas built without the folds of A and B, MeanShapeAtlas.h; sets "*atlas-learned*": the atlas's
//        members' curve points fused on the atlas, carried onto each liver)
//       [--refine-sets a,b,...] [--curve-folds 3] [--feature-auc]   (route "direct+curve": the direct projection refined
//        on B by a curve likelihood trained without the folds of A and B, CurveLikelihood.h / CurveFeatureRefinement.h;
//        --feature-auc: per-channel and model ROC AUC of the labelled curves first, auc.csv)
//       [--curve-positive 3] [--curve-training-corridor 30] [--refine-corridor 25] [--refine-epsilon 0.1]
//       [--refine-end-radius 0] [--refine-variants C:E[:EPS[:span]],...]   (more refinements, routes
//        "direct+curve@C:E[:EPS][:flags]"; flags: span (CurveRefinementOptions::keepSpan), boost[D][xR] (boosted
//        trees of depth D, default 1, R rounds, default 200, instead of the logistic model), train=MM (the model's
//        training corridor), shift=MM / pen=X (CurveRefinementOptions::shiftRadius / shiftPenalty), oracle (B's own curve as the likelihood: the bound the corridor and end rule allow,
//        a diagnostic, never a result), notch[=ridge|prop|oracle] / nr=MM (the ligament's lower end anchored before
//        the path, NotchAnchoredCurve.h: at the notch on B's refined ridge within nr mm, default 30, of the projected
//        lower end; ridge: the refined ridge's point nearest that end; prop: B's proposed notch, shape-model 3;
//        oracle: B's own lower end, a diagnostic), rel (the model also has the channels relative to each liver's
//        proposed notch, CurveLikelihood.h withAnchorChannels), fade (the anchor's displacement falls along the
//        curve to none at its upper end), top=oracle|hep1|mix (the upper end anchored too, both ends' displacements
//        blended along the curve, NotchAnchoredCurve.h bothEndsAnchoredCurve: B's own superior end, a diagnostic;
//        B's proposed hepatectomy-11 landmark 1; the midpoint of that and the projected upper end; off: B's proposed
//        notch plus the median notch-to-superior-end offset, per axis over each liver's extent, of the livers outside
//        A's and B's folds; offmix: the midpoint of that and the projected upper end), raw (the ligament
//        anchored but not refined: the anchors and the projection alone); pairs.csv also has shift_mm / after_shift_mm (the whole-curve
//        offset to B's curve and the mean distance left without it), b_in_corridor (B's curve within 25 mm of the
//        projection), lower_end_mm / upper_end_mm (the curve's last / first point to B's: the ligament's inferior / superior end) and, on refined rows,
//        auc (the likelihood's ROC AUC on B's curve against its corridor, the pair left out of the model))
//   tsmcn_projection_bench --plot-from DIR/pairs.csv --out DIR   (redraw the box plots)
//
// The tarballs are unpacked into a temporary folder that is removed at exit.
// Outputs in DIR: pairs.csv (one row per pair, route, set, curve), summary.json,
// livers.csv (preparation of every liver), boxplot.png/.svg.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include "FlashCaseFile.h"
#include "TsmcnData.h"
#include "io/TextFile.h"
#include "landmarks/LandmarkProposal.h"
#include "landmarks/LandmarkTemplate.h"
#include "mapping/TriMesh.h"
#include "plot/BoxStatistics.h"
#include "plot/Figure.h"
#include "plot/FigureFile.h"
#include "resection/LabelledLiverPreparation.h"
#include "resection/projection/AnnotationTransfer.h"
#include "resection/projection/CurveFeatureRefinement.h"
#include "resection/projection/CurveLikelihood.h"
#include "resection/projection/CurveProjection.h"
#include "resection/projection/MeanShapeAtlas.h"
#include "resection/projection/NotchAnchoredCurve.h"
#include "io/ModelIO.h"
#include "scene/ModelNode.h"

namespace fs = std::filesystem;
using namespace hepatica;
using nlohmann::json;

namespace {

using bench::LiverFiles;
using bench::naturalKey;
using bench::TempFolder;
using bench::unpackTsmcnTarballs;

constexpr int kLigament = 2, kRidge = 3; // TSMCN edge labels
const char* kCurveNames[2] = {"ligament", "ridge"};

struct Options {
  std::string data, out;
  int pairs = 60, seed = 1, vertices = 6000, maxLivers = 0, worst = 5;
  double gamma = 1.0; // FLASH at 10 (the CLI's default) failed to unfold most tsmcn pairs (docs/resection.md)
  std::vector<std::string> sets;          // empty: every set
  std::string plotFrom;                   // --plot-from pairs.csv: only redraw the box plots of that run
  std::vector<std::string> only;          // --pair A:B (repeatable): these pairs instead of the seeded choice
  std::vector<std::string> referenceSets = {"proposed-11", "proposed-5", "extremal-6", "extremal-14"};
  std::vector<std::string> shapeSets, shapeReferenceSets; // run again with AlignmentOptions::refineByShape
  FeatureRegistrationOptions shape;
  int learnFrom = 8;   // annotated livers fused per learned landmark list (never A or B of the pair)
  int learnPoints = 5; // learned points per curve
  bool learnNearest = true; // --learn-choice nearest (by shapeDistance) | random
  std::string dumpFlash; // --dump-flash DIR: each direct route's FLASH input, for bench/flash_robustness_bench
  int atlasFolds = 0;      // > 0: livers in folds; the atlas of a pair is built without the folds of A and B
  int atlasIterations = 2; // align-average-remap rounds of each atlas
  std::vector<std::string> atlasSets; // sets also projected through the atlas (route "atlas")
  /// Sets whose direct projection is also refined by the curve likelihood (route "direct+curve"), the model of a
  /// pair trained without the folds of A and B (curveFolds); featureAuc: the separability table first.
  std::vector<std::string> refineSets;
  int curveFolds = 3;
  bool featureAuc = false;
  CurveTrainingOptions curveTraining;
  CurveRefinementOptions refinement;
  /// --refine-variants C:E[:EPS][:flags],...: more refinements of the same projection, route "direct+curve@..."
  /// (corridor mm, end radius mm, epsilon), for tuning in one run.
  struct RefineVariant {
    std::string name;
    CurveRefinementOptions refinement;
    CurveTrainingOptions training; // the model's (boost: boosted trees; train=MM: training corridor)
    bool oracle = false; // B's own curve as the likelihood: what the corridor and end rule allow at best
    /// The ligament's lower end anchored before the path (the ridge's rows are refined without it).
    enum class Anchor { None, RidgeNotch, RidgeNearest, ProposedNotch, Own } anchor = Anchor::None;
    /// The ligament's upper end anchored too ("top=..."): B's own superior end (oracle, a diagnostic), B's
    /// proposed hepatectomy-11 landmark 1 ("hep1"), or the midpoint of that and the projected upper end ("mix").
    /// "off": B's proposed notch plus the median offset from the proposed notch to the labelled superior end over
    /// the livers outside A's and B's folds (per axis, in units of each liver's extent); "offmix": the midpoint of
    /// that and the projected upper end.
    enum class Top { None, Own, Hepatectomy1, Mix, NotchOffset, NotchOffsetMix } top = Top::None;
    bool raw = false; // "raw": the anchored curve as it is, no likelihood path (what the CLI does without a model)
    NotchAnchorOptions notch;
    bool fade = false;          // "fade": the anchor's displacement falls along the curve to none at its upper end
    bool notchRelative = false; // "rel": the model also has channels relative to each liver's proposed notch
  };
  std::vector<RefineVariant> refineVariants;
};

/// "depth,0.1,0.05": the hull-depth channel and concavity radii, in that order.
ShapeFeatureOptions featureChannels(const std::vector<std::string>& names) {
  ShapeFeatureOptions f;
  f.hullDepth = false;
  f.concavityRadii.clear();
  for (const std::string& n : names) {
    if (n == "depth") f.hullDepth = true;
    else f.concavityRadii.push_back(std::stod(n));
  }
  return f;
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

// ---------------------------------------------------------------- the data

/// 3D-IRCADb OBJ in the folder, LiTS OBJ from the tarball; edge labels of all from the tarballs.
std::vector<LiverFiles> listLivers(const fs::path& data, const fs::path& tmp) {
  unpackTsmcnTarballs(data, tmp);
  std::vector<LiverFiles> out;
  auto add = [&](const fs::path& obj) {
    const std::string name = obj.stem().string();
    LiverFiles f{name, obj.string(), (tmp / "edges" / (name + ".edges")).string(), (tmp / "seg" / (name + ".eseg")).string()};
    if (fs::exists(f.edges) && fs::exists(f.eseg)) out.push_back(f);
    else std::fprintf(stderr, "%s: no edge labels in the tarballs; left out\n", name.c_str());
  };
  std::vector<fs::path> objs;
  for (const fs::path dir : {data / "3dircadb_obj", tmp / "all_obj"})
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".obj") objs.push_back(e.path());
  // Natural order (LiTS-2 before LiTS-10) so that the seeded pair choice is reproducible and readable.
  auto key = [](const fs::path& p) { return naturalKey(p.stem().string()); };
  std::sort(objs.begin(), objs.end(), [&](auto& a, auto& b) { return key(a) < key(b); });
  for (const auto& p : objs) add(p);
  return out;
}

// ---------------------------------------------------------------- one liver

struct Liver {
  std::string name;
  vtkSmartPointer<vtkPolyData> surface; // prepared, LPS
  TriMesh mesh;
  MappedLiver mapped;                   // its conformal map, computed once
  SurfaceCurve curves[2];               // ligament, ridge on the prepared surface
  double snapMax[2] = {0, 0};
  std::vector<int> proposed;            // shape-model-11, in template order
  int superior = -1;                    // hepatectomy-11 landmark 1 proposed: the ligament's superior end
  std::vector<int> extremal;            // extreme vertices: 6 axis directions, then 8 diagonals
  std::vector<int> onCurve[2];          // 5 points along each curve (ends, quartiles)
  /// Where the ligament meets the ridge (the umbilical notch), derived from
  /// one curve for projecting the other: [0] from the ridge alone (its most
  /// concave point), [1] from the ligament alone (its inferior end).
  int junction[2] = {-1, -1};
  double notchToLigament = 0; // mm, for the record only: how near [0] comes to the ligament
  double prepareSeconds = 0;
  /// Learned landmarks: the other curves' points of the livers in learnedFrom
  /// (names) carried onto this liver, one transfer per name (learnFrom + 2, so
  /// that a pair can leave out both of its livers and keep learnFrom).
  std::vector<std::string> learnedFrom;
  AnnotationTransfer learned;
  std::shared_ptr<const ShapeFeatures> curveFeatures; // CurveLikelihood's channels, for --refine-sets / --feature-auc
};

struct PreparationRecord {
  std::string name, status, reason;
  size_t inputVertices = 0, vertices = 0;
  int remeshRetries = 0; // other vertex counts tried because the conformal map folded
  double ligamentLength = 0, ridgeLength = 0, ligamentSnap = 0, ridgeSnap = 0, notchToLigament = 0, seconds = 0;
};

int closestVertex(const TriMesh& m, const Vec3& p) {
  const Eigen::RowVector3d q(p[0], p[1], p[2]);
  Eigen::Index best = 0;
  (m.V.rowwise() - q).rowwise().squaredNorm().minCoeff(&best);
  return int(best);
}

/// Points at arc-length fractions 0, 1/4, 1/2, 3/4, 1 of the curve, as surface vertices.
std::vector<int> alongCurve(const TriMesh& m, const SurfaceCurve& c) {
  std::vector<double> s{0};
  for (size_t i = 1; i < c.points.size(); ++i) s.push_back(s.back() + dist(c.points[i - 1], c.points[i]));
  std::vector<int> out;
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const size_t i = size_t(std::lower_bound(s.begin(), s.end(), f * s.back()) - s.begin());
    out.push_back(closestVertex(m, c.points[std::min(i, c.points.size() - 1)]));
  }
  return out;
}

/// The vertex farthest along each direction (LPS): the 6 axis directions
/// -L, +L, -P, +P, -S, +S, then, with `diagonals`, the 8 (±L, ±P, ±S) corners.
std::vector<int> extremalVertices(const TriMesh& m, bool diagonals) {
  std::vector<Eigen::Vector3d> dirs;
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) dirs.push_back(sign * Eigen::Vector3d::Unit(axis));
  if (diagonals)
    for (double x : {-1.0, 1.0})
      for (double y : {-1.0, 1.0})
        for (double z : {-1.0, 1.0}) dirs.push_back(Eigen::Vector3d(x, y, z).normalized());
  std::vector<int> out;
  for (const Eigen::Vector3d& d : dirs) {
    Eigen::Index best = 0;
    (m.V * d).maxCoeff(&best);
    out.push_back(int(best));
  }
  return out;
}

/// The labelled edges give a curve without a direction; points along it
/// correspond across livers only when it runs the same way on each: the
/// ligament from its superior end, the ridge from the patient's right (-L) end.
SurfaceCurve orientCurve(SurfaceCurve c, int curve) {
  const int axis = curve == 0 ? 2 : 0;
  const bool startHigh = curve == 0;
  if ((c.points.front()[axis] < c.points.back()[axis]) == startHigh) std::reverse(c.points.begin(), c.points.end());
  return c;
}

std::optional<Liver> prepareLiver(const LiverFiles& f, const Options& o, PreparationRecord& rec) {
  const auto start = std::chrono::steady_clock::now();
  rec.name = f.name;
  LabelledLiverOptions options;
  options.vertices = o.vertices;
  LabelledLiver prepared;
  try {
    prepared = prepareLabelledLiver(f.obj, f.edges, f.eseg, {{kLigament, "ligament"}, {kRidge, "ridge"}}, options);
  } catch (const LiverPreparationRefused& e) {
    using Stage = LiverPreparationRefused::Stage;
    rec.status = e.stage == Stage::Curves ? "no-curve" : e.stage == Stage::Repair ? "refused" : "map-folds";
    rec.reason = e.what(), rec.seconds = seconds(start);
    return std::nullopt;
  }
  Liver l;
  l.name = f.name;
  l.surface = prepared.surface;
  l.mapped = prepared.mapped;
  l.mesh = prepared.mapped.mesh;
  rec.inputVertices = prepared.inputVertices, rec.vertices = size_t(l.mesh.V.rows());
  rec.remeshRetries = prepared.attempts - 1;
  rec.ligamentLength = prepared.rawLengths[0], rec.ridgeLength = prepared.rawLengths[1];
  for (int c = 0; c < 2; ++c) {
    l.curves[c] = orientCurve(prepared.curves[size_t(c)].curve, c);
    l.snapMax[c] = prepared.curves[size_t(c)].maxDisplacement;
    l.onCurve[c] = alongCurve(l.mesh, l.curves[c]);
  }
  rec.ligamentSnap = l.snapMax[0], rec.ridgeSnap = l.snapMax[1];
  const Eigen::VectorXd concavity = surfaceConcavity(l.surface, 0.05 * (l.mesh.V.colwise().maxCoeff() - l.mesh.V.colwise().minCoeff()).norm());
  double best = -1e300;
  for (const Vec3& p : l.curves[1].points) {
    const int v = closestVertex(l.mesh, p);
    if (concavity[v] > best) best = concavity[v], l.junction[0] = v;
  }
  l.junction[1] = closestVertex(l.mesh, l.curves[0].points.back());
  l.notchToLigament = 1e300;
  const Vec3 notch{l.mesh.V(l.junction[0], 0), l.mesh.V(l.junction[0], 1), l.mesh.V(l.junction[0], 2)};
  for (const Vec3& p : l.curves[0].points) l.notchToLigament = std::min(l.notchToLigament, dist(p, notch));
  rec.notchToLigament = l.notchToLigament;
  for (const LandmarkProposal& p : proposeLandmarks(l.surface, *builtInLandmarkTemplate("shape-model-11")))
    l.proposed.push_back(p.vertex);
  l.superior = proposeLandmarks(l.surface, *builtInLandmarkTemplate("hepatectomy-11")).at(0).vertex;
  l.extremal = extremalVertices(l.mesh, true);
  l.prepareSeconds = rec.seconds = seconds(start);
  rec.status = "ok";
  return l;
}

// ---------------------------------------------------------------- landmark sets

/// A landmark set: vertex ids on a liver, in corresponding order, for
/// projecting curve `curve` (0 ligament, 1 ridge). None uses the projected
/// curve's own labels.
struct LandmarkSet {
  std::string name, description;
  std::function<std::vector<int>(const Liver&, int curve)> pick;
  /// Followed by the learned landmarks (leave-out of the pair's livers): 1 those of both curves, 2 the ligament's
  /// only, 3 those learned on the pair's mean-shape atlas (both curves).
  int learned = 0;
};

std::vector<int> pickLabels(const std::vector<int>& proposed, std::initializer_list<int> labels) {
  std::vector<int> out;
  for (int l : labels) out.push_back(proposed[size_t(l - 1)]);
  return out;
}

std::vector<LandmarkSet> allSets() {
  auto concat = [](std::vector<int> a, const std::vector<int>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  return {
      {"proposed-11", "the 11 shape-model-11 landmarks proposed automatically from the surface (LandmarkProposal)",
       [](const Liver& l, int) { return l.proposed; }},
      {"proposed-5", "shape-model-11 proposals 1, 2, 3, 4, 10",
       [](const Liver& l, int) { return pickLabels(l.proposed, {1, 2, 3, 4, 10}); }},
      {"extremal-6", "the extreme vertices along -L, +L, -P, +P, -S, +S",
       [](const Liver& l, int) { return std::vector<int>(l.extremal.begin(), l.extremal.begin() + 6); }},
      {"extremal-14", "extremal-6 and the extreme vertices along the 8 diagonals (+-L, +-P, +-S)",
       [](const Liver& l, int) { return l.extremal; }},
      {"other-5", "5 points along the OTHER curve (ends, quartiles by arc length): ridge for the ligament and vice versa",
       [](const Liver& l, int c) { return l.onCurve[1 - c]; }},
      {"extremal+other-11", "extremal-6 and other-5",
       [concat](const Liver& l, int c) {
         return concat(std::vector<int>(l.extremal.begin(), l.extremal.begin() + 6), l.onCurve[1 - c]);
       }},
      {"extremal+junction-7",
       "extremal-6 and the ligament-ridge junction taken from the OTHER curve: for the ligament the ridge's most concave "
       "point (the umbilical notch), for the ridge the ligament's inferior end",
       [concat](const Liver& l, int c) {
         return concat(std::vector<int>(l.extremal.begin(), l.extremal.begin() + 6), {l.junction[c]});
       }},
      {"proposed+junction-12", "proposed-11 and the junction as in extremal+junction-7",
       [concat](const Liver& l, int c) { return concat(l.proposed, {l.junction[c]}); }},
      {"proposed+extremal-17", "proposed-11 and extremal-6",
       [concat](const Liver& l, int) {
         return concat(l.proposed, std::vector<int>(l.extremal.begin(), l.extremal.begin() + 6));
       }},
      {"learned-10",
       "5 ligament and 5 ridge points (ends, quartiles) learned from other livers: their curve points transferred onto "
       "this liver through proposed+extremal-17 and fused (geometric median), never from A or B",
       [](const Liver&, int) { return std::vector<int>{}; }, 1},
      {"extremal+learned-16", "extremal-6 and learned-10",
       [](const Liver& l, int) { return std::vector<int>(l.extremal.begin(), l.extremal.begin() + 6); }, 1},
      {"proposed+extremal+learned-27", "proposed+extremal-17 and learned-10",
       [concat](const Liver& l, int) {
         return concat(l.proposed, std::vector<int>(l.extremal.begin(), l.extremal.begin() + 6));
       },
       1},
      {"proposed+extremal+learned-ligament", "proposed+extremal-17 and the learned ligament points only",
       [concat](const Liver& l, int) {
         return concat(l.proposed, std::vector<int>(l.extremal.begin(), l.extremal.begin() + 6));
       },
       2},
      {"atlas-learned-10",
       "5 ligament and 5 ridge points learned on the mean-shape atlas (its member livers' curve points carried onto it "
       "and fused), carried onto each liver through its proposed+extremal-17 alignment to the atlas; the atlas "
       "excludes the folds of A and B",
       [](const Liver&, int) { return std::vector<int>{}; }, 3},
      {"proposed+extremal+atlas-learned-27", "proposed+extremal-17 and atlas-learned-10",
       [concat](const Liver& l, int) {
         return concat(l.proposed, std::vector<int>(l.extremal.begin(), l.extremal.begin() + 6));
       },
       3},
  };
}

void distinctLandmarks(std::vector<std::vector<int>*> lists) { dropRepeatedLandmarks(std::move(lists)); }

// ---------------------------------------------------------------- the reference liver

/// The medoid by centred surface distance (`pairwise`: every pair's, for choosing the nearest annotated livers).
size_t medoid(const std::vector<Liver>& livers, std::vector<double>& meanDistance, Eigen::MatrixXd& pairwise) {
  std::vector<const TriMesh*> meshes;
  for (const Liver& l : livers) meshes.push_back(&l.mesh);
  return shapeMedoid(meshes, &pairwise, &meanDistance);
}

// ---------------------------------------------------------------- projections

struct Row {
  std::string a, b, route, set, curve;
  CurveDistance d;
  int landmarks = 0;
  double mismatch = 0, lengthA = 0, lengthB = 0, lengthProjected = 0, endGap = 0, seconds = 0;
  /// Where the error is: the mean offset from this curve to B's at equal arc-length fractions (a whole-curve shift),
  /// the mean distance left after moving the curve by it, and the share of B's curve within 25 mm of the curve
  /// before refinement (the corridor the refinement may use).
  double shift = 0, afterShift = 0, bInCorridor = 0;
  double auc = std::nan(""); // refined rows: ROC AUC of the likelihood used, B's curve (3 mm) against its corridor
  double lowerEnd = 0; // mm from the curve's last point to B's (the ligament's inferior end; the ridge's left end)
  double upperEnd = 0; // mm from the curve's first point to B's (the ligament's superior end; the ridge's right end)
  std::string error;
  double shapeDisplacementDeg = 0; // mean sphere displacement of the shape refinement, summed over legs
  double shapeResidualBefore = 0, shapeResidualAfter = 0; // RMS feature difference of the last stage, first leg
};

double polylineLength(const std::vector<Vec3>& p) {
  double l = 0;
  for (size_t i = 1; i < p.size(); ++i) l += dist(p[i - 1], p[i]);
  return l;
}

/// Mean of the distances between corresponding ends (both orders tried: the
/// curves carry no direction of their own).
double endGap(const std::vector<Vec3>& p, const std::vector<Vec3>& q) {
  const double same = dist(p.front(), q.front()) + dist(p.back(), q.back());
  const double swapped = dist(p.front(), q.back()) + dist(p.back(), q.front());
  return 0.5 * std::min(same, swapped);
}

/// Point at arc-length fraction f of a polyline.
Vec3 atFraction(const std::vector<Vec3>& p, const std::vector<double>& s, double f) {
  const double t = f * s.back();
  const size_t i = size_t(std::upper_bound(s.begin(), s.end(), t) - s.begin());
  if (i == 0) return p.front();
  if (i >= p.size()) return p.back();
  const double u = s[i] > s[i - 1] ? (t - s[i - 1]) / (s[i] - s[i - 1]) : 0.0;
  return {p[i - 1][0] + u * (p[i][0] - p[i - 1][0]), p[i - 1][1] + u * (p[i][1] - p[i - 1][1]),
          p[i - 1][2] + u * (p[i][2] - p[i - 1][2])};
}

std::vector<double> arcLengths(const std::vector<Vec3>& p) {
  std::vector<double> s{0};
  for (size_t i = 1; i < p.size(); ++i) s.push_back(s.back() + dist(p[i - 1], p[i]));
  return s;
}

/// The whole-curve part of the error: the mean of (B's point - the curve's point) at 101 equal arc-length fractions,
/// the curve run the way whose ends lie nearer B's; and the mean distance once the curve is moved by it.
void shiftOf(const std::vector<Vec3>& curve, const std::vector<Vec3>& own, Row& r) {
  if (curve.size() < 2 || own.size() < 2) return;
  std::vector<Vec3> c = curve;
  if (dist(c.front(), own.back()) + dist(c.back(), own.front()) < dist(c.front(), own.front()) + dist(c.back(), own.back()))
    std::reverse(c.begin(), c.end());
  const std::vector<double> sc = arcLengths(c), so = arcLengths(own);
  if (!(sc.back() > 0) || !(so.back() > 0)) return;
  Vec3 mean{0, 0, 0};
  for (int k = 0; k <= 100; ++k) {
    const Vec3 p = atFraction(c, sc, k / 100.0), q = atFraction(own, so, k / 100.0);
    for (int a = 0; a < 3; ++a) mean[size_t(a)] += (q[size_t(a)] - p[size_t(a)]) / 101.0;
  }
  r.shift = std::hypot(mean[0], mean[1], mean[2]);
  for (Vec3& p : c)
    for (int a = 0; a < 3; ++a) p[size_t(a)] += mean[size_t(a)];
  r.afterShift = curveDistance(c, own).mean;
}

double shareWithin(const std::vector<Vec3>& points, const std::vector<Vec3>& curve, double radius) {
  int in = 0;
  for (const Vec3& p : points) in += pointToPolyline(p, curve) <= radius;
  return points.empty() ? 0.0 : double(in) / double(points.size());
}

Row compare(const Liver& a, const Liver& b, const std::string& route, const std::string& set, int curve,
            const std::vector<Vec3>& projected, int landmarks, double mismatch, double secs,
            const std::vector<Vec3>* before = nullptr) {
  Row r{a.name, b.name, route, set, kCurveNames[curve]};
  r.d = curveDistance(projected, b.curves[curve].points);
  r.landmarks = landmarks, r.mismatch = mismatch, r.seconds = secs;
  r.lengthA = a.curves[curve].length(), r.lengthB = b.curves[curve].length();
  r.lengthProjected = polylineLength(projected);
  r.endGap = endGap(projected, b.curves[curve].points);
  shiftOf(projected, b.curves[curve].points, r);
  r.bInCorridor = shareWithin(b.curves[curve].points, before ? *before : projected, 25.0);
  if (!projected.empty()) r.lowerEnd = dist(projected.back(), b.curves[curve].points.back());
  if (!projected.empty()) r.upperEnd = dist(projected.front(), b.curves[curve].points.front());
  return r;
}

/// The alignment of a liver to an annotated one: proposed+extremal-17 (the best set of the rule-based ones).
std::vector<int> trainingLandmarks(const Liver& l) {
  std::vector<int> out = l.proposed;
  out.insert(out.end(), l.extremal.begin(), l.extremal.begin() + 6);
  return out;
}

/// The annotated points of a liver: n along its ligament (ends included, equal
/// arc length apart), then n along its ridge.
std::vector<Vec3> annotatedPoints(const Liver& l, int n) {
  std::vector<Vec3> out;
  for (int c = 0; c < 2; ++c) {
    const std::vector<Vec3>& p = l.curves[c].points;
    std::vector<double> s{0};
    for (size_t i = 1; i < p.size(); ++i) s.push_back(s.back() + dist(p[i - 1], p[i]));
    for (int k = 0; k < n; ++k) {
      const size_t i = size_t(std::lower_bound(s.begin(), s.end(), s.back() * k / (n - 1)) - s.begin());
      out.push_back(p[std::min(i, p.size() - 1)]);
    }
  }
  return out;
}

/// Transfers of the annotated points of `from` livers onto `l` (one FLASH alignment each).
void learnLandmarks(Liver& l, const std::vector<const Liver*>& from, const Options& o) {
  AlignmentOptions align;
  align.gamma = o.gamma;
  for (const Liver* t : from) {
    std::vector<int> lx = trainingLandmarks(l), lt = trainingLandmarks(*t);
    distinctLandmarks({&lx, &lt});
    const AnnotationTransfer one =
        transferAnnotations(l.mapped, lx, {{&t->mapped, lt, annotatedPoints(*t, o.learnPoints), t->name}}, align);
    l.learnedFrom.push_back(t->name);
    l.learned.perAtlas.push_back(one.perAtlas.front());
    l.learned.failures.insert(l.learned.failures.end(), one.failures.begin(), one.failures.end());
  }
}

/// The first learnFrom transfers onto l whose liver is not excluded, fused.
std::vector<FusedPoint> learnedPoints(const Liver& l, const std::vector<std::string>& exclude, const Options& o) {
  std::vector<size_t> use;
  for (size_t i = 0; i < l.learnedFrom.size() && int(use.size()) < o.learnFrom; ++i)
    if (std::find(exclude.begin(), exclude.end(), l.learnedFrom[i]) == exclude.end()) use.push_back(i);
  if (use.empty()) throw std::runtime_error(l.name + ": no learned landmarks (not in --learn-from's livers)");
  return fuseTransfers(l.mesh, l.learned, use);
}

/// kind 1: the learned points of both curves; 2: the ligament's only.
std::vector<int> learnedVertices(const Liver& l, const std::vector<std::string>& exclude, int kind, const Options& o) {
  std::vector<int> out;
  for (const FusedPoint& f : learnedPoints(l, exclude, o)) out.push_back(f.vertex);
  if (kind == 2) out.resize(size_t(o.learnPoints));
  return out;
}

// ---------------------------------------------------------------- the mean-shape atlas

/// Folds of the livers other than the reference (seeded shuffle, round robin; the reference in none: -1).
std::vector<int> seededFolds(size_t livers, size_t ref, int folds, int seed) {
  std::vector<int> foldOf(livers, -1);
  std::vector<size_t> order;
  for (size_t i = 0; i < livers; ++i)
    if (i != ref) order.push_back(i);
  std::mt19937 rng(unsigned(seed) + 104729u);
  std::shuffle(order.begin(), order.end(), rng);
  for (size_t k = 0; k < order.size(); ++k) foldOf[order[k]] = int(k % size_t(folds));
  return foldOf;
}


/// One atlas: built from every prepared liver outside the held-out folds (the
/// reference, in no fold, is its template), so a pair whose livers lie in
/// those folds has no information of its own in it.
struct FoldAtlas {
  std::string name;
  std::set<int> heldOut;
  MeanShapeAtlas built;
  Liver liver;                     // the atlas as a liver, for the landmark sets
  std::vector<FusedPoint> learned; // the members' annotated points, fused on the atlas
  double seconds = 0;
};

/// The folds, the atlases and every liver's alignment to them (computed once, reused by every pair).
struct AtlasContext {
  std::vector<int> foldOf; // per liver; -1: the reference (in no fold)
  std::vector<std::unique_ptr<FoldAtlas>> atlases;
  std::map<std::string, std::shared_ptr<const ProjectionRoute>> legs; // null: the alignment failed
  std::map<std::string, std::string> legErrors;
  std::map<std::string, std::vector<int>> learnedOn; // "liver|atlas": the atlas-learned landmarks on the liver
  std::vector<double> learnedCurveMean[2];           // atlas-learned points as a polyline vs the liver's own curve
  double legSeconds = 0;
};

std::string key(const std::vector<int>& v) {
  std::string k;
  for (int x : v) k += std::to_string(x) + ' ';
  return k;
}

/// The liver aligned to the atlas at the given lists (cached by liver, atlas and lists).
std::shared_ptr<const ProjectionRoute> atlasLeg(AtlasContext& ctx, const Liver& l, const FoldAtlas& f,
                                                const std::vector<int>& onLiver, const std::vector<int>& onAtlas,
                                                const Options& o, std::string& error) {
  const std::string k = l.name + '|' + f.name + '|' + key(onLiver) + '|' + key(onAtlas);
  if (auto it = ctx.legs.find(k); it != ctx.legs.end()) {
    error = ctx.legErrors[k];
    return it->second;
  }
  AlignmentOptions align;
  align.gamma = o.gamma;
  const auto start = std::chrono::steady_clock::now();
  std::shared_ptr<const ProjectionRoute> leg;
  try {
    leg = std::make_shared<const ProjectionRoute>(directRoute(l.mapped, onLiver, f.liver.mapped, onAtlas, align));
  } catch (const std::exception& e) {
    ctx.legErrors[k] = error = l.name + " to " + f.name + ": " + e.what();
  }
  ctx.legSeconds += seconds(start);
  return ctx.legs[k] = leg;
}

const FoldAtlas& atlasFor(const AtlasContext& ctx, const Liver& a, const Liver& b, const std::vector<Liver>& livers) {
  const std::set<int> held{ctx.foldOf[size_t(&a - livers.data())], ctx.foldOf[size_t(&b - livers.data())]};
  for (const auto& f : ctx.atlases)
    if (f->heldOut == held) return *f;
  throw std::runtime_error("no atlas without the folds of " + a.name + " and " + b.name);
}

/// The atlas's learned points carried onto `l` through its proposed+extremal-17 alignment to the atlas.
const std::vector<int>& atlasLearnedVertices(AtlasContext& ctx, const Liver& l, const FoldAtlas& f, const Options& o) {
  const std::string k = l.name + '|' + f.name;
  if (auto it = ctx.learnedOn.find(k); it != ctx.learnedOn.end()) {
    if (it->second.empty()) throw std::runtime_error(k + ": its alignment to the atlas failed");
    return it->second;
  }
  std::vector<int> lx = trainingLandmarks(l), lf = trainingLandmarks(f.liver);
  distinctLandmarks({&lx, &lf});
  std::string error;
  const auto leg = atlasLeg(ctx, l, f, lx, lf, o, error);
  std::vector<int>& out = ctx.learnedOn[k];
  if (!leg) throw std::runtime_error(error);
  Matrix3Xr pts(Eigen::Index(f.learned.size()), 3);
  for (size_t i = 0; i < f.learned.size(); ++i)
    pts.row(Eigen::Index(i)) << f.learned[i].position[0], f.learned[i].position[1], f.learned[i].position[2];
  const Matrix3Xr moved = projectTargetPoints(*leg, pts);
  std::vector<Vec3> curve[2];
  for (Eigen::Index i = 0; i < moved.rows(); ++i) {
    const Vec3 p{moved(i, 0), moved(i, 1), moved(i, 2)};
    out.push_back(closestVertex(l.mesh, p));
    curve[size_t(i) / size_t(o.learnPoints)].push_back(p);
  }
  for (int c = 0; c < 2; ++c) ctx.learnedCurveMean[c].push_back(curveDistance(curve[c], l.curves[c].points).mean);
  return out;
}

/// The atlas as a liver: its landmarks for proposed+extremal-17 are the template's vertex ids on the mean (the
/// group-wise mean of the members' landmarks); the diagonal extremes are the mean surface's own.
Liver atlasLiver(const FoldAtlas& f) {
  Liver l;
  l.name = f.name;
  l.mapped = f.built.atlas;
  l.mesh = l.mapped.mesh;
  l.surface = toPolyData(l.mesh);
  l.proposed.assign(f.built.landmarks.begin(), f.built.landmarks.begin() + 11);
  l.extremal = extremalVertices(l.mesh, true);
  std::copy(f.built.landmarks.begin() + 11, f.built.landmarks.begin() + 17, l.extremal.begin());
  return l;
}

/// Folds of the non-reference livers (seeded), and one atlas per set of held-out folds that a pair needs.
AtlasContext buildAtlases(const std::vector<Liver>& livers, size_t ref, const std::vector<std::pair<size_t, size_t>>& pairs,
                          const Options& o) {
  AtlasContext ctx;
  ctx.foldOf = seededFolds(livers.size(), ref, o.atlasFolds, o.seed);
  std::ostringstream csv;
  csv << "atlas,member,used,mean_distance_mm,rms_distance_mm,scale,reason\n";
  for (const auto& [i, j] : pairs) {
    const std::set<int> held{ctx.foldOf[i], ctx.foldOf[j]};
    bool have = false;
    for (const auto& f : ctx.atlases) have = have || f->heldOut == held;
    if (have) continue;
    auto f = std::make_unique<FoldAtlas>();
    f->heldOut = held;
    f->name = "atlas-without";
    for (int h : held) f->name += "-f" + std::to_string(h);
    std::vector<AtlasInput> in;
    std::vector<size_t> member;
    size_t tmpl = 0;
    for (size_t k = 0; k < livers.size(); ++k) {
      if (held.count(ctx.foldOf[k])) continue;
      if (k == ref) tmpl = in.size();
      in.push_back({&livers[k].mapped, trainingLandmarks(livers[k]), livers[k].name});
      member.push_back(k);
    }
    AtlasOptions options;
    options.iterations = o.atlasIterations;
    options.alignment.gamma = o.gamma;
    const auto start = std::chrono::steady_clock::now();
    f->built = buildMeanShapeAtlas(in, tmpl, options);
    std::vector<std::vector<Vec3>> annotated;
    for (size_t k : member) annotated.push_back(annotatedPoints(livers[k], o.learnPoints));
    f->learned = fuseTransfers(f->built.atlas.mesh, annotationsOntoAtlas(f->built, annotated));
    f->liver = atlasLiver(*f);
    f->seconds = seconds(start);
    std::vector<double> d;
    for (const AtlasMember& m : f->built.members) {
      csv << f->name << ',' << m.name << ',' << m.used << ',' << m.meanDistance << ',' << m.rmsDistance << ',' << m.scale
          << ',' << m.reason << '\n';
      if (m.used) d.push_back(m.meanDistance);
    }
    const auto b = plot::boxStatistics(d);
    std::string change;
    for (double c : f->built.meanChange) change += " " + std::to_string(c).substr(0, 5);
    std::printf("%s: %d of %zu livers (template %s), %d rounds (mean change%s mm), members to the atlas after Procrustes "
                "median %.2f [%.2f-%.2f] mm, %.0f s\n",
                f->name.c_str(), f->built.usedCount(), in.size(), livers[ref].name.c_str(), f->built.iterations,
                change.c_str(), b.median, b.q1, b.q3, f->seconds);
    for (const std::string& w : f->built.warnings) std::printf("  warning: %s\n", w.c_str());
    std::fflush(stdout);
    auto model = vtkSmartPointer<ModelNode>::Take(ModelNode::New());
    model->setPolyData(f->liver.surface);
    io::writeModel(*model, o.out + "/" + f->name + ".vtk");
    ctx.atlases.push_back(std::move(f));
  }
  io::writeTextFile(o.out + "/atlas.csv", csv.str());
  return ctx;
}

/// A's curves onto B through the pair's atlas: A and B each aligned to the atlas, A's points pulled back onto the
/// atlas and carried onto B (throughAtlas).
void projectPairThroughAtlas(const Liver& a, const Liver& b, const std::vector<Liver>& livers, AtlasContext& ctx,
                             const LandmarkSet& set, const Options& o, std::vector<Row>& rows) {
  const FoldAtlas& f = atlasFor(ctx, a, b, livers);
  for (int c = 0; c < 2; ++c) {
    try {
      std::vector<int> la = set.pick(a, c), lb = set.pick(b, c), lf = set.pick(f.liver, c);
      if (set.learned == 3) {
        const std::vector<int>& xa = atlasLearnedVertices(ctx, a, f, o);
        const std::vector<int>& xb = atlasLearnedVertices(ctx, b, f, o);
        la.insert(la.end(), xa.begin(), xa.end()), lb.insert(lb.end(), xb.begin(), xb.end());
        for (const FusedPoint& p : f.learned) lf.push_back(p.vertex);
      } else if (set.learned) {
        throw std::runtime_error("the per-liver learned sets do not go through the atlas");
      }
      distinctLandmarks({&la, &lb, &lf});
      const double before = ctx.legSeconds;
      std::string error;
      const auto legA = atlasLeg(ctx, a, f, la, lf, o, error);
      if (!legA) throw std::runtime_error(error);
      const auto legB = atlasLeg(ctx, b, f, lb, lf, o, error);
      if (!legB) throw std::runtime_error(error);
      const std::vector<Vec3>& own = a.curves[c].points;
      Matrix3Xr pts(Eigen::Index(own.size()), 3);
      for (size_t i = 0; i < own.size(); ++i) pts.row(Eigen::Index(i)) << own[i][0], own[i][1], own[i][2];
      const Matrix3Xr moved = throughAtlas(*legA, *legB, pts);
      std::vector<Vec3> curve(size_t(moved.rows()));
      for (Eigen::Index i = 0; i < moved.rows(); ++i) curve[size_t(i)] = {moved(i, 0), moved(i, 1), moved(i, 2)};
      rows.push_back(compare(a, b, "atlas", set.name, c, curve, int(la.size()),
                             legA->landmarkMismatchAfter() + legB->landmarkMismatchAfter(), ctx.legSeconds - before));
    } catch (const std::exception& e) {
      Row r{a.name, b.name, "atlas", set.name, kCurveNames[c]};
      r.error = e.what();
      r.d.max = r.d.min = r.d.mean = r.d.rms = std::nan("");
      rows.push_back(r);
    }
  }
}

// ---------------------------------------------------------------- the curve-likelihood refinement

/// Folds for the curve models (as the atlas's: seeded, round robin, the reference in none) and one model per
/// curve and set of held-out folds, trained on every liver outside them: A's and B's labels never reach the
/// model that refines A's curve on B.
struct CurveModels {
  std::vector<int> foldOf;
  std::map<std::string, CurveLikelihoodModel> models; // "curve|folds"
  std::vector<AnnotatedCurve> annotated[2];
  /// The same livers with the channels relative to their proposed notch (variant flag "rel"), made on first use.
  std::vector<AnnotatedCurve> anchoredAnnotated[2];
};

/// A liver's curve channels plus those relative to its proposed umbilical notch (shape-model 3): no annotation used.
std::shared_ptr<const ShapeFeatures> notchRelativeFeatures(const Liver& l) {
  return std::make_shared<const ShapeFeatures>(
      withAnchorChannels(*l.curveFeatures, l.mesh, vertexPosition(l.mesh, l.proposed.at(2))));
}

CurveModels prepareCurveModels(std::vector<Liver>& livers, size_t ref, const Options& o) {
  CurveModels ctx;
  ctx.foldOf = seededFolds(livers.size(), ref, o.curveFolds, o.seed);
  const auto start = std::chrono::steady_clock::now();
  for (Liver& l : livers) {
    l.curveFeatures = std::make_shared<const ShapeFeatures>(curveFeatures(l.mesh));
    for (int c = 0; c < 2; ++c) ctx.annotated[c].push_back({l.name, &l.mesh, l.curveFeatures, l.curves[c].points});
  }
  std::printf("curve features of %zu livers in %.0f s\n", livers.size(), seconds(start));
  return ctx;
}

/// The names of the livers in the given folds (the leave-out of a model).
std::vector<std::string> inFolds(const CurveModels& ctx, const std::vector<Liver>& livers, const std::set<int>& folds) {
  std::vector<std::string> out;
  for (size_t i = 0; i < livers.size(); ++i)
    if (folds.count(ctx.foldOf[i])) out.push_back(livers[i].name);
  return out;
}

const CurveLikelihoodModel& curveModel(CurveModels& ctx, const std::vector<Liver>& livers, const std::set<int>& held,
                                       int curve, const CurveTrainingOptions& training, bool notchRelative = false) {
  std::string k = std::string(kCurveNames[curve]) + '|';
  for (int h : held) k += std::to_string(h) + ' ';
  k += '|' + std::to_string(training.boostedRounds) + ' ' + std::to_string(training.treeDepth) + ' ' +
       std::to_string(training.corridorRadius) + ' ' + std::to_string(training.positiveRadius) + ' ' +
       std::to_string(training.learningRate) + (notchRelative ? " rel" : "");
  auto it = ctx.models.find(k);
  if (it == ctx.models.end()) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<AnnotatedCurve>& annotated = notchRelative ? ctx.anchoredAnnotated[curve] : ctx.annotated[curve];
    if (annotated.empty())
      for (const Liver& l : livers) annotated.push_back({l.name, &l.mesh, notchRelativeFeatures(l), l.curves[curve].points});
    it = ctx.models.emplace(k, trainCurveLikelihood(kCurveNames[curve], annotated, inFolds(ctx, livers, held),
                                                    training)).first;
    std::printf("model %s (%s) trained in %.1f s\n", k.c_str(), training.boostedRounds ? "boosted" : "logistic",
                seconds(start));
  }
  return it->second;
}

/// The distinct model trainings of a run: the default and every variant's (for the separability table).
std::vector<CurveTrainingOptions> modelTrainings(const Options& o) {
  std::vector<CurveTrainingOptions> out{o.curveTraining};
  auto same = [](const CurveTrainingOptions& x, const CurveTrainingOptions& y) {
    return x.boostedRounds == y.boostedRounds && x.treeDepth == y.treeDepth && x.corridorRadius == y.corridorRadius &&
           x.positiveRadius == y.positiveRadius && x.learningRate == y.learningRate;
  };
  for (const auto& v : o.refineVariants)
    if (!v.oracle && std::none_of(out.begin(), out.end(), [&](const auto& t) { return same(t, v.training); }))
      out.push_back(v.training);
  return out;
}

std::string modelName(const CurveTrainingOptions& t) {
  std::string n = t.boostedRounds ? "boosted d" + std::to_string(t.treeDepth) + " x" + std::to_string(t.boostedRounds)
                                  : std::string("logistic");
  return n + " train " + std::to_string(int(t.corridorRadius)) + "mm";
}

/// Separability of the labelled curves: per channel and for the model (trained without the liver's fold), the ROC
/// AUC of curve vertices against the corridor around them, and against the whole surface, per liver; auc.csv.
void featureAucTable(CurveModels& ctx, const std::vector<Liver>& livers, const Options& o) {
  std::ostringstream csv;
  csv << "liver,fold,curve,channel,auc_corridor,auc_surface\n";
  CurveTrainingOptions whole = o.curveTraining;
  whole.corridorRadius = 1e9;
  const std::vector<CurveTrainingOptions> trainings = modelTrainings(o);
  std::vector<std::string> names = livers.front().curveFeatures->names;
  const size_t channels = names.size();
  for (const CurveTrainingOptions& t : trainings) names.push_back("model " + modelName(t) + " (fold left out)");
  for (int c = 0; c < 2; ++c) {
    std::vector<std::vector<double>> corridor(names.size()), surface(names.size());
    for (size_t i = 0; i < livers.size(); ++i) {
      const Liver& l = livers[i];
      const std::vector<int> lc = curveLabels(l.mesh, l.curves[c].points, o.curveTraining);
      const std::vector<int> ls = curveLabels(l.mesh, l.curves[c].points, whole);
      for (size_t k = 0; k < names.size(); ++k) {
        Eigen::VectorXd score;
        if (k < channels) score = l.curveFeatures->values.col(Eigen::Index(k));
        else if (ctx.foldOf[i] >= 0)
          score = curveModel(ctx, livers, {ctx.foldOf[i]}, c, trainings[k - channels]).probability(*l.curveFeatures);
        else continue; // the reference is in no fold: no model leaves it out
        const double a = rocAuc(score, lc), b = rocAuc(score, ls);
        corridor[k].push_back(a), surface[k].push_back(b);
        csv << l.name << ',' << ctx.foldOf[i] << ',' << kCurveNames[c] << ',' << names[k] << ',' << a << ',' << b << '\n';
      }
    }
    std::printf("\n%s: ROC AUC of the labelled vertices (within %.1f mm) per liver, median [IQR] over %zu livers\n"
                "  %-22s %-22s %-22s\n", kCurveNames[c], o.curveTraining.positiveRadius, livers.size(), "channel",
                "vs corridor", "vs whole surface");
    for (size_t k = 0; k < names.size(); ++k) {
      const auto a = plot::boxStatistics(corridor[k]), b = plot::boxStatistics(surface[k]);
      std::printf("  %-22s %.3f [%.3f-%.3f]    %.3f [%.3f-%.3f]\n", names[k].c_str(), a.median, a.q1, a.q3, b.median,
                  b.q1, b.q3);
    }
  }
  for (const CurveTrainingOptions& t : trainings)
    for (int f = 0; f < o.curveFolds; ++f)
      for (int c = 0; c < 2; ++c) {
        const CurveLikelihoodModel& m = curveModel(ctx, livers, {f}, c, t);
        std::printf("model %s %s without fold %d (%zu livers):", modelName(t).c_str(), kCurveNames[c], f,
                    m.trainedOn.size());
        if (!m.boosted()) std::printf(" bias %.3f;", m.bias);
        else std::printf(" gain by channel (share):");
        double total = 0;
        for (double g : m.gainByChannel) total += g;
        for (size_t k = 0; k < m.channels.size(); ++k)
          std::printf(" %s %.2f", m.channels[k].c_str(),
                      m.boosted() ? m.gainByChannel[k] / std::max(total, 1e-300) : m.weights[Eigen::Index(k)]);
        std::printf("\n");
      }
  io::writeTextFile(o.out + "/auc.csv", csv.str());
  std::fflush(stdout);
}

/// The likelihood of curve c on B from the pair's model (trained without A's and B's folds).
Eigen::VectorXd pairLikelihood(const Liver& a, const Liver& b, const std::vector<Liver>& livers, CurveModels& ctx, int c,
                               const CurveTrainingOptions& training, bool notchRelative = false) {
  const std::set<int> held{ctx.foldOf[size_t(&a - livers.data())], ctx.foldOf[size_t(&b - livers.data())]};
  const CurveLikelihoodModel& model = curveModel(ctx, livers, held, c, training, notchRelative);
  for (const std::string& n : model.trainedOn)
    if (n == a.name || n == b.name) throw std::logic_error("leave-out broken: " + n + " in the model of its own pair");
  return model.probability(notchRelative ? *notchRelativeFeatures(b) : *b.curveFeatures);
}

/// Where the ligament's lower end is anchored on B (NotchAnchoredCurve.h); `ridge`: B's refined projected ridge.
Vec3 ligamentAnchor(const Liver& b, const std::vector<Vec3>& projected, const std::vector<Vec3>& ridge,
                    const Options::RefineVariant& v) {
  using Anchor = Options::RefineVariant::Anchor;
  switch (v.anchor) {
  case Anchor::RidgeNotch: return notchOnRidge(b.mesh, ridge, projected.back(), v.notch).position;
  case Anchor::RidgeNearest: {
    Vec3 best = ridge.front();
    for (const Vec3& q : ridge)
      if (dist(q, projected.back()) < dist(best, projected.back())) best = q;
    return best;
  }
  case Anchor::ProposedNotch: return vertexPosition(b.mesh, b.proposed.at(2)); // shape-model 3, the umbilical notch
  case Anchor::Own: return b.curves[0].points.back();
  case Anchor::None: break;
  }
  throw std::logic_error("no anchor");
}

Eigen::RowVector3d extent(const TriMesh& m) { return m.V.colwise().maxCoeff() - m.V.colwise().minCoeff(); }

/// The median offset (per axis, over the liver's extent) from a liver's proposed notch to its labelled superior
/// ligament end, over the livers outside the folds of A and B.
Eigen::RowVector3d notchToSuperior(const std::vector<Liver>& livers, const CurveModels& ctx, const Liver& a,
                                   const Liver& b) {
  const int fa = ctx.foldOf[size_t(&a - livers.data())], fb = ctx.foldOf[size_t(&b - livers.data())];
  std::vector<double> d[3];
  for (size_t k = 0; k < livers.size(); ++k) {
    if (ctx.foldOf[k] == fa || ctx.foldOf[k] == fb) continue;
    const Liver& l = livers[k];
    const Vec3 notch = vertexPosition(l.mesh, l.proposed.at(2)), top = l.curves[0].points.front();
    const Eigen::RowVector3d e = extent(l.mesh);
    for (int i = 0; i < 3; ++i) d[i].push_back((top[size_t(i)] - notch[size_t(i)]) / e[i]);
  }
  if (d[0].empty()) throw std::runtime_error("no liver outside the pair's folds for the notch-to-superior offset");
  Eigen::RowVector3d out;
  for (int i = 0; i < 3; ++i) {
    std::nth_element(d[i].begin(), d[i].begin() + long(d[i].size() / 2), d[i].end());
    out[i] = d[i][d[i].size() / 2];
  }
  return out;
}

/// Where the ligament's upper end is anchored on B (variant flag top=...).
Vec3 ligamentTop(const Liver& a, const Liver& b, const std::vector<Liver>& livers, const CurveModels& ctx,
                 const std::vector<Vec3>& projected, const Options::RefineVariant& v) {
  using Top = Options::RefineVariant::Top;
  auto midpoint = [&](const Vec3& q) {
    const Vec3& p = projected.front();
    return vertexPosition(b.mesh, closestVertex(b.mesh, {0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])}));
  };
  auto offset = [&] {
    const Eigen::RowVector3d t = notchToSuperior(livers, ctx, a, b).cwiseProduct(extent(b.mesh));
    const Vec3 n = vertexPosition(b.mesh, b.proposed.at(2));
    return vertexPosition(b.mesh, closestVertex(b.mesh, {n[0] + t[0], n[1] + t[1], n[2] + t[2]}));
  };
  switch (v.top) {
  case Top::Own: return b.curves[0].points.front();
  case Top::Hepatectomy1: return vertexPosition(b.mesh, b.superior);
  case Top::Mix: return midpoint(vertexPosition(b.mesh, b.superior));
  case Top::NotchOffset: return offset();
  case Top::NotchOffsetMix: return midpoint(offset());
  case Top::None: break;
  }
  throw std::logic_error("no top anchor");
}

/// A's projected curve refined on B with the pair's model (trained without A's and B's folds); the ligament first
/// anchored at its lower end where the variant says (`ridge`: B's refined projected ridge, for the notch).
void refineRow(const Liver& a, const Liver& b, const std::vector<Liver>& livers, CurveModels& ctx, const std::string& set,
               int c, const std::vector<Vec3>& moved, const Row& base, std::vector<Row>& rows,
               const std::string& route, const Options::RefineVariant& variant,
               const std::function<const std::vector<Vec3>&()>& ridge = {}) {
  try {
    const auto start = std::chrono::steady_clock::now();
    Eigen::VectorXd p;
    if (variant.oracle) { // B's own labels: a diagnostic bound, never a result
      const std::vector<int> label = curveLabels(b.mesh, b.curves[c].points, variant.training);
      p = Eigen::VectorXd::Zero(b.mesh.vertexCount());
      for (size_t v = 0; v < label.size(); ++v) p[Eigen::Index(v)] = label[v] == 1;
    } else {
      p = pairLikelihood(a, b, livers, ctx, c, variant.training, variant.notchRelative);
    }
    std::vector<Vec3> from = moved;
    CurveRefinementOptions options = variant.refinement;
    const bool top = c == 0 && variant.top != Options::RefineVariant::Top::None;
    if (c == 0 && variant.anchor != Options::RefineVariant::Anchor::None) {
      static const std::vector<Vec3> none;
      const Vec3 lower = ligamentAnchor(b, moved, ridge ? ridge() : none, variant);
      from = top ? bothEndsAnchoredCurve(b.mesh, moved, ligamentTop(a, b, livers, ctx, moved, variant), lower)
                 : anchoredCurve(b.mesh, moved, 1, lower, variant.fade);
      options.anchoredEnd = top ? 2 : 1;
    } else if (top) {
      from = anchoredCurve(b.mesh, moved, 0, ligamentTop(a, b, livers, ctx, moved, variant), variant.fade);
      options.anchoredEnd = 0;
    }
    const std::vector<Vec3> out = variant.raw && c == 0 ? from : refineCurve(b.mesh, p, from, options).curve;
    rows.push_back(
        compare(a, b, route, set, c, out, base.landmarks, base.mismatch, base.seconds + seconds(start), &from));
    rows.back().auc = rocAuc(p, curveLabels(b.mesh, b.curves[c].points, variant.training));
  } catch (const std::exception& e) {
    Row r{a.name, b.name, route, set, kCurveNames[c]};
    r.error = e.what();
    r.d.max = r.d.min = r.d.mean = r.d.rms = std::nan("");
    rows.push_back(r);
  }
}

/// A's curves onto B with one landmark set, directly (reference == nullptr)
/// or through the reference liver: one route per distinct landmark list
/// (sets built from the other curve differ per curve).
void projectPair(const Liver& a, const Liver& b, const Liver* reference, const LandmarkSet& set, const Options& o,
                 bool shape, std::vector<Row>& rows, AtlasContext* atlas = nullptr, const std::vector<Liver>* livers = nullptr,
                 CurveModels* curveModels = nullptr) {
  const std::string routeName = std::string(reference ? "reference" : "direct") + (shape ? "+shape" : "");
  AlignmentOptions align;
  align.gamma = o.gamma;
  align.refineByShape = shape;
  align.refinement = o.shape;
  std::vector<int> la[2], lb[2], lr[2];
  const std::vector<std::string> pair{a.name, b.name};
  auto append = [](std::vector<int>& to, const std::vector<int>& more) { to.insert(to.end(), more.begin(), more.end()); };
  std::string learnError;
  for (int c = 0; c < 2; ++c) {
    la[c] = set.pick(a, c), lb[c] = set.pick(b, c);
    if (reference) lr[c] = set.pick(*reference, c);
    if (set.learned == 3) {
      try {
        if (!atlas) throw std::runtime_error("atlas-learned sets need --atlas-folds");
        const FoldAtlas& f = atlasFor(*atlas, a, b, *livers);
        append(la[c], atlasLearnedVertices(*atlas, a, f, o));
        append(lb[c], atlasLearnedVertices(*atlas, b, f, o));
        if (reference) append(lr[c], atlasLearnedVertices(*atlas, *reference, f, o));
      } catch (const std::exception& e) {
        learnError = e.what();
      }
    } else if (set.learned) {
      append(la[c], learnedVertices(a, pair, set.learned, o));
      append(lb[c], learnedVertices(b, pair, set.learned, o));
      if (reference) append(lr[c], learnedVertices(*reference, pair, set.learned, o));
    }
    if (reference) distinctLandmarks({&la[c], &lb[c], &lr[c]});
    else distinctLandmarks({&la[c], &lb[c]});
  }
  std::optional<ProjectionRoute> route;
  double routeSeconds = 0;
  for (int c = 0; c < 2; ++c) {
    try {
      if (!learnError.empty()) throw std::runtime_error(learnError);
      if (c == 0 || la[1] != la[0] || lb[1] != lb[0] || lr[1] != lr[0]) {
        route.reset();
        if (!o.dumpFlash.empty() && !reference && !shape) {
          Matrix3Xr targets(Eigen::Index(la[c].size()), 3);
          for (size_t i = 0; i < la[c].size(); ++i) targets.row(Eigen::Index(i)) = a.mapped.sphere.row(la[c][i]);
          bench::writeFlashCase(o.dumpFlash + "/" + b.name + "__" + a.name + "__" + set.name + "__" + kCurveNames[c] + ".txt",
                                b.mapped.mesh, b.mapped.sphere, lb[c], targets);
        }
        const auto start = std::chrono::steady_clock::now();
        route = reference ? referenceRoute(b.mapped, lb[c], reference->mapped, lr[c], a.mapped, la[c], align)
                          : directRoute(b.mapped, lb[c], a.mapped, la[c], align);
        routeSeconds = seconds(start);
      }
      if (!route) throw std::runtime_error("the alignment failed for the other curve with the same landmarks");
      const std::vector<Vec3> moved = projectTargetCurves(*route, {a.curves[c].points}).front();
      rows.push_back(compare(a, b, routeName, set.name, c, moved, int(la[c].size()), route->landmarkMismatchAfter(),
                             routeSeconds));
      for (const LiverCorrespondence& leg : route->legs) rows.back().shapeDisplacementDeg += leg.refinementMeanDisplacement * 180 / M_PI;
      if (!route->legs.front().refinementStages.empty()) {
        rows.back().shapeResidualBefore = route->legs.front().refinementStages.back().residualBefore;
        rows.back().shapeResidualAfter = route->legs.front().refinementStages.back().residualAfter;
      }
      if (curveModels) {
        const Row base = rows.back();
        // B's ridge, projected with the same alignment and refined with the default options: where the notch is.
        std::optional<std::vector<Vec3>> refinedRidge;
        auto ridge = [&]() -> const std::vector<Vec3>& {
          if (!refinedRidge) {
            const std::vector<Vec3> r = projectTargetCurves(*route, {a.curves[1].points}).front();
            refinedRidge = refineCurve(b.mesh, pairLikelihood(a, b, *livers, *curveModels, 1, o.curveTraining), r,
                                       o.refinement).curve;
          }
          return *refinedRidge;
        };
        refineRow(a, b, *livers, *curveModels, set.name, c, moved, base, rows, "direct+curve",
                  {"", o.refinement, o.curveTraining, false});
        for (const auto& v : o.refineVariants)
          refineRow(a, b, *livers, *curveModels, set.name, c, moved, base, rows, "direct+curve@" + v.name, v, ridge);
      }
    } catch (const std::exception& e) {
      Row r{a.name, b.name, routeName, set.name, kCurveNames[c]};
      r.error = e.what();
      r.d.max = r.d.min = r.d.mean = r.d.rms = std::nan("");
      rows.push_back(r);
    }
  }
}

/// Learned landmarks for every liver of the pairs and the reference, each from
/// learnFrom + 2 other livers (seeded choice), and their leave-one-out accuracy:
/// the first learnFrom fused against the liver's own curve points, in learned.csv.
void learnAll(std::vector<Liver>& livers, const std::vector<std::pair<size_t, size_t>>& pairs, size_t ref,
              const Eigen::MatrixXd& shapeDistances, const Options& o) {
  std::set<size_t> need{ref};
  for (const auto& [i, j] : pairs) need.insert(i), need.insert(j);
  std::mt19937 rng(unsigned(o.seed) + 7919u);
  const auto start = std::chrono::steady_clock::now();
  std::ostringstream csv;
  csv << "liver,point,distance_mm,spread_mm,votes\n";
  std::vector<std::vector<double>> perPoint(size_t(2 * o.learnPoints));
  std::vector<double> ligamentMean, ridgeMean;
  int failures = 0;
  for (size_t x : need) {
    std::vector<const Liver*> others;
    for (size_t k = 0; k < livers.size(); ++k)
      if (k != x) others.push_back(&livers[k]);
    std::shuffle(others.begin(), others.end(), rng);
    if (o.learnNearest) // the annotated livers most alike in shape first (multi-atlas selection)
      std::stable_sort(others.begin(), others.end(), [&](const Liver* p, const Liver* q) {
        return shapeDistances(Eigen::Index(x), Eigen::Index(p - livers.data())) <
               shapeDistances(Eigen::Index(x), Eigen::Index(q - livers.data()));
      });
    others.resize(std::min(others.size(), size_t(o.learnFrom + 2)));
    learnLandmarks(livers[x], others, o);
    failures += int(livers[x].learned.failures.size());
    const Liver& l = livers[x];
    const std::vector<Vec3> own = annotatedPoints(l, o.learnPoints);
    std::vector<FusedPoint> fused;
    try {
      fused = learnedPoints(l, {}, o);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", l.name.c_str(), e.what());
      continue;
    }
    std::vector<Vec3> curve[2];
    for (size_t k = 0; k < fused.size(); ++k) {
      const double d = dist(fused[k].position, own[k]);
      perPoint[k].push_back(d);
      curve[k / size_t(o.learnPoints)].push_back(fused[k].position);
      csv << l.name << ',' << k << ',' << d << ',' << fused[k].spread << ',' << fused[k].votes << '\n';
    }
    ligamentMean.push_back(curveDistance(curve[0], l.curves[0].points).mean);
    ridgeMean.push_back(curveDistance(curve[1], l.curves[1].points).mean);
    std::fprintf(stderr, "learned landmarks %-12s from %zu livers (%zu failed), %.0f s so far\n", l.name.c_str(),
                 others.size(), l.learned.failures.size(), seconds(start));
  }
  io::writeTextFile(o.out + "/learned.csv", csv.str());
  std::printf("\nlearned landmarks on %zu livers, each fused from %d other livers (leave-one-out), %d failed "
              "alignments, %.0f s:\n  point                  n  median     q1     q3   mean (mm, to the liver's own point)\n",
              need.size(), o.learnFrom, failures, seconds(start));
  const int n = o.learnPoints;
  for (int k = 0; k < 2 * n; ++k) {
    const auto b = plot::boxStatistics(perPoint[size_t(k)]);
    // Ligaments run from their superior end, ridges from their right end (orientCurve).
    std::printf("  %-8s at %4.2f of its length %3d %7.1f %6.1f %6.1f %6.1f\n", k < n ? "ligament" : "ridge",
                double(k % n) / (n - 1), b.count, b.median, b.q1, b.q3, b.mean);
  }
  for (int c = 0; c < 2; ++c) {
    const auto b = plot::boxStatistics(c == 0 ? ligamentMean : ridgeMean);
    std::printf("  the %d learned points as a polyline against the own %-8s: median %.1f [%.1f-%.1f], mean %.1f mm\n",
                n, kCurveNames[c], b.median, b.q1, b.q3, b.mean);
  }
}

// ---------------------------------------------------------------- reporting

std::vector<double> column(const std::vector<Row>& rows, const std::string& route, const std::string& set,
                           const std::string& curve, double CurveDistance::*stat) {
  std::vector<double> v;
  for (const Row& r : rows)
    if (r.route == route && r.set == set && r.curve == curve && r.error.empty()) v.push_back(r.d.*stat);
  return v;
}

void writeCsv(const std::vector<Row>& rows, const std::string& path) {
  std::ostringstream s;
  s << "a,b,route,set,curve,max_mm,min_mm,mean_mm,rms_mm,landmarks,landmark_mismatch,length_a_mm,length_b_mm,"
       "length_projected_mm,end_gap_mm,seconds,error,shape_displacement_deg,shape_residual_before,shape_residual_after,"
       "shift_mm,after_shift_mm,b_in_corridor,lower_end_mm,auc,upper_end_mm\n";
  for (const Row& r : rows) {
    std::string err = r.error;
    std::replace(err.begin(), err.end(), ',', ';');
    std::replace(err.begin(), err.end(), '\n', ' ');
    s << r.a << ',' << r.b << ',' << r.route << ',' << r.set << ',' << r.curve << ',' << r.d.max << ',' << r.d.min << ','
      << r.d.mean << ',' << r.d.rms << ',' << r.landmarks << ',' << r.mismatch << ',' << r.lengthA << ',' << r.lengthB
      << ',' << r.lengthProjected << ',' << r.endGap << ',' << r.seconds << ',' << err << ',' << r.shapeDisplacementDeg
      << ',' << r.shapeResidualBefore << ',' << r.shapeResidualAfter << ',' << r.shift << ',' << r.afterShift << ','
      << r.bInCorridor << ',' << r.lowerEnd << ',' << r.auc << ',' << r.upperEnd << '\n';
  }
  io::writeTextFile(path, s.str());
}

void writePreparationCsv(const std::vector<PreparationRecord>& recs, const std::string& path) {
  std::ostringstream s;
  s << "liver,status,input_vertices,vertices,remesh_retries,ligament_mm,ridge_mm,ligament_snap_max_mm,ridge_snap_max_mm,notch_to_ligament_mm,seconds,reason\n";
  for (const auto& r : recs) {
    std::string reason = r.reason;
    std::replace(reason.begin(), reason.end(), ',', ';');
    s << r.name << ',' << r.status << ',' << r.inputVertices << ',' << r.vertices << ',' << r.remeshRetries << ','
      << r.ligamentLength << ',' << r.ridgeLength << ','
      << r.ligamentSnap << ',' << r.ridgeSnap << ',' << r.notchToLigament << ',' << r.seconds << ',' << reason << '\n';
  }
  io::writeTextFile(path, s.str());
}

json boxJson(const plot::BoxStatistics& b) {
  return {{"n", b.count}, {"median", b.median}, {"q1", b.q1}, {"q3", b.q3}, {"mean", b.mean}, {"min", b.min}, {"max", b.max}};
}

plot::Figure boxPlot(const std::vector<Row>& rows, const std::vector<std::string>& sets,
                     const std::vector<std::string>& routes) {
  plot::Figure fig;
  fig.title = "Projected vs own curve, mean symmetric distance per pair";
  fig.columns = 1;
  fig.panelWidth = std::max(480, 110 * int(sets.size() * routes.size()));
  fig.panelHeight = 360;
  double top = 0;
  for (const Row& r : rows)
    if (r.error.empty()) top = std::max(top, r.d.mean);
  for (const char* curve : kCurveNames) {
    plot::Panel p;
    p.yMax = 1.05 * top;
    p.title = std::string("falciform ") + curve;
    if (std::string(curve) == "ridge") p.title = "ridge";
    p.xLabel = "landmark set";
    p.yLabel = "mean distance (mm)";
    p.categories = sets;
    p.yMin = 0.0;
    for (size_t s = 0; s < sets.size(); ++s)
      for (size_t r = 0; r < routes.size(); ++r) {
        plot::Distribution d;
        d.name = s == 0 ? routes[r] : ""; // one legend entry per route
        d.category = int(s);
        d.values = column(rows, routes[r], sets[s], curve, &CurveDistance::mean);
        if (d.values.empty()) continue;
        d.color = plot::paletteColor(int(r));
        for (const Row& row : rows)
          if (row.route == routes[r] && row.set == sets[s] && row.curve == curve && row.error.empty())
            d.pointLabels.push_back(row.a + " -> " + row.b);
        p.distributions.push_back(d);
      }
    fig.panels.push_back(p);
  }
  return fig;
}

std::vector<std::string> commaList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string x; std::getline(s, x, ',');)
    if (!x.empty() && x != "none") out.push_back(x);
  return out;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--data") o.data = next();
    else if (a == "--out") o.out = next();
    else if (a == "--pairs") o.pairs = std::stoi(next());
    else if (a == "--seed") o.seed = std::stoi(next());
    else if (a == "--vertices") o.vertices = std::stoi(next());
    else if (a == "--gamma") o.gamma = std::stod(next());
    else if (a == "--max-livers") o.maxLivers = std::stoi(next());
    else if (a == "--worst") o.worst = std::stoi(next());
    else if (a == "--sets") o.sets = commaList(next());
    else if (a == "--reference-sets") o.referenceSets = commaList(next());
    else if (a == "--pair") o.only.push_back(next());
    else if (a == "--shape-sets") o.shapeSets = commaList(next());
    else if (a == "--shape-reference-sets") o.shapeReferenceSets = commaList(next());
    else if (a == "--shape-iterations") o.shape.iterationsPerStage = std::stoi(next());
    else if (a == "--shape-step") o.shape.maxStep = std::stod(next());
    else if (a == "--shape-smoothing") o.shape.updateSmoothing = std::stoi(next());
    else if (a == "--shape-field-smoothing") o.shape.fieldSmoothing = std::stoi(next());
    else if (a == "--shape-landmark-weight") o.shape.landmarkWeight = std::stod(next());
    else if (a == "--shape-channels") {
      const std::vector<int> levels = o.shape.features.smoothingPasses;
      o.shape.features = featureChannels(commaList(next()));
      o.shape.features.smoothingPasses = levels;
    } else if (a == "--shape-levels") {
      o.shape.features.smoothingPasses.clear();
      for (const std::string& l : commaList(next())) o.shape.features.smoothingPasses.push_back(std::stoi(l));
    }
    else if (a == "--learn-from") o.learnFrom = std::stoi(next());
    else if (a == "--learn-choice") {
      const std::string c = next();
      if (c != "nearest" && c != "random") throw std::invalid_argument("--learn-choice: nearest or random, not " + c);
      o.learnNearest = c == "nearest";
    }
    else if (a == "--learn-points") o.learnPoints = std::max(2, std::stoi(next()));
    else if (a == "--plot-from") o.plotFrom = next();
    else if (a == "--dump-flash") o.dumpFlash = next();
    else if (a == "--atlas-folds") o.atlasFolds = std::stoi(next());
    else if (a == "--atlas-iterations") o.atlasIterations = std::stoi(next());
    else if (a == "--atlas-sets") o.atlasSets = commaList(next());
    else if (a == "--refine-sets") o.refineSets = commaList(next());
    else if (a == "--curve-folds") o.curveFolds = std::stoi(next());
    else if (a == "--feature-auc") o.featureAuc = true;
    else if (a == "--curve-positive") o.curveTraining.positiveRadius = std::stod(next());
    else if (a == "--curve-training-corridor") o.curveTraining.corridorRadius = std::stod(next());
    else if (a == "--refine-corridor") o.refinement.corridorRadius = std::stod(next());
    else if (a == "--refine-epsilon") o.refinement.epsilon = std::stod(next());
    else if (a == "--refine-end-radius") o.refinement.endRadius = std::stod(next());
    else if (a == "--refine-variants")
      for (const std::string& v : commaList(next())) {
        std::vector<std::string> f;
        std::stringstream in(v);
        for (std::string x; std::getline(in, x, ':');) f.push_back(x);
        if (f.size() < 2) throw std::invalid_argument("--refine-variants: C:E[:EPS][:flags], not " + v);
        Options::RefineVariant r{v, o.refinement, o.curveTraining, false};
        r.refinement.corridorRadius = std::stod(f[0]), r.refinement.endRadius = std::stod(f[1]);
        r.refinement.keepSpan = false;
        for (size_t k = 2; k < f.size(); ++k) {
          if (k == 2 && std::isdigit(static_cast<unsigned char>(f[k][0]))) r.refinement.epsilon = std::stod(f[k]);
          else if (f[k] == "span") r.refinement.keepSpan = true;
          else if (f[k] == "oracle") r.oracle = true;
          else if (f[k].rfind("boost", 0) == 0) { // boost[D][xR]: depth D (1), R rounds (200)
            const size_t x = f[k].find('x');
            r.training.treeDepth = f[k].size() > 5 && f[k][5] != 'x' ? std::stoi(f[k].substr(5, x - 5)) : 1;
            r.training.boostedRounds = x == std::string::npos ? 200 : std::stoi(f[k].substr(x + 1));
          } else if (f[k].rfind("train=", 0) == 0) r.training.corridorRadius = std::stod(f[k].substr(6));
          else if (f[k].rfind("shift=", 0) == 0) r.refinement.shiftRadius = std::stod(f[k].substr(6));
          else if (f[k].rfind("pen=", 0) == 0) r.refinement.shiftPenalty = std::stod(f[k].substr(4));
          else if (f[k] == "rel") r.notchRelative = true;
          else if (f[k] == "fade") r.fade = true;
          else if (f[k] == "notch") r.anchor = Options::RefineVariant::Anchor::RidgeNotch;
          else if (f[k] == "notch=ridge") r.anchor = Options::RefineVariant::Anchor::RidgeNearest;
          else if (f[k] == "notch=prop") r.anchor = Options::RefineVariant::Anchor::ProposedNotch;
          else if (f[k] == "notch=oracle") r.anchor = Options::RefineVariant::Anchor::Own;
          else if (f[k] == "top=oracle") r.top = Options::RefineVariant::Top::Own;
          else if (f[k] == "top=hep1") r.top = Options::RefineVariant::Top::Hepatectomy1;
          else if (f[k] == "top=mix") r.top = Options::RefineVariant::Top::Mix;
          else if (f[k] == "top=off") r.top = Options::RefineVariant::Top::NotchOffset;
          else if (f[k] == "top=offmix") r.top = Options::RefineVariant::Top::NotchOffsetMix;
          else if (f[k] == "raw") r.raw = true;
          else if (f[k].rfind("nr=", 0) == 0) r.notch.searchRadius = std::stod(f[k].substr(3));
          else throw std::invalid_argument("--refine-variants: unknown flag '" + f[k] + "' in " + v);
        }
        o.refineVariants.push_back(r);
      }
    else throw std::invalid_argument("unknown option " + a);
  }
  if (o.out.empty() || (o.data.empty() && o.plotFrom.empty()))
    throw std::invalid_argument("--data DIR (or --plot-from pairs.csv) and --out DIR are required");
  return o;
}

/// Rows back from a pairs.csv of an earlier run (to redraw its figure).
std::vector<Row> readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<Row> rows;
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    if (f.size() < 16) throw std::runtime_error(path + ": a row has " + std::to_string(f.size()) + " fields: " + line);
    Row r{f[0], f[1], f[2], f[3], f[4]};
    r.d = {std::stod(f[5]), std::stod(f[6]), std::stod(f[7]), std::stod(f[8])};
    r.error = f.size() > 16 ? f[16] : "";
    rows.push_back(r);
  }
  return rows;
}

void writeBoxPlots(const std::vector<Row>& rows, const std::string& dir) {
  std::vector<std::string> sets, routes;
  for (const Row& r : rows) {
    if (std::find(sets.begin(), sets.end(), r.set) == sets.end()) sets.push_back(r.set);
    if (std::find(routes.begin(), routes.end(), r.route) == routes.end()) routes.push_back(r.route);
  }
  const plot::Figure fig = boxPlot(rows, sets, routes);
  plot::writeFigure(fig, dir + "/boxplot.png");
  plot::writeFigure(fig, dir + "/boxplot.svg");
}

int run(const Options& o) {
  if (!o.plotFrom.empty()) {
    writeBoxPlots(readCsv(o.plotFrom), o.out);
    std::printf("wrote %s/boxplot.png and .svg from %s\n", o.out.c_str(), o.plotFrom.c_str());
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(o.out);
  if (!o.dumpFlash.empty()) fs::create_directories(o.dumpFlash);
  TempFolder tmp("tsmcn-projection");
  std::vector<LiverFiles> files = listLivers(o.data, tmp.path());
  if (o.maxLivers > 0 && int(files.size()) > o.maxLivers) files.resize(size_t(o.maxLivers));

  // 1. Preparation.
  std::vector<Liver> livers;
  std::vector<PreparationRecord> recs;
  for (const LiverFiles& f : files) {
    PreparationRecord rec;
    if (auto l = prepareLiver(f, o, rec)) livers.push_back(std::move(*l));
    std::fprintf(stderr, "%-12s %-8s %s\n", f.name.c_str(), rec.status.c_str(), rec.reason.c_str());
    recs.push_back(rec);
  }
  writePreparationCsv(recs, o.out + "/livers.csv");
  std::map<std::string, int> refusals;
  for (const auto& r : recs)
    if (r.status != "ok") {
      std::string why = r.reason;
      if (why.find("handle") != std::string::npos) why = "genus 1 after repair (a handle)";
      else if (why.find("self-intersecting") != std::string::npos)
        why = "folds through itself: cutting out the self-intersections loses > 3 % of the area";
      else if (r.status == "map-folds") why = "conformal map folds at every tried vertex count";
      ++refusals[r.status + ": " + why];
    }
  std::printf("prepared %zu of %zu livers (%d vertices each)\n", livers.size(), files.size(), o.vertices);
  for (const auto& [why, n] : refusals) std::printf("  %3d %s\n", n, why.c_str());
  if (livers.size() < 3) throw std::runtime_error("fewer than 3 livers could be prepared");

  // 2. Reference liver and pairs.
  std::vector<double> meanShape;
  Eigen::MatrixXd shapeDistances;
  const size_t ref = medoid(livers, meanShape, shapeDistances);
  std::printf("reference liver (medoid, centred mean surface distance %.2f mm to the others): %s\n", meanShape[ref],
              livers[ref].name.c_str());
  std::vector<std::pair<size_t, size_t>> all;
  for (size_t i = 0; i < livers.size(); ++i)
    for (size_t j = 0; j < livers.size(); ++j)
      if (i != j && i != ref && j != ref) all.push_back({i, j});
  std::mt19937 rng(unsigned(o.seed));
  std::shuffle(all.begin(), all.end(), rng);
  if (int(all.size()) > o.pairs) all.resize(size_t(o.pairs));
  if (!o.only.empty()) {
    all.clear();
    auto index = [&](const std::string& name) {
      for (size_t i = 0; i < livers.size(); ++i)
        if (livers[i].name == name) return i;
      throw std::invalid_argument("--pair: no prepared liver named " + name);
    };
    for (const std::string& p : o.only) all.push_back({index(p.substr(0, p.find(':'))), index(p.substr(p.find(':') + 1))});
  }

  std::vector<LandmarkSet> sets;
  for (const LandmarkSet& s : allSets())
    if (o.sets.empty() || std::find(o.sets.begin(), o.sets.end(), s.name) != o.sets.end()) sets.push_back(s);
  std::vector<std::string> setNames, routes{"direct"};
  if (!o.referenceSets.empty()) routes.push_back("reference");
  if (!o.shapeSets.empty()) routes.push_back("direct+shape");
  if (!o.shapeReferenceSets.empty()) routes.push_back("reference+shape");
  if (!o.atlasSets.empty()) routes.push_back("atlas");
  if (!o.refineSets.empty()) routes.push_back("direct+curve");
  if (!o.refineSets.empty())
    for (const auto& v : o.refineVariants) routes.push_back("direct+curve@" + v.name);
  for (const auto& s : sets) setNames.push_back(s.name);

  // 2b. Learned landmarks, for the livers the learned sets need.
  bool anyPerLiverLearned = false, anyAtlasLearned = false;
  for (const LandmarkSet& s : sets) anyPerLiverLearned = anyPerLiverLearned || s.learned == 1 || s.learned == 2,
                                    anyAtlasLearned = anyAtlasLearned || s.learned == 3;
  if (anyPerLiverLearned) learnAll(livers, all, ref, shapeDistances, o);
  if ((anyAtlasLearned || !o.atlasSets.empty()) && o.atlasFolds < 2)
    throw std::invalid_argument("--atlas-sets and the atlas-learned sets need --atlas-folds 2 or more");
  std::optional<AtlasContext> atlas;
  if (o.atlasFolds >= 2) {
    const auto t0 = std::chrono::steady_clock::now();
    atlas = buildAtlases(livers, ref, all, o);
    std::printf("%zu atlases (%d folds, strict leave-out: each without the folds of its pairs' livers) in %.0f s\n",
                atlas->atlases.size(), o.atlasFolds, seconds(t0));
  }

  std::optional<CurveModels> curveModels;
  if (!o.refineSets.empty() || o.featureAuc) {
    if (o.curveFolds < 2) throw std::invalid_argument("--curve-folds: 2 or more");
    curveModels = prepareCurveModels(livers, ref, o);
    if (o.featureAuc) featureAucTable(*curveModels, livers, o);
  }

  // 3. Projections.
  std::vector<Row> rows;
  for (size_t k = 0; k < all.size(); ++k) {
    const Liver &a = livers[all[k].first], &b = livers[all[k].second];
    const auto t0 = std::chrono::steady_clock::now();
    auto listed = [](const std::vector<std::string>& names, const std::string& n) {
      return std::find(names.begin(), names.end(), n) != names.end();
    };
    AtlasContext* ctx = atlas ? &*atlas : nullptr;
    for (const LandmarkSet& s : sets) {
      projectPair(a, b, nullptr, s, o, false, rows, ctx, &livers,
                  listed(o.refineSets, s.name) ? &*curveModels : nullptr);
      if (listed(o.referenceSets, s.name)) projectPair(a, b, &livers[ref], s, o, false, rows, ctx, &livers);
      if (listed(o.atlasSets, s.name)) projectPairThroughAtlas(a, b, livers, *ctx, s, o, rows);
      if (listed(o.shapeSets, s.name)) projectPair(a, b, nullptr, s, o, true, rows);
      if (listed(o.shapeReferenceSets, s.name)) projectPair(a, b, &livers[ref], s, o, true, rows);
    }
    std::fprintf(stderr, "pair %zu/%zu %s -> %s: %.1f s\n", k + 1, all.size(), a.name.c_str(), b.name.c_str(), seconds(t0));
    writeCsv(rows, o.out + "/pairs.csv"); // after every pair: a long run can be read while it goes on
  }

  if (atlas && !atlas->learnedCurveMean[0].empty())
    for (int c = 0; c < 2; ++c) {
      const auto b = plot::boxStatistics(atlas->learnedCurveMean[c]);
      std::printf("atlas-learned %d points as a polyline against the own %-8s (%d livers): median %.1f [%.1f-%.1f], "
                  "mean %.1f mm\n", o.learnPoints, kCurveNames[c], b.count, b.median, b.q1, b.q3, b.mean);
    }
  // 4. Distribution.
  json summary = {{"pairs", all.size()},
                  {"livers_prepared", livers.size()},
                  {"livers_total", files.size()},
                  {"vertices", o.vertices},
                  {"gamma", o.gamma},
                  {"shape_refinement",
                   {{"iterations_per_stage", o.shape.iterationsPerStage}, {"max_step_edges", o.shape.maxStep},
                    {"update_smoothing", o.shape.updateSmoothing}, {"field_smoothing", o.shape.fieldSmoothing},
                    {"landmark_weight", o.shape.landmarkWeight}, {"hull_depth", o.shape.features.hullDepth},
                    {"concavity_radii", o.shape.features.concavityRadii},
                    {"smoothing_passes", o.shape.features.smoothingPasses}}},
                  {"seed", o.seed},
                  {"reference", livers[ref].name},
                  {"reference_mean_shape_distance_mm", meanShape[ref]}};
  for (const auto& [why, n] : refusals) summary["refused"][why] = n;
  for (const LandmarkSet& s : sets) summary["sets"][s.name] = s.description;
  std::printf("\n%-8s %-18s %-9s %4s %7s %7s %7s %7s %7s %6s\n", "route", "set", "curve", "n", "median", "q1", "q3",
              "mean", "rms", "fail");
  for (const std::string& route : routes)
    for (const LandmarkSet& s : sets)
      for (const char* curve : kCurveNames) {
        const auto b = plot::boxStatistics(column(rows, route, s.name, curve, &CurveDistance::mean));
        const auto rms = plot::boxStatistics(column(rows, route, s.name, curve, &CurveDistance::rms));
        const auto mx = plot::boxStatistics(column(rows, route, s.name, curve, &CurveDistance::max));
        int fail = 0, any = 0;
        for (const Row& r : rows)
          if (r.route == route && r.set == s.name && r.curve == curve) ++any, fail += !r.error.empty();
        if (any == 0) continue;
        std::printf("%-8s %-18s %-9s %4d %7.2f %7.2f %7.2f %7.2f %7.2f %6d\n", route.c_str(), s.name.c_str(), curve,
                    b.count, b.median, b.q1, b.q3, b.mean, rms.mean, fail);
        summary["results"][route][s.name][curve] = {
            {"mean", boxJson(b)}, {"rms", boxJson(rms)}, {"max", boxJson(mx)}, {"failures", fail}};
      }

  // 5. The worst pairs of the ligament (direct, with the set of the lowest median), for the analysis.
  std::string bestSet = setNames.front();
  double bestMedian = 1e300;
  for (const std::string& name : setNames) {
    const auto b = plot::boxStatistics(column(rows, "direct", name, "ligament", &CurveDistance::mean));
    if (b.count > 0 && b.median < bestMedian) bestMedian = b.median, bestSet = name;
  }
  std::vector<const Row*> lig;
  for (const Row& r : rows)
    if (r.route == "direct" && r.set == bestSet && r.curve == std::string("ligament") && r.error.empty())
      lig.push_back(&r);
  std::sort(lig.begin(), lig.end(), [](auto* x, auto* y) { return x->d.mean > y->d.mean; });
  std::printf("\nworst ligament pairs (%s, direct; the lowest median): mean / max mm, lengths A / B / projected mm, end gap mm, mismatch\n",
              bestSet.c_str());
  for (int i = 0; i < o.worst && i < int(lig.size()); ++i)
    std::printf("  %-12s -> %-12s %6.1f %6.1f   %5.0f %5.0f %5.0f   %5.1f  %.3f\n", lig[i]->a.c_str(), lig[i]->b.c_str(),
                lig[i]->d.mean, lig[i]->d.max, lig[i]->lengthA, lig[i]->lengthB, lig[i]->lengthProjected, lig[i]->endGap,
                lig[i]->mismatch);
  if (atlas) {
    summary["atlas_folds"] = o.atlasFolds, summary["atlas_iterations"] = o.atlasIterations;
    summary["atlas_leg_seconds"] = atlas->legSeconds;
    for (const auto& f : atlas->atlases)
      summary["atlases"][f->name] = {{"members", f->built.members.size()}, {"used", f->built.usedCount()},
                                     {"rounds", f->built.iterations}, {"mean_change_mm", f->built.meanChange},
                                     {"seconds", f->seconds}};
  }
  summary["seconds"] = seconds(start);
  io::writeTextFile(o.out + "/summary.json", summary.dump(2));
  writeBoxPlots(rows, o.out);
  std::printf("\nwrote %s/{pairs.csv,livers.csv,summary.json,boxplot.png,boxplot.svg} in %.0f s\n", o.out.c_str(),
              seconds(start));
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsmcn_projection_bench: %s\n", e.what());
    return 2;
  }
}
