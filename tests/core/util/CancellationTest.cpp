// Cancellation inside the long stages of the liver segmentation: a Progress
// whose callback cancels after N reports stops the stage with Cancelled
// before it has processed all its slices. Every stage reports once per
// slice it finishes, so the reports count the slices processed.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "segmentation/AnatomicalPostProcessing.h"
#include "segmentation/BoundaryRefinement.h"
#include "segmentation/LiverGraphCut.h"
#include "segmentation/LiverSegmentationPipeline.h"
#include "segmentation/LocalAnisotropy.h"
#include "segmentation/MultiSliceRelaxationLabeling.h"
#include "segmentation/SeedProbabilityModel.h"
#include "util/AbandonableWork.h"
#include "util/Progress.h"

using namespace hepatica;

namespace {

// Counts reports; cancels itself at the `cancelAt`-th (0: never).
struct CountingProgress {
  std::atomic<int> reports{0};
  int cancelAt;
  Progress progress;
  explicit CountingProgress(int at = 0)
      : cancelAt(at), progress([this](double, const std::string&) {
          if (++reports == cancelAt) progress.cancel();
        }) {}
};

constexpr int kX = 48, kY = 44, kZ = 30;

// A ball of liver probability (1 inside radius 14, falling off outside).
Volume<float> ballProbability() {
  Volume<float> v(kX, kY, kZ, {1, 1, 1}, 0.f);
  for (int z = 0; z < kZ; ++z)
    for (int y = 0; y < kY; ++y)
      for (int x = 0; x < kX; ++x) {
        const double r = std::sqrt(std::pow(x - 24, 2) + std::pow(y - 22, 2) + std::pow(z - 15, 2));
        v.at(x, y, z) = float(std::clamp(15.0 - r, 0.0, 1.0));
      }
  return v;
}

Mask ballMask() {
  const Volume<float> p = ballProbability();
  Mask m(kX, kY, kZ, p.spacing, 0);
  for (size_t i = 0; i < m.size(); ++i) m.data[i] = p.data[i] > 0.5f;
  return m;
}

} // namespace

TEST(ProgressCounter, ReportsTheFractionOfItemsDoneFromAnyThread) {
  std::vector<double> fractions;
  Progress progress([&](double f, const std::string& message) {
    fractions.push_back(f); // serialised by the counter: no lock needed here
    EXPECT_EQ(message, "items");
  });
  ProgressCounter counter(progress, 200, "items");
  std::thread a([&] { for (int i = 0; i < 100; ++i) counter.done(); });
  std::thread b([&] { for (int i = 0; i < 100; ++i) counter.done(); });
  a.join();
  b.join();
  ASSERT_EQ(fractions.size(), 200u);
  for (size_t i = 0; i < fractions.size(); ++i) EXPECT_DOUBLE_EQ(fractions[i], double(i + 1) / 200);
  progress.cancel();
  EXPECT_THROW(counter.done(), Cancelled);
}

TEST(StageCancellation, RelaxationLabelingStopsWithinTheIterations) {
  const Volume<float> p = ballProbability();
  MRLParameters params;
  params.iterations = 5;
  CountingProgress all;
  relaxationLabeling(p, params, 2, all.progress);
  EXPECT_EQ(all.reports.load(), 5 * kZ); // one report per slice and iteration

  CountingProgress cancelled(kZ + 3); // during the second iteration
  EXPECT_THROW(relaxationLabeling(p, params, 2, cancelled.progress), Cancelled);
  EXPECT_EQ(cancelled.reports.load(), kZ + 3); // no slice reported after the cancel
}

TEST(StageCancellation, SliceGraphCutStopsBetweenSlices) {
  const Volume<float> pr = ballProbability();
  Volume<float> ct(kX, kY, kZ, {1, 1, 1}, 0.f);
  for (size_t i = 0; i < ct.size(); ++i) ct.data[i] = 100.f * pr.data[i] + float(i % 7);
  GraphCutParameters params;
  params.mode = GraphCutMode::Slice2D;
  const std::vector<std::array<int, 3>> seeds{{24, 22, 15}};
  CountingProgress all;
  const Mask full = liverGraphCut(ct, pr, nullptr, seeds, params, 2, nullptr, all.progress);
  EXPECT_EQ(all.reports.load(), kZ);
  EXPECT_GT(countNonZero(full), 1000u);

  CountingProgress cancelled(4);
  EXPECT_THROW(liverGraphCut(ct, pr, nullptr, seeds, params, 2, nullptr, cancelled.progress), Cancelled);
  EXPECT_EQ(cancelled.reports.load(), 4);
  // The 3D cut checks per slice of its graph build and before its one
  // max-flow (libmaxflow has no callback): a cancel during the flow stops
  // the stage as soon as the flow returns.
  params.mode = GraphCutMode::Volume3D;
  params.neighbourhood = 6;
  CountingProgress volume(1);
  EXPECT_THROW(liverGraphCut(ct, pr, nullptr, seeds, params, 2, nullptr, volume.progress), Cancelled);
}

