// A handle of the bendable resection surface dragged in a coronal SliceView
// next to the 3D view (docs/resection.md, "Speed of a drag"): per mouse move,
// the model's rebuild plus both views' renders, against the same drag of a
// plain point-list point (no surface behind it) as the baseline. Prints the
// median milliseconds per move over several runs.
// Run: xvfb-run -a -s "-screen 0 1600x1000x24" build-gui/bin/resection_drag_bench
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <QApplication>

#include "BenchStats.h"
#include "ResectionLogic.h"
#include "app/ViewTestUtils.h"
#include "core/mapping/MappingTestMeshes.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "views/SliceView.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"

using namespace hepatica;
using hepatica::bench::median;

namespace {

/// Ms per move of one drag of `moves` moves (up 30 px and back), rendering
/// the coronal and 3D views after each move; `lifted`: the largest move of the point (mm).
double dragOnce(ViewLayout& layout, MarkupsNode* node, int index, double* lifted) {
  SliceView* coronal = layout.sliceView("coronal");
  ThreeDView* threeD = layout.threeDView();
  const int moves = 40;
  {
    const Vec3 start = node->point(index).position;
    coronal->jumpTo(start);
    coronal->renderNow();
    const QPointF from = coronal->lpsToWidget(start);
    test::sendMouse(coronal, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 1; i <= moves; ++i) {
      const double up = 30.0 * (i <= moves / 2 ? i : moves - i) / (moves / 2); // up 30 px and back
      test::sendMouse(coronal, QEvent::MouseMove, from - QPointF(0, up), Qt::NoButton, Qt::LeftButton);
      coronal->renderNow();
      threeD->renderNow();
      *lifted = std::max(*lifted, std::abs(node->point(index).position[2] - start[2]));
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    test::sendMouse(coronal, QEvent::MouseButtonRelease, from, Qt::LeftButton, Qt::NoButton);
    QApplication::processEvents();
    return 1000 * s / moves;
  }
}

} // namespace

int main(int argc, char** argv) {
  VtkOpenGLWidget::setupDefaultSurfaceFormat();
  QApplication app(argc, argv);
  vtkNew<Scene> scene;
  auto* liver = scene->addNew<ModelNode>("Liver");
  liver->setPolyData(toPolyData(test::ellipsoid(35, 100, 70, 60))); // 12252 vertices
  liver->ensureDisplayNode()->setOpacity(0.3);
  ResectionLogic logic(scene);
  ViewLayout layout(scene);
  layout.setLayoutName("fourUp");
  layout.resize(1200, 900);
  layout.show();
  for (int i = 0; i < 400 && layout.threeDView()->renderCount() == 0; ++i) QApplication::processEvents(QEventLoop::AllEvents, 10);
  if (layout.threeDView()->renderCount() == 0) {
    std::fprintf(stderr, "resection_drag_bench: the views never rendered (no display?)\n");
    return 1;
  }
  layout.resetViews();

  auto* plain = scene->addNew<MarkupsNode>("Plain points");
  plain->addPoint({0, -40, -30});
  plain->ensureDisplayNode();
  const SurfaceNodes ids = logic.newResectionSurface(liver->id());
  auto* handles = MarkupsNode::SafeDownCast(scene->nodeByID(ids.handlesID));
  // Interleaved, so that the load of a shared machine hits both alike.
  std::vector<double> base, bend;
  double liftedPlain = 0, liftedHandle = 0;
  for (int r = 0; r < 9; ++r) {
    base.push_back(dragOnce(layout, plain, 0, &liftedPlain));
    bend.push_back(dragOnce(layout, handles, 4, &liftedHandle));
    std::printf("run %d: plain point %.2f ms, surface handle %.2f ms per move\n", r + 1, base.back(), bend.back());
  }
  if (liftedPlain < 1 || liftedHandle < 1) {
    std::fprintf(stderr, "resection_drag_bench: the drag did not move the point (%.1f, %.1f mm)\n", liftedPlain, liftedHandle);
    return 1;
  }
  std::vector<double> extra; // per run: the pair shares the machine's load of the moment
  for (size_t r = 0; r < base.size(); ++r) extra.push_back(bend[r] - base[r]);
  std::printf("median ms per move: plain point %.2f, bendable-surface handle %.2f; median of the per-run differences "
              "%+.2f (%lld model triangles)\n",
              median(base), median(bend), median(extra),
              (long long)ModelNode::SafeDownCast(scene->nodeByID(ids.modelID))->polyData()->GetNumberOfPolys());
  return 0;
}
