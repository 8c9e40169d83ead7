// Accuracy on the synthetic abdominal phantom (IVC, stomach and spleen
// touching the liver). The targets (VOE <= 6.4 %, ASD <= 1.0 mm) are
// not met yet; this guards against regressions of the measured level
// (docs/segmentation.md) and prints the metrics.
#include <iostream>

#include <gtest/gtest.h>

#include "evaluation/SegmentationMetrics.h"
#include "phantom/AbdominalPhantom.h"
#include "segmentation/LiverSegmentationPipeline.h"

using namespace hepatica;

TEST(PhantomAccuracy, BestPresetOnTheDefaultPhantom) {
  PhantomOptions o;
  o.organMap = false;
  Phantom ph = generatePhantom(o);
  auto p = LiverSegmentationParameters::best();
  p.computeSurface = false;
  auto r = segmentLiver(*ph.ct, ph.seeds, p);
  const auto& sp = ph.ct->geometry().spacing;
  Mask ref = maskFromImage(ph.liverLabel->segmentMask(ph.liverLabel->segments().at(0).id), {sp[0], sp[1], sp[2]});
  auto m = evaluateMasks(r.mask.data.data(), ref.data.data(), {ref.nx, ref.ny, ref.nz}, sp);
  std::cout << "phantom (seed 1, noise 15 HU, 0.75x0.75x2 mm): VOE " << m.voe << " % RVD " << m.rvd << " % ASD "
            << m.asd << " mm RMSD " << m.rmsd << " mm MSD " << m.msd << " mm score " << m.scores.total << ", "
            << r.totalSeconds() << " s\n";
  RecordProperty("VOE", std::to_string(m.voe));
  RecordProperty("ASD", std::to_string(m.asd));
  EXPECT_LT(m.voe, 15.0);
  EXPECT_LT(m.asd, 3.5);
  EXPECT_LT(std::fabs(m.rvd), 10.0);
}
