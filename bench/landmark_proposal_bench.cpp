// Accuracy and speed of the automatic landmark proposal on phantom livers
// (docs/landmarks.md): for each seed, the phantom's 12k-vertex liver surface,
// both built-in templates proposed, distances to the anatomical points known
// from the phantom's organ map (tests/core/landmarks/PhantomLiver.h).
//   landmark_proposal_bench [first_seed=1] [last_seed=5] [--principal-axes]
//   landmark_proposal_bench --models DIR   (sksurgery-liver/patient_liver_models:
//     reference points from the gallbladder and portal vein models beside the liver)
//   landmark_proposal_bench --learn-frame LITS  (LITS: the folder the tsmcn LiTS tarballs were
//     unpacked into; prints the shape frame's learned constants, LandmarkProposal.cpp)
//   landmark_proposal_bench --frames TSMCN LITS [MESH ...]  (the shape frame against the file's
//     axes on every liver: phantom seeds 1-5, 3D-IRCADb, LiTS (pass "-" to leave a set out), MESH ...)
//   landmark_proposal_bench --tsmcn DIR [patient|shape|principal-axes]   (tsmcn-liver-meshes: reference for "Falciform
//     ligament" = the labelled ligament vertex closest to a labelled ridge vertex;
//     the meshes have y growing anteriorly, so x and y are negated (RAS -> LPS))
//   landmark_proposal_bench --real LITS TSMCN [--cache DIR] [--frame patient|shape] [--set lits|ircad|all]
//       [--old DIR] [--new DIR] [--ridge-fraction 0.025] [--epsilon 0.05] [--quantile 0.9] [--max-posterior 0.3]
//       [--max-superior 0.5] [--notch-window 20] [--left-end l,p,s] [--right-end l,p,s] [--verbose] [--no-prepare]
//     (session 8: the ridge and notch rules against the tsmcn expert labels, per landmark, on the
//      12k-vertex prepared surfaces (cached in DIR); LITS = the unpacked LiTS, edges and eseg tarballs;
//      --old DIR: the templates of DIR (*.landmarks.json) proposed in the same run, for before/after)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <string>
#include <map>
#include <tuple>
#include <vector>

#include "core/landmarks/PhantomLiver.h"
#include <vtkCleanPolyData.h>
#include <vtkLinearSubdivisionFilter.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkTriangleFilter.h>

#include "io/ModelIO.h"
#include "landmarks/AnteriorRidge.h"
#include "landmarks/LandmarkProposal.h"
#include "mesh/SurfacePreparation.h"
#include "resection/EdgeLabelCurves.h"
#include "resection/LabelledLiverPreparation.h"
#include "resection/projection/CurveProjection.h"
#include "scene/ModelNode.h"

using namespace hepatica;

namespace {

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

vtkSmartPointer<vtkPolyData> readMesh(const std::string& path) {
  return io::readModel(path)->polyData();
}

// The same reference rules as PhantomLiver.h, on organ surface models.
int modelsCase(const std::string& dir, const ProposalOptions& options) {
  auto liver = readMesh(dir + "/liver.vtk");
  auto gallbladder = readMesh(dir + "/gallbladder.vtk");
  auto portal = readMesh(dir + "/portal_vein.vtk");
  const SurfaceLocator surface(liver);
  Vec3 sum{0, 0, 0}, low{0, 0, 1e9}, left{-1e9, 0, 0};
  for (vtkIdType i = 0; i < gallbladder->GetNumberOfPoints(); ++i) {
    Vec3 p;
    gallbladder->GetPoint(i, p.data());
    for (int a = 0; a < 3; ++a) sum[a] += p[a] / gallbladder->GetNumberOfPoints();
    if (p[2] < low[2]) low = p;
  }
  for (vtkIdType i = 0; i < portal->GetNumberOfPoints(); ++i) {
    Vec3 p;
    portal->GetPoint(i, p.data());
    if (surface.closest(p).distance < 3.0 && p[0] > left[0]) left = p;
  }
  std::map<std::string, Vec3> known{{"Indentation of gallbladder", surface.closest(sum).position},
                                    {"Gallbladder (fundus)", surface.closest(low).position}};
  if (left[0] > -1e8) known["Left part of porta hepatis"] = surface.closest(left).position;
  std::vector<double> all;
  for (const auto& p : proposeLandmarks(liver, *builtInLandmarkTemplate("shape-model-11"), options)) {
    auto k = known.find(p.name);
    if (k == known.end() || !p.valid()) continue;
    all.push_back(distance(p.point.position, k->second));
    const Vec3 &a = p.point.position, &b = k->second;
    std::printf("%-3s %-28s %6.1f mm  (proposed %.0f %.0f %.0f, reference %.0f %.0f %.0f)\n", p.label.c_str(),
                p.name.c_str(), all.back(), a[0], a[1], a[2], b[0], b[1], b[2]);
  }
  return all.empty() ? 1 : 0;
}

std::vector<Vec3> objVertices(const std::string& path) {
  std::vector<Vec3> v;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.size() > 2 && line[0] == 'v' && line[1] == ' ') {
      Vec3 p;
      std::sscanf(line.c_str() + 2, "%lf %lf %lf", &p[0], &p[1], &p[2]);
      v.push_back(p);
    }
  return v;
}

