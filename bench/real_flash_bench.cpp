// FLASH on real liver pairs with corresponding landmarks (docs/mapping.md
// "Session 8: FLASH on real pairs at 50k and 200k"). The tsmcn livers carry
// expert-labelled falciform ligament and ridge curves; points at equal
// arc-length fractions of two livers' curves correspond. Each liver is
// prepared (repair, remeshing to N vertices, conformal map; the tsmcn bench's
// prepareLabelledLiver) and each pair A -> B mapped with FLASH at gamma 10:
// A's conformal sphere, A's curve points, B's sphere at B's curve points.
//
//   real_flash_bench --data ../shared/data/tsmcn-liver-meshes --out DIR
//       [--pairs 5] [--vertices 12000,50000] [--big 200000] [--big-pairs 1]
//       [--sets curves-10,curves+extremal-16] [--repeat 3] [--filter SUBSTRING]
//       [--csv FILE] [--no-coarse] (FlashOptions::coarseToFine off) [--coarse-first] (FlashOptions::coarseFirst)
//       [--pair A:B] (prepare this pair too, e.g. 3Dircadb-18:LiTS-0, whichever livers lie between them)
//
// Prepared pairs are written to DIR/cases as FLASH case files
// (FlashCaseFile.h) and read from there on the next run, so only the first
// run pays the preparation. Time: process CPU (every thread) and wall per
// FLASH, the median of --repeat runs; the load average is printed with it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "BenchStats.h"
#include "FlashCaseFile.h"
#include "TsmcnData.h"
#include "mapping/FlashMap.h"
#include "mapping/MapQuality.h"
#include "resection/LabelledLiverPreparation.h"
#include "resection/projection/MeanShapeAtlas.h"

namespace fs = std::filesystem;
using namespace hepatica;

namespace {

using bench::LiverFiles;
using bench::naturalKey;
using bench::TempFolder;
using bench::unpackTsmcnTarballs;

constexpr int kLigament = 2, kRidge = 3; // TSMCN edge labels

struct Options {
  std::string data, out, filter, csv;
  int pairs = 5, bigPairs = 1, repeat = 3, big = 200000;
  std::vector<int> vertices{12000, 50000};
  std::vector<std::string> sets{"curves-10", "curves+extremal-16"};
  std::vector<std::pair<std::string, std::string>> extraPairs; // --pair A:B
  bool coarse = true, coarseFirst = false;
};

double processCpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string one;
  f >> one;
  return one;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// ---------------------------------------------------------------- livers

/// The 3D-IRCADb livers of the folder (their OBJ, edges and labels lie there
/// unpacked); LiTS livers would need the tarballs and are not used.
std::vector<LiverFiles> ircadLivers(const fs::path& data) {
  std::vector<LiverFiles> out;
  for (const auto& e : fs::directory_iterator(data / "3dircadb_obj")) {
    if (e.path().extension() != ".obj") continue;
    const std::string name = e.path().stem().string();
    LiverFiles f{name, e.path().string(), (data / "3dircadb_edges" / (name + ".edges")).string(),
                 (data / "3dircadb_eseg" / (name + ".eseg")).string()};
    if (fs::exists(f.edges) && fs::exists(f.eseg)) out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const LiverFiles& a, const LiverFiles& b) { return naturalKey(a.name) < naturalKey(b.name); });
  return out;
}

/// The labelled livers of the LiTS tarball, unpacked into `tmp`.
std::vector<LiverFiles> litsLivers(const fs::path& data, const fs::path& tmp) {
  unpackTsmcnTarballs(data, tmp);
  std::vector<LiverFiles> out;
  for (const auto& e : fs::directory_iterator(tmp / "all_obj")) {
    const std::string name = e.path().stem().string();
    if (e.path().extension() != ".obj" || name.rfind("LiTS-", 0) != 0) continue;
    LiverFiles f{name, e.path().string(), (tmp / "edges" / (name + ".edges")).string(), (tmp / "seg" / (name + ".eseg")).string()};
    if (fs::exists(f.edges) && fs::exists(f.eseg)) out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const LiverFiles& a, const LiverFiles& b) { return naturalKey(a.name) < naturalKey(b.name); });
  return out;
}

