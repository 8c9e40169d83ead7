// Paint latency of the Segment Editor on a 512 x 512 x 300 segmentation
// (0.7 x 0.7 x 1.5 mm) shown over a CT of the same grid in an axial slice
// view and a 3D view: per brush dab, the edit with the scene's update
// dispatch (what the mouse-move handler costs) and the following render of
// the axial view, the start and end of a stroke (its undo entry) and the
// undo of a stroke. Prints medians over several strokes.
// Run: xvfb-run -a -s "-screen 0 1600x1000x24" ./bin/segment_paint_bench
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <QApplication>
#include <vtkImageData.h>
#include <vtkNew.h>

#include "BenchStats.h"
#include "SegmentEditorLogic.h"
#include "scene/DisplayNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "views/SliceView.h"
#include "views/ThreeDView.h"

using namespace hepatica;
using Clock = std::chrono::steady_clock;
using hepatica::bench::median;

namespace {
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
} // namespace

int main(int argc, char** argv) {
  VtkOpenGLWidget::setupDefaultSurfaceFormat();
  QApplication app(argc, argv);
  vtkNew<Scene> scene;
  const int nx = 512, ny = 512, nz = 300;
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(nx, ny, nz);
  img->AllocateScalars(VTK_SHORT, 1);
  auto* p = static_cast<short*>(img->GetScalarPointer());
  for (size_t i = 0; i < size_t(nx) * ny * nz; ++i) p[i] = static_cast<short>(40 + (i * 7919) % 60);
  ImageGeometry g;
  g.spacing = {0.7, 0.7, 1.5};
  auto* ct = scene->addNew<VolumeNode>("CT");
  ct->setImageData(img, g);
  ct->ensureDisplayNode();
  SegmentEditorLogic logic(scene);
  SegmentationNode* seg = logic.createSegmentation(ct, "Liver");
  const Vec3 c{0.7 * 256, 0.7 * 256, 1.5 * 150};
  logic.setBrushShape(BrushShape::Sphere);
  logic.setBrushDiameterMM(160);
  logic.beginStroke(EditAction::Paint, c, {0, 0, 1});
  logic.endStroke();
  scene->undoStack().clear();

  SliceView axial(SliceView::Orientation::Axial);
  ThreeDView threeD;
  axial.resize(700, 700);
  threeD.resize(500, 500);
  axial.show();
  threeD.show();
  axial.setScene(scene);
  threeD.setScene(scene);
  axial.jumpTo(c);
  threeD.waitForSegmentSurfaces();
  axial.renderNow();
  threeD.renderNow();

  std::vector<double> edit, render, strokeStart, strokeEnd, undoTimes;
  logic.setBrushShape(BrushShape::Disc);
  logic.setBrushDiameterMM(10);
  for (int stroke = 0; stroke < 8; ++stroke) {
    const EditAction action = stroke % 2 ? EditAction::Paint : EditAction::Erase;
    Vec3 at{c[0] + 80 * std::cos(0.3 * stroke), c[1] + 80 * std::sin(0.3 * stroke), c[2]};
    const auto s0 = Clock::now();
    logic.beginStroke(action, at, {0, 0, 1});
    strokeStart.push_back(ms(s0, Clock::now()));
    for (int dab = 0; dab < 40; ++dab) {
      at = {at[0] - 0.8, at[1] + 0.5, at[2]};
      const auto t0 = Clock::now();
      logic.continueStroke(at);
      const auto t1 = Clock::now();
      axial.renderNow();
      const auto t2 = Clock::now();
      edit.push_back(ms(t0, t1));
      render.push_back(ms(t1, t2));
      app.processEvents();
    }
    const auto e0 = Clock::now();
    logic.endStroke(); // the undo entry: the stroke's changed voxels
    strokeEnd.push_back(ms(e0, Clock::now()));
  }
  const size_t bytes = scene->undoStack().changeBytes();
  for (int i = 0; i < 8; ++i) {
    const auto u0 = Clock::now();
    scene->undoStack().undo();
    undoTimes.push_back(ms(u0, Clock::now()));
  }
  std::printf("512x512x300 segmentation, 10 mm 2D brush, %zu dabs:\n", edit.size());
  std::printf("  edit + scene update per dab: median %.2f ms\n", median(edit));
  std::printf("  axial render after a dab:    median %.2f ms\n", median(render));
  std::printf("  stroke start (first dab):    median %.2f ms\n", median(strokeStart));
  std::printf("  stroke end (undo entry):     median %.2f ms\n", median(strokeEnd));
  std::printf("  undo of a stroke:            median %.2f ms\n", median(undoTimes));
  std::printf("  undo memory of the 8 strokes: %zu bytes (a snapshot per stroke: 8 x 78.6 MB)\n", bytes);
  std::printf("  dab total (edit + render):   median %.2f ms\n", median([&] {
                std::vector<double> t(edit.size());
                for (size_t i = 0; i < t.size(); ++i) t[i] = edit[i] + render[i];
                return t;
              }()));
  return 0;
}