int tsmcnCase(const std::string& dir, const ProposalOptions& options) {
  std::vector<double> all;
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/3dircadb_obj")) {
    const std::string name = entry.path().stem().string();
    const auto vertices = objVertices(entry.path().string());
    std::ifstream edges(dir + "/3dircadb_edges/" + name + ".edges"), labels(dir + "/3dircadb_eseg/" + name + ".eseg");
    std::map<int, int> ligament, ridge; // vertex -> count
    int a = 0, b = 0, label = 0;
    while (edges >> a >> b && labels >> label) {
      if (label == 2) ++ligament[a], ++ligament[b];
      if (label == 3) ++ridge[a], ++ridge[b];
    }
    // The labelled edges do not share vertices: the ligament's end is the
    // ligament vertex closest to the ridge.
    Vec3 sum{0, 0, 0};
    double gap = 1e9;
    for (const auto& [v, c] : ligament)
      for (const auto& [r, cr] : ridge)
        if (v < int(vertices.size()) && r < int(vertices.size()) && distance(vertices[v], vertices[r]) < gap)
          gap = distance(vertices[v], vertices[r]), sum = vertices[v];
    if (gap > 1e8) {
      std::printf("%s: no ligament or ridge labels; skipped\n", name.c_str());
      continue;
    }
    auto liver = readMesh(entry.path().string());
    for (vtkIdType i = 0; i < liver->GetNumberOfPoints(); ++i) {
      double p[3];
      liver->GetPoint(i, p);
      p[0] = -p[0], p[1] = -p[1];
      liver->GetPoints()->SetPoint(i, p);
    }
    sum[0] = -sum[0], sum[1] = -sum[1];
    const SurfaceLocator surface(liver);
    const Vec3 reference = surface.closest(sum).position;
    const auto proposals = proposeLandmarks(liver, *builtInLandmarkTemplate("shape-model-11"), options);
    const double d = distance(proposals[2].point.position, reference);
    all.push_back(d);
    const SurfaceFrame f = surfaceFrame(liver, ProposalFrame::Patient);
    const Eigen::Vector3d u = (Eigen::Vector3d(reference[0], reference[1], reference[2]) - f.centre - f.lo).cwiseQuotient(f.hi - f.lo);
    std::printf("%-14s falciform ligament %6.1f mm (ligament-ridge gap %.1f mm; reference at u = %.2f %.2f %.2f)\n",
                name.c_str(), d, gap, u[0], u[1], u[2]);
  }
  std::sort(all.begin(), all.end());
  double mean = 0;
  for (double x : all) mean += x / all.size();
  if (!all.empty()) std::printf("falciform ligament: mean %.1f mm, median %.1f mm (n = %zu)\n", mean, all[all.size() / 2], all.size());
  return all.empty() ? 1 : 0;
}

void rasToLps(vtkPolyData* liver) {
  for (vtkIdType i = 0; i < liver->GetNumberOfPoints(); ++i) {
    double p[3];
    liver->GetPoint(i, p);
    p[0] = -p[0], p[1] = -p[1];
    liver->GetPoints()->SetPoint(i, p);
  }
}

struct FrameLiver {
  std::string name;
  vtkSmartPointer<vtkPolyData> surface;
  bool trusted; // in a patient (LPS) frame
};