struct Liver {
  std::string name;
  MappedLiver mapped;
  std::vector<int> onCurve[2]; // 5 points along the ligament (from its superior end) and the ridge (from its -L end)
  std::vector<int> extremal;   // the vertices farthest along -L, +L, -P, +P, -S, +S
};

double dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

int closestVertex(const TriMesh& m, const Vec3& p) {
  Eigen::Index best = 0;
  (m.V.rowwise() - Eigen::RowVector3d(p[0], p[1], p[2])).rowwise().squaredNorm().minCoeff(&best);
  return int(best);
}

/// Points at arc-length fractions 0, 1/4, 1/2, 3/4, 1 of the curve, run in a
/// direction both livers agree on: the ligament from its superior (+S) end,
/// the ridge from its -L end (the labelled edges carry no direction).
std::vector<int> alongCurve(const TriMesh& m, std::vector<Vec3> p, int curve) {
  const int axis = curve == 0 ? 2 : 0;
  const bool startHigh = curve == 0;
  if ((p.front()[axis] < p.back()[axis]) == startHigh) std::reverse(p.begin(), p.end());
  std::vector<double> s{0};
  for (size_t i = 1; i < p.size(); ++i) s.push_back(s.back() + dist(p[i - 1], p[i]));
  std::vector<int> out;
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const size_t i = size_t(std::lower_bound(s.begin(), s.end(), f * s.back()) - s.begin());
    out.push_back(closestVertex(m, p[std::min(i, p.size() - 1)]));
  }
  return out;
}

std::vector<int> extremalVertices(const TriMesh& m) {
  std::vector<int> out;
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) {
      Eigen::Index best = 0;
      (m.V * (sign * Eigen::Vector3d::Unit(axis))).maxCoeff(&best);
      out.push_back(int(best));
    }
  return out;
}

std::optional<Liver> prepare(const LiverFiles& f, int vertices) {
  LabelledLiverOptions o;
  o.vertices = vertices;
  o.vertexFactors = {1.0, 1.05, 0.95}; // stay near the size being measured
  try {
    const LabelledLiver prepared = prepareLabelledLiver(f.obj, f.edges, f.eseg, {{kLigament, "ligament"}, {kRidge, "ridge"}}, o);
    Liver l;
    l.name = f.name;
    l.mapped = prepared.mapped;
    for (int c = 0; c < 2; ++c) l.onCurve[c] = alongCurve(l.mapped.mesh, prepared.curves[size_t(c)].curve.points, c);
    l.extremal = extremalVertices(l.mapped.mesh);
    return l;
  } catch (const LiverPreparationRefused& e) {
    std::fprintf(stderr, "%s: %s\n", f.name.c_str(), e.what());
    return std::nullopt;
  }
}

std::vector<int> landmarkSet(const Liver& l, const std::string& set) {
  std::vector<int> out = l.onCurve[0];
  out.insert(out.end(), l.onCurve[1].begin(), l.onCurve[1].end());
  if (set == "curves+extremal-16") out.insert(out.end(), l.extremal.begin(), l.extremal.end());
  else if (set != "curves-10") throw std::invalid_argument("unknown set " + set + " (curves-10, curves+extremal-16)");
  return out;
}

std::string caseName(const std::string& a, const std::string& b, const std::string& set, int vertices) {
  return a + "__" + b + "__" + set + "__" + std::to_string(vertices) + ".txt";
}

