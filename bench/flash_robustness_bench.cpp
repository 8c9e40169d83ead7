// FLASH robustness (docs/mapping.md "Session 5: FLASH robustness"): runs
// flashMap on many inputs and counts failures, landmark mismatch, angle
// distortion and CPU time per case.
//
//   flash_robustness_bench --cases DIR [--gamma 10]   (case files written by
//       tsmcn_projection_bench --dump-flash DIR: real liver pairs)
//   flash_robustness_bench --generated [--vertices 10000]   (30 generated cases:
//       a liver-like blob onto its twisted copy, twist 0.004-0.024 rad/mm,
//       6 or 11 landmarks, gamma 1 / 10 / 100)
//   [--filter SUBSTRING] [--no-local-repair] [--flow-soft] [--csv FILE]
//   [--strict] (closestFoldFree off: the maps that fold are counted as folded)
//   [--no-relax] (relaxFlow off: the flow's maps as they arrive)
//   [--no-leave-out] (leaveOutCrossed off: the closest flow, as in session 6)
//   [--no-coarse] (coarseToFine off: the whole-sphere loop where the local repair fails, as in session 7)
#include <algorithm>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "FlashCaseFile.h"
#include "core/mapping/MappingTestMeshes.h"
#include "mapping/FlashMap.h"
#include "mapping/MapQuality.h"
#include "mapping/SphericalConformalMap.h"

namespace fs = std::filesystem;
using namespace hepatica;

namespace {

double processCpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

struct Options {
  std::string cases, filter, csv;
  bool generated = false, localRepair = true, flowSoft = false, strict = false, relax = true, leaveOut = true, coarse = true;
  int vertices = 10000;
  double gamma = 10.0;
};

struct Outcome {
  std::string name, status = "ok", message;
  double gamma = 0, mismatchPerEdge = 0, angleMean = 0, cpu = 0;
  int landmarks = 0, flips = 0, patches = 0, iterations = 0, delaunayFaces = 0, delaunayInverted = 0, unmet = 0, released = 0,
      leftOut = 0;
  double unmetMaxDeg = 0, relaxBefore = 0, relaxAfter = 0;
  bool wholeSphere = false;
};

// The landmarks' spherical Delaunay triangles (faces of their convex hull;
// a Möbius transform keeps them and their orientation) and how many of them
// the targets turn over (seen from outside): a turned-over triangle means
// the landmarks do not lie in the same order on both spheres.
std::pair<int, int> delaunayInversions(const bench::FlashCase& c) {
  const int k = int(c.landmarks.size());
  std::vector<Eigen::Vector3d> P, T;
  for (int i = 0; i < k; ++i) P.push_back(c.sphere.row(c.landmarks[size_t(i)]).normalized()), T.push_back(c.targets.row(i).normalized());
  int faces = 0, inverted = 0;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b)
      for (int d = b + 1; d < k; ++d) {
        const Eigen::Vector3d n = (P[b] - P[a]).cross(P[d] - P[a]);
        int above = 0, below = 0;
        for (int q = 0; q < k; ++q)
          if (q != a && q != b && q != d) (n.dot(P[q] - P[a]) > 0 ? above : below)++;
        if (above > 0 && below > 0) continue;
        ++faces;
        const double sp = n.dot(P[a] + P[b] + P[d]);
        const double st = (T[b] - T[a]).cross(T[d] - T[a]).dot(T[a] + T[b] + T[d]);
        inverted += sp * st < 0;
      }
  return {faces, inverted};
}

