// Cancel latency of the liver segmentation on the 512 x 512 x 200 phantom
// (0.7 x 0.7 x 1.5 mm, noise 15 HU, seed 1), best preset, 2 threads: for each
// long stage, Cancel is pressed 30 % into the stage (its duration measured by
// a first, uncancelled run) and the time until segmentLiver throws Cancelled
// is measured; median of 5 per stage (docs/segmentation.md, "Cancel latency").
// Run: ./bin/cancel_latency_bench [runs] [stage] [3d|2d] [fraction]   (stage: only that one, e.g. "graph cut",
// or "all"; "graph cut: max-flow" = the 3D cut's max-flow alone; 3d: the 3D 6-neighbour graph cut instead of the best preset's 2D one; fraction: when to press,
// default 0.3 of the stage)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "BenchStats.h"
#include "phantom/AbdominalPhantom.h"
#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"

using namespace hepatica;
using Clock = std::chrono::steady_clock;
using hepatica::bench::median;

namespace {

// The 3D cut's message for its single max-flow (LiverGraphCut), timed as a stage of its own.
const char* const kMaxFlow = "graph cut: max-flow";

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// Presses Cancel `delay` after the stage named `stage` began; returns the
// time from the press to Cancelled arriving (ms), or -1 when the run ended
// before the press.
double cancelLatency(const Volume<float>& ct, const ImageGeometry& g, const std::vector<Vec3>& seeds,
                     const LiverSegmentationParameters& params, const std::string& stage, Clock::duration delay) {
  std::mutex m;
  bool started = false;
  Clock::time_point stageStart, pressed;
  std::atomic<bool> done{false}, didPress{false};
  Progress progress([&](double, const std::string& message) {
    std::lock_guard<std::mutex> lock(m);
    if (!started && message == stage) started = true, stageStart = Clock::now();
  });
  std::thread watcher([&] {
    while (!done) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      std::lock_guard<std::mutex> lock(m);
      if (started && Clock::now() - stageStart >= delay) {
        pressed = Clock::now();
        didPress = true;
        progress.cancel();
        return;
      }
    }
  });
  Clock::time_point end;
  try {
    segmentLiver(ct, g, seeds, params, progress);
    end = Clock::now();
  } catch (const Cancelled&) {
    end = Clock::now();
  }
  done = true;
  watcher.join();
  return didPress ? ms(end - pressed) : -1;
}

} // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  PhantomOptions o;
  o.seed = 1;
  o.noiseSigma = 15;
  o.size = {512, 512, 200};
  o.spacing = {0.7, 0.7, 1.5};
  const Phantom ph = generatePhantom(o);
  const Volume<float> ct = volumeFromNode(*ph.ct);
  const ImageGeometry g = ph.ct->geometry();

  LiverSegmentationParameters params = LiverSegmentationParameters::best();
  if (argc > 3 && std::string(argv[3]) == "3d") {
    params.graphCut.mode = GraphCutMode::Volume3D;
    params.graphCut.neighbourhood = 6;
  }
  const bool oneStage = argc > 2 && std::string(argv[2]) != "all";
  const double pressAt = argc > 4 ? std::atof(argv[4]) : 0.3;
  // The uncancelled run also times the 3D cut's max-flow: from its message to the next one.
  std::string lastMessage;
  Clock::time_point flowStart{}, flowEnd{};
  Progress timing([&](double, const std::string& message) {
    if (message == lastMessage) return;
    if (lastMessage == kMaxFlow) flowEnd = Clock::now();
    if (message == kMaxFlow) flowStart = Clock::now();
    lastMessage = message;
  });
  const LiverSegmentationResult full = segmentLiver(ct, g, ph.seeds, params, timing);
  std::map<std::string, double> seconds;
  for (const auto& t : full.timings) seconds[t.stage] += t.seconds;
  if (flowEnd > flowStart && flowStart != Clock::time_point{})
    seconds[kMaxFlow] = std::chrono::duration<double>(flowEnd - flowStart).count();
  std::printf("uncancelled run: %.2f s\n", full.totalSeconds());
  std::printf("| stage | stage time (ms) | cancel %.0f %% in: latency, median of %d (ms) | all runs (ms) |\n",
              100 * pressAt, runs);
  std::printf("|---|---|---|---|\n");
  for (const std::string stage : {"volume of interest", "seed probability", "relaxation labeling", "anisotropy",
                                  "graph cut", kMaxFlow, "post-processing", "surface"}) {
    if (!seconds.count(stage) || (oneStage && stage != argv[2])) continue;
    const auto delay =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(pressAt * seconds[stage]));
    std::vector<double> lat;
    std::string all;
    for (int r = 0; r < runs; ++r) {
      const double l = cancelLatency(ct, g, ph.seeds, params, stage, delay);
      if (l >= 0) lat.push_back(l);
      all += (all.empty() ? "" : ", ") + (l >= 0 ? std::to_string(int(l + 0.5)) : std::string("ended first"));
    }
    std::printf("| %s | %.0f | %.0f | %s |\n", stage.c_str(), 1000 * seconds[stage], median(lat), all.c_str());
    std::fflush(stdout);
  }
  return 0;
}