// Every liver we have, for the shape frame: phantom seeds and the tsmcn
// livers (3D-IRCADb + LiTS, RAS -> LPS) are in a patient frame; the other
// shared meshes (prepared by `hepatica-cli surface --repair`) are not known to be.
std::vector<FrameLiver> frameLivers(const std::string& tsmcn, const std::string& lits, const std::vector<std::string>& others,
                                    bool phantoms = true) {
  std::vector<FrameLiver> out;
  for (int seed = 1; seed <= 5 && phantoms; ++seed) out.push_back({"phantom-" + std::to_string(seed), test::makePhantomLiver(seed).surface, true});
  for (const auto& [base, sub] : {std::pair{tsmcn, "/3dircadb_obj"}, std::pair{lits, "/all_obj"}}) {
    if (base.empty() || base == "-") continue;
    const std::string dir = base + sub;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".obj") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      auto liver = readMesh(f.string());
      rasToLps(liver);
      out.push_back({f.stem().string(), liver, true});
    }
  }
  for (const auto& o : others) out.push_back({std::filesystem::path(o).stem().string(), readMesh(o), false});
  return out;
}

double rotationAngleDeg(const Eigen::Matrix3d& r) {
  return std::acos(std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / M_PI;
}

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& a) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// The right-handed signing of the principal axes nearest a rotation (columns:
// principal axes in the patient frame), and the signs it applies.
Eigen::Matrix3d signedNearest(const Eigen::Matrix3d& axes, const Eigen::Matrix3d& target, Eigen::Vector3d& signs) {
  static const int kSigns[4][3] = {{1, 1, 1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}};
  double best = -1e9;
  Eigen::Matrix3d out = axes;
  for (const auto& sg : kSigns) {
    Eigen::Matrix3d e = axes;
    for (int k = 0; k < 3; ++k) e.col(k) *= sg[k];
    if ((e.transpose() * target).trace() > best) best = (e.transpose() * target).trace(), out = e, signs = {double(sg[0]), double(sg[1]), double(sg[2])};
  }
  return out;
}

const int kIndex[10][3] = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 1, 1}, {0, 1, 2}, {0, 2, 2}, {1, 1, 1}, {1, 1, 2}, {1, 2, 2}, {2, 2, 2}};

// The shape frame's prior from livers in a patient frame: the mean rotation
// from their principal axes to the patient axes (each liver's axes signed
// nearest the current mean, alternated to a fixed point), and their mean
// third moments in the axes so signed. Printed as the constants of LandmarkProposal.cpp.
int learnFrameCase(const std::vector<FrameLiver>& livers) {
  std::vector<ShapeMoments> m;
  for (const auto& l : livers) m.push_back(shapeMoments(l.surface));
  // Start: the first liver's axes, its long axis to the patient's left, its thin axis up.
  Eigen::Matrix3d mean = m[0].axes;
  if (mean.col(0)[0] < 0) mean.col(0) *= -1.0;
  if (mean.col(2)[2] < 0) mean.col(2) *= -1.0;
  mean.col(1) = mean.col(2).cross(mean.col(0));
  Eigen::Matrix<double, 10, 1> third;
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    third.setZero();
    for (const auto& x : m) {
      Eigen::Vector3d sg;
      sum += signedNearest(x.axes, mean, sg);
      for (int c = 0; c < 10; ++c) third[c] += sg[kIndex[c][0]] * sg[kIndex[c][1]] * sg[kIndex[c][2]] * x.third[c] / double(m.size());
    }
    mean = nearestRotation(sum);
  }
  std::printf("%zu livers\nkLiverThirdMoments:", m.size());
  for (int c = 0; c < 10; ++c) std::printf(" %.4f,", third[c]);
  const Eigen::Matrix3d toPatient = mean.transpose();
  std::printf("\nkPrincipalToPatient (rows):\n");
  for (int r = 0; r < 3; ++r) std::printf("  %.4f, %.4f, %.4f,\n", toPatient(r, 0), toPatient(r, 1), toPatient(r, 2));
  return 0;
}