/// Case files for `pairs` consecutive pairs of livers that prepare at
/// `vertices` (1 -> 2, 3 -> 4, ...), written to `dir`; the names of the files.
std::vector<std::string> preparePairs(const std::vector<LiverFiles>& livers, int vertices, int pairs, const Options& o,
                                      const fs::path& dir) {
  std::vector<std::string> files;
  std::optional<Liver> pending;
  for (const LiverFiles& f : livers) {
    if (int(files.size()) >= pairs * int(o.sets.size())) break;
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<Liver> l = prepare(f, vertices);
    if (!l) continue;
    std::fprintf(stderr, "%s prepared at %d vertices (%.1f s)\n", f.name.c_str(), l->mapped.mesh.vertexCount(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!pending) {
      pending = std::move(l);
      continue;
    }
    for (const std::string& set : o.sets) {
      std::vector<int> la = landmarkSet(*pending, set), lb = landmarkSet(*l, set);
      dropRepeatedLandmarks({&la, &lb});
      Matrix3Xr targets(Eigen::Index(lb.size()), 3);
      for (size_t i = 0; i < lb.size(); ++i) targets.row(Eigen::Index(i)) = l->mapped.sphere.row(lb[i]);
      const fs::path path = dir / caseName(pending->name, l->name, set, vertices);
      bench::writeFlashCase(path.string(), pending->mapped.mesh, pending->mapped.sphere, la, targets);
      files.push_back(path.string());
    }
    pending.reset();
  }
  return files;
}

// ---------------------------------------------------------------- FLASH

struct Outcome {
  std::string name, status = "ok", notes;
  int vertices = 0, landmarks = 0, flips = 0, unmet = 0, patches = 0, largestPatch = 0;
  double cpu = 0, wall = 0, mismatchPerEdge = 0, angleMean = 0, angleSd = 0;
  double digest = 0; // of the map, to tell identical maps from merely close ones
  bool wholeSphere = false, coarse = false;
  std::map<std::string, double> stages;
};

Outcome runCase(const bench::FlashCase& c, const Options& opt) {
  Outcome out;
  out.name = fs::path(c.name).filename().string();
  out.vertices = c.mesh.vertexCount(), out.landmarks = int(c.landmarks.size());
  FlashOptions o;
  o.requireBijective = false;
  o.coarseToFine = opt.coarse;
  o.coarseFirst = opt.coarseFirst;
  std::vector<double> cpu, wall;
  FlashResult r;
  try {
    for (int k = 0; k < opt.repeat; ++k) {
      const double c0 = processCpuSeconds();
      const auto w0 = std::chrono::steady_clock::now();
      r = flashMap(c.mesh, c.sphere, c.landmarks, c.targets, o);
      cpu.push_back(processCpuSeconds() - c0);
      wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
    }
  } catch (const std::exception& e) {
    out.status = "error", out.notes = e.what();
    return out;
  }
  out.cpu = bench::median(cpu), out.wall = bench::median(wall);
  const MapQuality q = evaluateMap(c.mesh, r.sphere);
  out.angleMean = q.angleDistortionMean, out.angleSd = q.angleDistortionSd;
  for (Eigen::Index v = 0; v < r.sphere.rows(); ++v)
    out.digest += (1 + v % 7) * (r.sphere(v, 0) + std::sqrt(2.0) * r.sphere(v, 1) + std::sqrt(3.0) * r.sphere(v, 2));
  out.flips = r.flippedTriangles;
  out.mismatchPerEdge = r.after.mean / r.after.meanEdgeLength;
  out.unmet = int(r.unmetLandmarks.size());
  out.patches = r.patches, out.largestPatch = r.largestPatch;
  for (const auto& [name, s] : r.stageCpuSeconds) out.stages[name] += s;
  for (const std::string& n : r.notes) {
    if (n.find("bijectivity loop on the whole sphere") != std::string::npos) out.wholeSphere = true;
    if (n.find("coarse-to-fine repair on") != std::string::npos) out.coarse = true;
    out.notes += n + "; ";
  }
  if (r.flippedTriangles > 0) out.status = "folded";
  else if (r.closestFoldFree) out.status = "closest";
  else if (!(out.mismatchPerEdge < 0.01)) out.status = "mismatch";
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
    else if (a == "--vertices") {
      o.vertices.clear();
      for (const std::string& v : split(next())) o.vertices.push_back(std::stoi(v));
    } else if (a == "--big") o.big = std::stoi(next());
    else if (a == "--big-pairs") o.bigPairs = std::stoi(next());
    else if (a == "--sets") o.sets = split(next());
    else if (a == "--repeat") o.repeat = std::max(1, std::stoi(next()));
    else if (a == "--filter") o.filter = next();
    else if (a == "--csv") o.csv = next();
    else if (a == "--no-coarse") o.coarse = false;
    else if (a == "--coarse-first") o.coarseFirst = true;
    else if (a == "--pair") {
      const std::string v = next();
      const size_t colon = v.find(':');
      if (colon == std::string::npos) throw std::invalid_argument("--pair " + v + ": expected SOURCE:TARGET");
      o.extraPairs.emplace_back(v.substr(0, colon), v.substr(colon + 1));
    }
    else throw std::invalid_argument("unknown option " + a);
  }
  if (o.out.empty()) throw std::invalid_argument("--out DIR is required");
  return o;
}