Outcome runCase(const bench::FlashCase& c, double gamma, const Options& opt) {
  Outcome out;
  out.name = c.name, out.gamma = gamma, out.landmarks = int(c.landmarks.size());
  FlashOptions o;
  o.gamma = gamma;
  o.localRepair = opt.localRepair;
  o.flowSoftLandmarks = opt.flowSoft;
  o.closestFoldFree = !opt.strict;
  o.relaxFlow = opt.relax;
  o.leaveOutCrossed = opt.leaveOut;
  o.coarseToFine = opt.coarse;
  o.requireBijective = false;
  const auto [faces, inverted] = delaunayInversions(c);
  out.delaunayFaces = faces, out.delaunayInverted = inverted;
  const double t0 = processCpuSeconds();
  try {
    const FlashResult r = flashMap(c.mesh, c.sphere, c.landmarks, c.targets, o);
    out.cpu = processCpuSeconds() - t0;
    out.flips = r.flippedTriangles;
    out.mismatchPerEdge = r.after.mean / r.after.meanEdgeLength;
    out.angleMean = evaluateMap(c.mesh, r.sphere).angleDistortionMean;
    out.patches = r.patches, out.iterations = r.iterations;
    out.unmet = int(r.unmetLandmarks.size()), out.released = r.flowReleased, out.leftOut = int(r.leftOutLandmarks.size());
    for (const UnmetLandmark& u : r.unmetLandmarks) out.unmetMaxDeg = std::max(out.unmetMaxDeg, 2.0 * std::asin(std::min(1.0, 0.5 * u.distance)) * 180.0 / M_PI);
    out.relaxBefore = r.relaxedAngleBefore, out.relaxAfter = r.relaxedAngleAfter;
    for (const std::string& n : r.notes) {
      if (n.find("bijectivity loop on the whole sphere") != std::string::npos) out.wholeSphere = true;
      if (n.find("refused") == std::string::npos) out.message += n + "; ";
    }
    if (r.flippedTriangles > 0) out.status = "folded";
    else if (r.closestFoldFree) out.status = "closest";
    else if (!(out.mismatchPerEdge < 0.01)) out.status = "mismatch";
  } catch (const std::invalid_argument& e) {
    out.cpu = processCpuSeconds() - t0, out.status = "refused", out.message = e.what();
  } catch (const std::exception& e) {
    out.cpu = processCpuSeconds() - t0, out.status = "error", out.message = e.what();
  }
  return out;
}

// The mapping bench's twisted target (bench/mapping_bench.cpp flash) with a
// given twist; landmarks: extreme vertices along 6 or 11 directions.
std::vector<std::pair<bench::FlashCase, double>> generatedCases(int vertices) {
  const TriMesh source = test::liverLike(test::icosphereFrequency(vertices));
  const Matrix3Xr s1 = sphericalConformalMap(source).sphere;
  const double dirs[11][3] = {{1, 0, 0},     {-1, 0, 0},        {0, 1, 0},      {0, -1, 0},
                              {0.5, 0.5, 0.7}, {-0.3, 0.4, -0.8}, {0, 0, 1},      {0, 0, -1},
                              {0.7, -0.7, 0.2}, {-0.6, -0.5, 0.6}, {0.4, 0.6, -0.7}};
  std::vector<std::pair<bench::FlashCase, double>> out;
  for (double twist : {0.004, 0.008, 0.012, 0.016, 0.024}) {
    TriMesh target = source;
    for (Eigen::Index i = 0; i < target.V.rows(); ++i) {
      const double x = target.V(i, 0), y = target.V(i, 1), z = target.V(i, 2), a = twist * x;
      target.V.row(i) << 1.1 * x, std::cos(a) * y - std::sin(a) * z, std::sin(a) * y + std::cos(a) * z;
    }
    const Matrix3Xr s2 = sphericalConformalMap(target).sphere;
    for (int count : {6, 11}) {
      bench::FlashCase c;
      c.mesh = source, c.sphere = s1;
      c.targets.resize(count, 3);
      for (int k = 0; k < count; ++k) {
        Eigen::Index a, b;
        const Eigen::Vector3d d = Eigen::Vector3d(dirs[k][0], dirs[k][1], dirs[k][2]).normalized();
        (source.V * d).maxCoeff(&a);
        (target.V * d).maxCoeff(&b);
        c.landmarks.push_back(int(a));
        c.targets.row(k) = s2.row(b);
      }
      for (double gamma : {1.0, 10.0, 100.0}) {
        c.name = "twist" + std::to_string(twist).substr(0, 5) + "_lm" + std::to_string(count) + "_g" +
                 std::to_string(int(gamma));
        out.emplace_back(c, gamma);
      }
    }
  }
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
    if (a == "--cases") o.cases = next();
    else if (a == "--generated") o.generated = true;
    else if (a == "--vertices") o.vertices = std::stoi(next());
    else if (a == "--gamma") o.gamma = std::stod(next());
    else if (a == "--filter") o.filter = next();
    else if (a == "--csv") o.csv = next();
    else if (a == "--no-local-repair") o.localRepair = false;
    else if (a == "--flow-soft") o.flowSoft = true;
    else if (a == "--strict") o.strict = true;
    else if (a == "--no-relax") o.relax = false;
    else if (a == "--no-leave-out") o.leaveOut = false;
    else if (a == "--no-coarse") o.coarse = false;
    else throw std::invalid_argument("unknown option " + a);
  }
  if (o.cases.empty() && !o.generated) throw std::invalid_argument("--cases DIR or --generated is required");
  return o;
}

