// Accuracy and speed of the automatic landmark proposal on phantom livers
// (docs/landmarks.md): for each seed, the phantom's 12k-vertex liver surface,
// both built-in templates proposed, distances to the anatomical points known
// from the phantom's organ map (tests/core/landmarks/PhantomLiver.h).
//   landmark_proposal_bench [first_seed=1] [last_seed=5] [--principal-axes]
//   landmark_proposal_bench --models DIR   (sksurgery-liver/patient_liver_models:
//     reference points from the gallbladder and portal vein models beside the liver)
//   landmark_proposal_bench --tsmcn DIR    (tsmcn-liver-meshes: reference for "Falciform
//     ligament" = the labelled ligament vertex closest to a labelled ridge vertex;
//     the meshes have y growing anteriorly, so x and y are negated (RAS -> LPS))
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
#include <vector>

#include "core/landmarks/PhantomLiver.h"
#include <vtkPoints.h>

#include "io/ModelIO.h"
#include "landmarks/LandmarkProposal.h"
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
    const SurfaceFrame f = surfaceFrame(liver, false);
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

} // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && !std::strcmp(argv[1], "--tsmcn")) return tsmcnCase(argv[2], {});
  if (argc >= 3 && !std::strcmp(argv[1], "--models")) return modelsCase(argv[2], {});
  int first = 1, last = 5;
  ProposalOptions options;
  std::vector<int> numbers;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--principal-axes")) options.principalAxes = true;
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
