// Accuracy and speed of the automatic landmark proposal on phantom livers
// (docs/landmarks.md): for each seed, the phantom's 12k-vertex liver surface,
// both built-in templates proposed, distances to the anatomical points known
// from the phantom's organ map (tests/core/landmarks/PhantomLiver.h).
//   landmark_proposal_bench [first_seed=1] [last_seed=5] [--principal-axes]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <vector>

#include "core/landmarks/PhantomLiver.h"
#include "landmarks/LandmarkProposal.h"

using namespace hepatica;

int main(int argc, char** argv) {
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
        const Vec3& a = p.point.position;
        const Vec3& b = k->second;
        const double d = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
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