int run(const Options& o) {
  std::vector<Outcome> all;
  auto report = [&](const Outcome& r) {
    std::printf("%-52s inv=%d/%-2d %-9s g=%-5g lm=%-2d flips=%-4d mism/edge=%-9.2e unmet=%d (max %.1f deg, released %d, left out %d) angle=%-6.3f "
                "relax=%.2f->%.2f cpu=%-7.3f patches=%-3d it=%-3d %s %s\n",
                fs::path(r.name).filename().string().c_str(), r.delaunayInverted, r.delaunayFaces, r.status.c_str(), r.gamma, r.landmarks, r.flips,
                r.mismatchPerEdge, r.unmet, r.unmetMaxDeg, r.released, r.leftOut, r.angleMean, r.relaxBefore, r.relaxAfter, r.cpu, r.patches,
                r.iterations, r.wholeSphere ? "[whole sphere]" : "",
                r.message.substr(0, 700).c_str());
    std::fflush(stdout);
    all.push_back(r);
  };
  if (o.generated)
    for (const auto& [c, gamma] : generatedCases(o.vertices))
      if (o.filter.empty() || c.name.find(o.filter) != std::string::npos) report(runCase(c, gamma, o));
  if (!o.cases.empty()) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(o.cases))
      if (e.path().extension() == ".txt" && (o.filter.empty() || e.path().filename().string().find(o.filter) != std::string::npos))
        files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const std::string& f : files) report(runCase(bench::readFlashCase(f), o.gamma, o));
  }
  std::map<std::string, int> counts;
  std::vector<double> cpu;
  int whole = 0;
  for (const Outcome& r : all) ++counts[r.status], cpu.push_back(r.cpu), whole += r.wholeSphere;
  std::sort(cpu.begin(), cpu.end());
  std::printf("cases %zu:", all.size());
  for (const auto& [s, n] : counts) std::printf(" %s %d", s.c_str(), n);
  std::printf("; whole-sphere fallback %d; cpu median %.3f s, max %.3f s\n", whole, cpu.empty() ? 0 : cpu[cpu.size() / 2],
              cpu.empty() ? 0 : cpu.back());
  if (!o.csv.empty()) {
    std::ofstream f(o.csv);
    f << "case,status,gamma,landmarks,flips,mismatch_per_edge,angle_mean_deg,cpu_s,patches,iterations,whole_sphere,unmet,"
         "unmet_max_deg,released,relax_before_deg,relax_after_deg,left_out\n";
    for (const Outcome& r : all)
      f << fs::path(r.name).filename().string() << ',' << r.status << ',' << r.gamma << ',' << r.landmarks << ',' << r.flips
        << ',' << r.mismatchPerEdge << ',' << r.angleMean << ',' << r.cpu << ',' << r.patches << ',' << r.iterations << ','
        << r.wholeSphere << ',' << r.unmet << ',' << r.unmetMaxDeg << ',' << r.released << ',' << r.relaxBefore << ','
        << r.relaxAfter << ',' << r.leftOut << '\n';
  }
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flash_robustness_bench: %s\n", e.what());
    return 2;
  }
}