int run(const Options& o) {
  const fs::path cases = fs::path(o.out) / "cases";
  fs::create_directories(cases);
  // Prepare what is not cached yet (3D-IRCADb first, then LiTS when more livers are needed).
  auto cached = [&](int vertices) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(cases))
      n += e.path().string().find("__" + std::to_string(vertices) + ".txt") != std::string::npos;
    return n;
  };
  std::vector<std::pair<int, int>> sizes; // vertices, pairs
  for (int v : o.vertices) sizes.emplace_back(v, o.pairs);
  if (o.big > 0 && o.bigPairs > 0) sizes.emplace_back(o.big, o.bigPairs);
  std::optional<TempFolder> tmp;
  std::vector<LiverFiles> livers;
  auto loadLivers = [&] {
    if (!livers.empty()) return;
    if (o.data.empty()) throw std::invalid_argument("--data DIR is needed to prepare the livers");
    livers = ircadLivers(o.data);
    tmp.emplace("real-flash");
    for (const LiverFiles& f : litsLivers(o.data, tmp->path())) livers.push_back(f);
  };
  for (const auto& [vertices, pairs] : sizes) {
    if (cached(vertices) >= pairs * int(o.sets.size())) continue;
    loadLivers();
    preparePairs(livers, vertices, pairs, o, cases);
  }
  // --pair A:B: that pair at every size, when not cached yet.
  for (const auto& [a, b] : o.extraPairs)
    for (const auto& [vertices, pairs] : sizes) {
      if (fs::exists(cases / caseName(a, b, o.sets.front(), vertices))) continue;
      loadLivers();
      std::vector<LiverFiles> two;
      for (const std::string& name : {a, b})
        for (const LiverFiles& f : livers)
          if (f.name == name) two.push_back(f);
      if (two.size() != 2) throw std::invalid_argument("--pair " + a + ":" + b + ": no such labelled livers");
      if (preparePairs(two, vertices, 1, o, cases).empty())
        throw std::invalid_argument("--pair " + a + ":" + b + ": one of them does not prepare at " + std::to_string(vertices));
    }
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(cases))
    if (e.path().extension() == ".txt" && (o.filter.empty() || e.path().filename().string().find(o.filter) != std::string::npos))
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<Outcome> all;
  for (const std::string& f : files) {
    const bench::FlashCase c = bench::readFlashCase(f);
    const std::string load = loadAverage();
    const Outcome r = runCase(c, o);
    std::printf("%-52s n=%-6d lm=%-2d %-8s flips=%-3d unmet=%-2d mism/edge=%-8.2e angle=%.3f (sd %.3f) cpu=%.3f wall=%.3f s "
                "load=%s patches=%d (largest %d)%s%s\n  stages:",
                r.name.c_str(), r.vertices, r.landmarks, r.status.c_str(), r.flips, r.unmet, r.mismatchPerEdge, r.angleMean,
                r.angleSd, r.cpu, r.wall, load.c_str(), r.patches, r.largestPatch, r.wholeSphere ? " [whole sphere]" : "",
                r.coarse ? " [coarse-to-fine]" : "");
    for (const auto& [name, s] : r.stages) std::printf(" %s %.3f", name.c_str(), s);
    std::printf("\n  digest %.17g\n  notes: %s\n", r.digest, r.notes.substr(0, 600).c_str());
    std::fflush(stdout);
    all.push_back(r);
  }
  if (!o.csv.empty()) {
    std::ofstream f(o.csv);
    f << "case,vertices,landmarks,status,flips,unmet,mismatch_per_edge,angle_mean_deg,angle_sd_deg,cpu_s,wall_s,patches,"
         "largest_patch,whole_sphere,coarse_to_fine,digest\n";
    for (const Outcome& r : all)
      f << r.name << ',' << r.vertices << ',' << r.landmarks << ',' << r.status << ',' << r.flips << ',' << r.unmet << ','
        << r.mismatchPerEdge << ',' << r.angleMean << ',' << r.angleSd << ',' << r.cpu << ',' << r.wall << ',' << r.patches
        << ',' << r.largestPatch << ',' << r.wholeSphere << ',' << r.coarse << ',' << std::setprecision(17) << r.digest
        << std::setprecision(6) << '\n';
  }
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "real_flash_bench: %s\n", e.what());
    return 2;
  }
}