// For every liver: how far the shape frame is from the file's axes (for a
// liver in a patient frame, the shape frame's error), whether its sign choice
// is the one nearest the patient axes, and how clear the choice was.
int framesCase(const std::vector<FrameLiver>& livers) {
  std::map<bool, std::vector<double>> angles;
  int wrongSigns = 0, trusted = 0;
  for (const auto& l : livers) {
    const ShapeMoments m = shapeMoments(l.surface);
    Eigen::Vector2d agreement;
    const Eigen::Matrix3d chosen = signedPrincipalAxes(m, liverThirdMoments(), &agreement);
    Eigen::Vector3d sg;
    const Eigen::Matrix3d nearest = signedNearest(m.axes, principalToPatient().transpose(), sg);
    const bool signsRight = (chosen - nearest).norm() < 1e-9;
    const double angle = rotationAngleDeg(shapeAxes(m));
    angles[l.trusted].push_back(angle);
    std::printf("%-18s %s spread %5.1f %5.1f %5.1f agreement %+.2f (next %+.2f) signs %s  shape frame vs file axes %6.1f deg\n",
                l.name.c_str(), l.trusted ? "T" : "-", m.spread[0], m.spread[1], m.spread[2], agreement[0], agreement[1],
                signsRight ? "as the file's" : "OTHER", angle);
    if (l.trusted) ++trusted, wrongSigns += !signsRight;
  }
  for (auto& [t, v] : angles) {
    std::sort(v.begin(), v.end());
    std::printf("%s: median %.1f deg, 90th %.1f, max %.1f (n = %zu)\n", t ? "patient-frame livers" : "other meshes",
                v[v.size() / 2], v[size_t(0.9 * (v.size() - 1))], v.back(), v.size());
  }
  std::printf("patient-frame livers whose signs differ from the file's: %d of %d\n", wrongSigns, trusted);
  return trusted > 0 ? 0 : 1;
}


// ---------------------------------------------------------------- --real (session 8)

struct RealLiver {
  std::string name;
  bool heldOut = false; // 3D-IRCADb: never tuned on
  bool prepared = false;
  vtkSmartPointer<vtkPolyData> surface;
  std::vector<Vec3> ligament, ridge;
  std::map<std::string, Vec3> reference; // snapped to the surface
};

