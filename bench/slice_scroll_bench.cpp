// Scrolls a 512×512×300 CT-like volume through 200 slices in an axial
// SliceView (one wheel step and one full render + blit per slice) and
// prints frames per second, the median of several runs.
// Run: xvfb-run -a -s "-screen 0 1600x1000x24" ./bin/slice_scroll_bench
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <QApplication>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QWheelEvent>
#include <vtkImageData.h>
#include <vtkNew.h>

#include "BenchStats.h"
#include "scene/DisplayNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "views/SliceView.h"

using namespace hepatica;

namespace {
vtkSmartPointer<vtkImageData> makeVolume(int nx, int ny, int nz) {
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(nx, ny, nz);
  img->AllocateScalars(VTK_SHORT, 1);
  auto* p = static_cast<short*>(img->GetScalarPointer());
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int dx = i - nx / 2, dy = j - ny / 2;
        const bool body = dx * dx + dy * dy < (nx / 2 - 20) * (nx / 2 - 20);
        *p++ = static_cast<short>(body ? 40 + ((i * 7 + j * 3 + k * 11) % 60) : -1000);
      }
  return img;
}

void wheelOnce(SliceView& view) {
  const QPointF pos(view.width() / 2.0, view.height() / 2.0);
  QWheelEvent ev(pos, view.mapToGlobal(pos), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                 Qt::NoScrollPhase, false);
  QApplication::sendEvent(&view, &ev);
}

// Median frames per second of `runs` scrolls through `slices` slices.
double measure(SliceView& view, const char* what) {
  const int slices = 200, runs = 7;
  std::vector<double> fps;
  for (int r = 0; r < runs; ++r) {
    view.setSliceOffset(50);
    view.renderNow();
    const auto t0 = std::chrono::steady_clock::now();
    const int before = view.renderCount();
    for (int i = 0; i < slices; ++i) {
      // As in the application: the wheel event schedules a repaint, the
      // event loop renders, blits and composes the window.
      const int n = view.renderCount();
      wheelOnce(view);
      while (view.renderCount() == n) QApplication::processEvents();
    }
    if (view.renderCount() - before != slices) {
      std::fprintf(stderr, "slice_scroll_bench: %d renders for %d slices\n", view.renderCount() - before, slices);
      return 0;
    }
    view.makeCurrent();
    view.context()->functions()->glFinish(); // count the GPU work too
    view.doneCurrent();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fps.push_back(slices / s);
    std::printf("%s run %d: %.1f fps\n", what, r + 1, fps.back());
  }
  return bench::median(fps);
}

} // namespace

int main(int argc, char** argv) {
  VtkOpenGLWidget::setupDefaultSurfaceFormat();
  QApplication app(argc, argv);
  vtkNew<Scene> scene;
  auto* volume = scene->addNew<VolumeNode>("CT");
  ImageGeometry g;
  g.spacing = {0.75, 0.75, 1.0};
  volume->setImageData(makeVolume(512, 512, 300), g);
  volume->ensureDisplayNode();

  SliceView view(SliceView::Orientation::Axial);
  view.resize(512, 512);
  view.show();
  view.setScene(scene);
  // Wait until the window is mapped and has rendered once (Xvfb is async).
  for (int i = 0; i < 400 && view.renderCount() == 0; ++i) {
    QApplication::processEvents(QEventLoop::AllEvents, 10);
  }
  if (view.renderCount() == 0) {
    std::fprintf(stderr, "slice_scroll_bench: the view never rendered (no display?)\n");
    return 1;
  }

  const double plain = measure(view, "volume");
  // The liver-planning case: the same scroll with a segmentation overlay
  // (one label layer on the CT grid, fill and outline).
  auto* seg = scene->addNew<SegmentationNode>("Segmentation");
  int dims[3] = {512, 512, 300};
  seg->setGrid(dims, g);
  seg->ensureDisplayNode();
  const std::string id = seg->addSegment("liver", {0.8, 0.4, 0.3});
  auto mask = vtkSmartPointer<vtkImageData>::New();
  mask->SetDimensions(dims);
  mask->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* m = static_cast<unsigned char*>(mask->GetScalarPointer());
  for (int k = 0; k < 300; ++k)
    for (int j = 0; j < 512; ++j)
      for (int i = 0; i < 512; ++i) *m++ = (i - 200) * (i - 200) + (j - 260) * (j - 260) < 90 * 90;
  seg->setSegmentMask(id, mask);
  const double overlay = measure(view, "volume + segmentation");
  std::printf("slice_scroll_bench: 512x512x300 short, 200 slices: median %.1f fps, with segmentation %.1f fps\n",
              plain, overlay);
  return plain >= 30 ? 0 : 2;
}