TEST(StageCancellation, PostProcessingStopsInsideItsSliceLoops) {
  PostProcessingParameters params;
  params.bottleneck = true;
  params.fillHoles = true;
  CountingProgress all;
  Mask m = ballMask();
  anatomicalPostProcessing(m, params, 2, nullptr, nullptr, nullptr, all.progress);
  // Bottlenecks and holes: one report per slice each, then the three steps after.
  EXPECT_EQ(all.reports.load(), 2 * kZ + 3);

  for (int at : {5, kZ + 5}) { // in the bottleneck loop, in the hole loop
    CountingProgress cancelled(at);
    Mask c = ballMask();
    EXPECT_THROW(anatomicalPostProcessing(c, params, 2, nullptr, nullptr, nullptr, cancelled.progress), Cancelled);
    EXPECT_EQ(cancelled.reports.load(), at);
  }
  // The editor's re-application of the constraints (holes, inter-slice, component).
  CountingProgress reapply(3);
  Mask r = ballMask();
  EXPECT_THROW(reapplyAnatomicalConstraints(r, params, 2, nullptr, reapply.progress), Cancelled);
  EXPECT_EQ(reapply.reports.load(), 3);
}

TEST(StageCancellation, SeedProbabilityStopsBetweenSlices) {
  Volume<float> ct(kX, kY, kZ, {1, 1, 1}, 0.f);
  const Volume<float> pr = ballProbability();
  for (size_t i = 0; i < ct.size(); ++i) ct.data[i] = 60.f + 40.f * pr.data[i] + float((i * 7919) % 13);
  const auto models = fitSeedModels(ct, {{24, 22, 15}}, SeedModelParameters{});
  CountingProgress all;
  seedProbability(ct, models, 9, 2, nullptr, all.progress);
  EXPECT_EQ(all.reports.load(), kZ);
  CountingProgress cancelled(5);
  EXPECT_THROW(seedProbability(ct, models, 9, 2, nullptr, cancelled.progress), Cancelled);
  EXPECT_EQ(cancelled.reports.load(), 5);

  CountingProgress strided;
  seedProbabilityStrided(ct, models, 9, 2, 2, strided.progress);
  EXPECT_EQ(strided.reports.load(), kZ / 2);
  CountingProgress stridedCancelled(3);
  EXPECT_THROW(seedProbabilityStrided(ct, models, 9, 2, 2, stridedCancelled.progress), Cancelled);
  EXPECT_EQ(stridedCancelled.reports.load(), 3);
}

TEST(StageCancellation, ACancelOfTheRootReachesASubOfASub) {
  Progress root;
  Progress stage = root.sub(0.2, 0.6);
  Progress step = stage.sub(0.5, 1.0);
  EXPECT_NO_THROW(step.check());
  root.cancel();
  EXPECT_THROW(step.check(), Cancelled);
}

TEST(StageCancellation, AnisotropyStopsBetweenSlices) {
  Volume<float> ct(kX, kY, kZ, {1, 1, 1}, 0.f);
  const Volume<float> pr = ballProbability();
  for (size_t i = 0; i < ct.size(); ++i) ct.data[i] = 100.f * pr.data[i];
  CountingProgress all;
  localAnisotropy(ct, AnisotropyParameters{}, true, 2, all.progress);
  EXPECT_EQ(all.reports.load(), kZ);
  CountingProgress cancelled(6);
  EXPECT_THROW(localAnisotropy(ct, AnisotropyParameters{}, false, 2, cancelled.progress), Cancelled);
  EXPECT_EQ(cancelled.reports.load(), 6);
}