Vec3 toVec(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

std::vector<Vec3> lpsCurve(const Matrix3Xr& raw, const LabelledEdges& edges, int label) {
  return labelledCurve(raw, edges, label, label == 2 ? "ligament" : "ridge").points;
}

// The references from the expert labels (docs/landmarks.md): the notch = the
// ligament point nearest the ridge; the ligament's superior end = its other
// end; the ridge's right / left end (by L) and its lowest point (by S).
std::map<std::string, Vec3> labelReferences(const RealLiver& l) {
  std::map<std::string, Vec3> r;
  double gap = 1e300;
  for (const Vec3& a : l.ligament)
    for (const Vec3& b : l.ridge)
      if (distance(a, b) < gap) gap = distance(a, b), r["notch"] = a;
  const Vec3& f = l.ligament.front(), &b = l.ligament.back();
  r["ligament-superior"] = distance(f, r["notch"]) > distance(b, r["notch"]) ? f : b;
  const Vec3& rf = l.ridge.front(), &rb = l.ridge.back();
  r["ridge-right"] = rf[0] < rb[0] ? rf : rb;
  r["ridge-left"] = rf[0] < rb[0] ? rb : rf;
  r["ridge-bottom"] = *std::min_element(l.ridge.begin(), l.ridge.end(), [](const Vec3& x, const Vec3& y) { return x[2] < y[2]; });
  const SurfaceLocator locator(l.surface);
  for (auto& [k, v] : r) v = locator.closest(v).position;
  return r;
}

bool gNoPrepare = false; // --no-prepare: livers not in the cache are welded and subdivided, not repaired

vtkSmartPointer<vtkPolyData> preparedSurface(const std::string& obj, const std::string& cache, bool& prepared) {
  const std::string cached = cache.empty() ? "" : cache + "/" + std::filesystem::path(obj).stem().string() + ".vtk";
  if (!cached.empty() && std::filesystem::exists(cached)) return prepared = true, readMesh(cached);
  // Prepared elsewhere (hepatica-cli surface on the RAS file): turned to LPS here.
  const std::string ras = cache.empty() ? "" : cache + "/" + std::filesystem::path(obj).stem().string() + ".ras.vtk";
  if (!ras.empty() && std::filesystem::exists(ras)) {
    auto s = readMesh(ras);
    rasToLps(s);
    return prepared = true, s;
  }
  const std::string raw = cache.empty() ? "" : cache + "/" + std::filesystem::path(obj).stem().string() + ".raw.vtk";
  if (!raw.empty() && std::filesystem::exists(raw)) return prepared = false, readMesh(raw);
  auto input = readMesh(obj);
  rasToLps(input);
  try {
    if (gNoPrepare) throw std::runtime_error("--no-prepare");
    auto out = prepareSurface(input).mesh;
    if (!cached.empty()) {
      auto node = vtkSmartPointer<ModelNode>::New();
      node->setPolyData(out);
      io::writeModel(*node, cached);
    }
    return prepared = true, out;
  } catch (const std::exception& e) {
    // Genus 1 or folded through itself: the raw triangles, welded (the OBJ
    // reader splits vertices by normal) and subdivided twice, so that the
    // few-mm rules have vertices to work with.
    std::fprintf(stderr, "%s: not prepared (%s); the raw mesh used, welded and subdivided\n", obj.c_str(), e.what());
    vtkNew<vtkCleanPolyData> weld;
    weld->SetInputData(input);
    weld->Update();
    vtkNew<vtkPolyData> faces; // welding turns slivers into lines, which the subdivision refuses
    faces->SetPoints(weld->GetOutput()->GetPoints());
    faces->SetPolys(weld->GetOutput()->GetPolys());
    vtkNew<vtkTriangleFilter> triangles;
    triangles->SetInputData(faces);
    vtkNew<vtkLinearSubdivisionFilter> subdivide;
    subdivide->SetInputConnection(triangles->GetOutputPort());
    subdivide->SetNumberOfSubdivisions(2);
    subdivide->Update();
    vtkSmartPointer<vtkPolyData> out = subdivide->GetOutput();
    if (!cached.empty()) {
      auto node = vtkSmartPointer<ModelNode>::New();
      node->setPolyData(out);
      io::writeModel(*node, cache + "/" + std::filesystem::path(obj).stem().string() + ".raw.vtk");
    }
    return prepared = false, out;
  }
}

std::vector<RealLiver> realLivers(const std::string& lits, const std::string& tsmcn, const std::string& cache,
                                  const std::string& set) {
  struct Source { std::string objDir, edgeDir, segDir, edgeExt, segExt; bool heldOut; };
  std::vector<Source> sources;
  if (set != "ircad") sources.push_back({lits + "/all_obj", lits + "/edges", lits + "/seg", ".edges", ".eseg", false});
  if (set != "lits")
    sources.push_back({tsmcn + "/3dircadb_obj", tsmcn + "/3dircadb_edges", tsmcn + "/3dircadb_eseg", ".edges", ".eseg", true});
  if (!cache.empty()) std::filesystem::create_directories(cache);
  std::vector<RealLiver> out;
  for (const Source& src : sources) {
    std::vector<std::filesystem::path> objs;
    for (const auto& e : std::filesystem::directory_iterator(src.objDir))
      if (e.path().extension() == ".obj") objs.push_back(e.path());
    std::sort(objs.begin(), objs.end());
    for (const auto& obj : objs) {
      RealLiver l;
      l.name = obj.stem().string(), l.heldOut = src.heldOut;
      try {
        Matrix3Xr raw = readObjVertices(obj.string());
        raw.col(0) *= -1.0, raw.col(1) *= -1.0; // RAS -> LPS
        const LabelledEdges edges = readMeshCnnEdges(src.edgeDir + "/" + l.name + src.edgeExt, src.segDir + "/" + l.name + src.segExt);
        l.ligament = lpsCurve(raw, edges, 2), l.ridge = lpsCurve(raw, edges, 3);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s; left out\n", l.name.c_str(), e.what());
        continue;
      }
      l.surface = preparedSurface(obj.string(), cache, l.prepared);
      l.reference = labelReferences(l);
      out.push_back(std::move(l));
    }
  }
  return out;
}

std::vector<std::pair<std::string, LandmarkTemplate>> templatesIn(const std::string& dir) {
  std::vector<std::pair<std::string, LandmarkTemplate>> out;
  for (const char* id : {"shape-model-11", "hepatectomy-11"}) {
    if (dir.empty()) out.emplace_back(id, *builtInLandmarkTemplate(id));
    else out.emplace_back(id, loadLandmarkTemplate(dir + "/" + id + ".landmarks.json"));
  }
  return out;
}

// Which template landmark is measured against which labelled reference.
const std::vector<std::tuple<std::string, std::string, std::string>> kRealTargets{
    {"shape-model-11", "1", "ridge-bottom"}, {"shape-model-11", "3", "notch"},
    {"hepatectomy-11", "2", "notch"}, {"hepatectomy-11", "1", "ligament-superior"}};

std::string summary(std::vector<double> v) {
  if (v.empty()) return "-";
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    const double x = f * double(v.size() - 1);
    const size_t i = size_t(x);
    return i + 1 < v.size() ? v[i] + (x - double(i)) * (v[i + 1] - v[i]) : v[i];
  };
  double mean = 0;
  for (double x : v) mean += x / double(v.size());
  char text[120];
  std::snprintf(text, sizeof text, "%5.1f [%5.1f-%5.1f] mean %5.1f (n=%zu)", q(0.5), q(0.25), q(0.75), mean, v.size());
  return text;
}