TEST(StageCancellation, VolumeOfInterestSearchStopsBetweenSlices) {
  const Volume<float> pr = ballProbability();
  const std::vector<std::array<int, 3>> seeds{{24, 22, 15}};
  CountingProgress all;
  const Box full = volumeOfInterest(pr, seeds, 0.5, 0.0, all.progress);
  EXPECT_EQ(all.reports.load(), kZ);
  EXPECT_EQ(full.lo[2], 1);  // the ball: |z - 15| < 14.5
  EXPECT_EQ(full.hi[2], 30);
  CountingProgress cancelled(7);
  EXPECT_THROW(volumeOfInterest(pr, seeds, 0.5, 0.0, cancelled.progress), Cancelled);
  EXPECT_EQ(cancelled.reports.load(), 7);

  Volume<float> ct(kX, kY, kZ, {1, 1, 1}, 0.f);
  for (size_t i = 0; i < ct.size(); ++i) ct.data[i] = 60.f + 40.f * pr.data[i];
  CountingProgress stats;
  localStatisticsStrided(ct, 9, 2, 2, stats.progress);
  EXPECT_EQ(stats.reports.load(), kZ / 2);
  CountingProgress statsCancelled(4);
  EXPECT_THROW(localStatisticsStrided(ct, 9, 2, 2, statsCancelled.progress), Cancelled);
  EXPECT_EQ(statsCancelled.reports.load(), 4);

  const Volume<float> coarse = seedProbabilityStrided(ct, fitSeedModels(ct, seeds, SeedModelParameters{}), 9, 2);
  CountingProgress strided;
  volumeOfInterestStrided(coarse, 2, {kX, kY, kZ}, {1, 1, 1}, seeds, 0.5, 0.0, strided.progress);
  EXPECT_EQ(strided.reports.load(), kZ / 2);
  CountingProgress stridedCancelled(2);
  EXPECT_THROW(volumeOfInterestStrided(coarse, 2, {kX, kY, kZ}, {1, 1, 1}, seeds, 0.5, 0.0, stridedCancelled.progress),
               Cancelled);
  EXPECT_EQ(stridedCancelled.reports.load(), 2);
}

// The refinement's max-flow (libmaxflow, no callback) runs abandonable. A work
// an earlier Cancel abandoned keeps blocking, so the refinement cannot reach
// its own flow: a Cancel pressed after its "max-flow" report must return it
// (a direct maxflow() call would end normally), with the mask untouched; once
// the blocker ends, the same call gives the uncancelled labels.
TEST(StageCancellation, BoundaryRefinementFlowIsAbandonable) {
  Volume<float> ct(kX, kY, kZ, {1, 1, 1}, 0.f);
  for (int z = 0; z < kZ; ++z)
    for (int y = 0; y < kY; ++y)
      for (int x = 0; x < kX; ++x) {
        const double r = std::sqrt(std::pow(x - 24, 2) + std::pow(y - 22, 2) + std::pow(z - 15, 2));
        ct.at(x, y, z) = (r < 16.5 ? 100.f : 40.f) + float(int((ct.index(x, y, z) * 7919) % 17) - 8);
      }
  const RefinementParameters params = LiverSegmentationParameters::best().refinement;
  const Mask start = ballMask();
  Mask expected = start;
  refineBoundary(ct, expected, params, 2);
  ASSERT_NE(expected.data, start.data);  // the refinement grows the mask toward the bright ball

  auto gate = std::make_shared<std::promise<void>>();
  std::shared_future<void> opened = gate->get_future().share();
  auto blockerStarted = std::make_shared<std::atomic<bool>>(false);
  Progress cancelBlocker;
  std::thread presser([&] {
    while (!*blockerStarted) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    cancelBlocker.cancel();
  });
  EXPECT_THROW(runAbandonable([opened, blockerStarted] { *blockerStarted = true, opened.wait(); }, cancelBlocker),
               Cancelled);
  presser.join();

  std::atomic<bool> atFlow{false};
  Progress progress([&](double, const std::string& message) {
    if (message.find("max-flow") != std::string::npos) atFlow = true;
  });
  std::thread canceller([&] {
    for (int i = 0; i < 20000 && !atFlow; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    progress.cancel();
  });
  Mask m = start;
  EXPECT_THROW(refineBoundary(ct, m, params, 2, nullptr, nullptr, progress), Cancelled);
  canceller.join();
  EXPECT_TRUE(atFlow);
  EXPECT_EQ(m.data, start.data);

  gate->set_value();
  Mask again = start;
  refineBoundary(ct, again, params, 2);
  EXPECT_EQ(again.data, expected.data);
}