Eigen::Vector3d parseDirection(const char* text) {
  Eigen::Vector3d d;
  if (std::sscanf(text, "%lf,%lf,%lf", &d[0], &d[1], &d[2]) != 3) throw std::invalid_argument(std::string("bad direction ") + text);
  return d;
}

int realCase(int argc, char** argv) {
  const std::string lits = argv[2], tsmcn = argv[3];
  std::string cache, set = "all", oldDir, newDir;
  bool verbose = false;
  ProposalOptions options;
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--cache") cache = next();
    else if (a == "--frame") options.frame = proposalFrameFromString(next());
    else if (a == "--set") set = next();
    else if (a == "--old") oldDir = next();
    else if (a == "--new") newDir = next(); // rules to try without rebuilding (default: the built-in templates)
    else if (a == "--ridge-fraction") options.ridge.radiusFraction = std::atof(next());
    else if (a == "--epsilon") options.ridge.epsilon = std::atof(next());
    else if (a == "--quantile") options.ridge.sharpQuantile = std::atof(next());
    else if (a == "--max-posterior") options.ridge.maxPosterior = std::atof(next());
    else if (a == "--max-superior") options.ridge.maxSuperior = std::atof(next());
    else if (a == "--notch-window") options.notchWindow = std::atof(next());
    else if (a == "--left-end") options.ridge.leftEnd = parseDirection(next());
    else if (a == "--right-end") options.ridge.rightEnd = parseDirection(next());
    else if (a == "--verbose") verbose = true;
    else if (a == "--no-prepare") gNoPrepare = true;
    else throw std::invalid_argument("unknown option " + a);
  }
  const auto livers = realLivers(lits, tsmcn, cache, set);
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, LandmarkTemplate>>>> variants{{"new", templatesIn(newDir)}};
  if (!oldDir.empty()) variants.insert(variants.begin(), {"old", templatesIn(oldDir)});
  std::map<std::string, std::vector<double>> stats; // "<set> <variant> <what>" -> distances
  for (const RealLiver& l : livers) {
    const std::string setName = l.heldOut ? "3D-IRCADb" : "LiTS";
    for (const auto& [variant, templates] : variants) {
      std::map<std::string, std::vector<LandmarkProposal>> proposed;
      for (const auto& [id, t] : templates) proposed[id] = proposeLandmarks(l.surface, t, options);
      for (const auto& [id, label, ref] : kRealTargets) {
        const LandmarkProposal& p = proposed[id][size_t(std::stoi(label) - 1)];
        if (!p.valid()) continue;
        const double d = distance(p.point.position, l.reference.at(ref));
        stats[setName + " " + variant + " " + id + " " + label + " -> " + ref].push_back(d);
        if (verbose) std::printf("%-14s %s %s %-3s -> %-18s %6.1f mm %s\n", l.name.c_str(), variant.c_str(), id.c_str(),
                                 label.c_str(), ref.c_str(), d, p.note.c_str());
      }
    }
    // The traced ridge itself, in the frame the proposals use.
    const SurfaceFrame frame = surfaceFrame(l.surface, options.frame);
    const AnteriorRidge ridge = traceAnteriorRidge(l.surface, frame, options.ridge);
    if (ridge.path.empty()) {
      std::printf("%-14s no ridge traced\n", l.name.c_str());
      continue;
    }
    std::vector<Vec3> traced;
    for (int v : ridge.path) {
      Vec3 p;
      l.surface->GetPoint(v, p.data());
      traced.push_back(p);
    }
    const double right = distance(traced.front(), l.reference.at("ridge-right"));
    const double left = distance(traced.back(), l.reference.at("ridge-left"));
    double toLabelled = 0, labelledCovered = 0;
    for (const Vec3& p : traced) toLabelled += pointToPolyline(p, l.ridge) / double(traced.size());
    for (const Vec3& p : l.ridge) labelledCovered += (pointToPolyline(p, traced) < 10.0) / double(l.ridge.size());
    stats[setName + " ridge right end"].push_back(right);
    stats[setName + " ridge left end"].push_back(left);
    stats[setName + " ridge traced -> labelled mean"].push_back(toLabelled);
    stats[setName + " ridge labelled within 10 mm of traced (%)"].push_back(100 * labelledCovered);
    if (verbose)
      std::printf("%-14s ridge: %zu vertices, %.0f mm, ends %.1f / %.1f mm, traced->labelled %.1f mm, labelled covered %.0f %%%s\n",
                  l.name.c_str(), ridge.path.size(), ridge.arc.back(), right, left, toLabelled, 100 * labelledCovered,
                  l.prepared ? "" : " (raw mesh)");
  }
  std::printf("\nframe %s; median [IQR] mean (mm)\n", toString(options.frame).c_str());
  for (const auto& [k, v] : stats) std::printf("  %-62s %s\n", k.c_str(), summary(v).c_str());
  return 0;
}
} // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && !std::strcmp(argv[1], "--real")) return realCase(argc, argv);
  if (argc >= 3 && !std::strcmp(argv[1], "--learn-frame"))
    return learnFrameCase(frameLivers("-", argv[2], {}, false));
  if (argc >= 4 && !std::strcmp(argv[1], "--frames"))
    return framesCase(frameLivers(argv[2], argv[3], std::vector<std::string>(argv + 4, argv + argc)));
  ProposalOptions frameOption; // --tsmcn / --models DIR [FRAME]
  if (argc >= 4 && (!std::strcmp(argv[1], "--tsmcn") || !std::strcmp(argv[1], "--models")))
    frameOption.frame = proposalFrameFromString(argv[3]);
  if (argc >= 3 && !std::strcmp(argv[1], "--tsmcn")) return tsmcnCase(argv[2], frameOption);
  if (argc >= 3 && !std::strcmp(argv[1], "--models")) return modelsCase(argv[2], frameOption);
  int first = 1, last = 5;
  ProposalOptions options;
  std::vector<int> numbers;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--principal-axes")) options.frame = ProposalFrame::PrincipalAxes;
    else if (!std::strcmp(argv[i], "--shape-frame")) options.frame = ProposalFrame::Shape;
    else numbers.push_back(std::atoi(argv[i]));
  }
  if (numbers.size() > 0) first = numbers[0];
  if (numbers.size() > 1) last = numbers[1];
  // Names of the hepatectomy template that have a phantom counterpart.
  const std::map<std::string, std::string> alias{{"Gallbladder fossa", "Indentation of gallbladder"}};
  std::vector<double> all, seconds;
  std::map<std::string, std::vector<double>> per;
  for (int seed = first; seed <= last; ++seed) {
    const test::PhantomLiver liver = test::makePhantomLiver(seed);
    for (const char* id : {"shape-model-11", "hepatectomy-11"}) {
      const auto start = std::chrono::steady_clock::now();
      const auto proposals = proposeLandmarks(liver.surface, *builtInLandmarkTemplate(id), options);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      for (const auto& p : proposals) {
        auto name = alias.count(p.name) ? alias.at(p.name) : p.name;
        auto k = liver.known.find(name);
        if (k == liver.known.end() || !p.valid()) continue;
        const double d = distance(p.point.position, k->second);
        std::printf("seed %d %-15s %-3s %-28s %6.1f mm\n", seed, id, p.label.c_str(), p.name.c_str(), d);
        per[std::string(id) + " " + p.label + " " + p.name].push_back(d);
        if (std::string(id) == "shape-model-11") all.push_back(d);
      }
    }
    std::printf("seed %d: %lld vertices\n", seed, (long long)liver.surface->GetNumberOfPoints());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
  };
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / v.size();
  };
  std::printf("\nper landmark over seeds %d-%d: mean / median / max (mm)\n", first, last);
  for (const auto& [k, v] : per)
    std::printf("  %-50s %6.1f %6.1f %6.1f\n", k.c_str(), mean(v), median(v), *std::max_element(v.begin(), v.end()));
  std::printf("shape-model-11, all known landmarks: mean %.1f mm, median %.1f mm (n = %zu)\n", mean(all), median(all), all.size());
  std::printf("proposal time per template: median %.3f s\n", median(seconds));
  return 0;
}
