// The Hepatica application: the main window with every module plugin found.
//
//   hepatica [FILE...] [--demo] [--layout NAME] [--module NAME] [--screenshot PATH]
#include <cstdio>

#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>

#include "scene/Scene.h"
#include "shell/MainWindow.h"
#include "views/ThreeDView.h"
#include "views/ViewLayout.h"
#include "views/VtkOpenGLWidget.h"

namespace {
struct Options {
  QStringList files;
  bool demo = false;
  QString layout, module, screenshot;
};

Options parse(QApplication& app) {
  QCommandLineParser parser;
  parser.setApplicationDescription("Hepatica: liver surgery planning workbench");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("files", "Volumes, segmentations, models, markups or scenes to open.", "[FILE...]");
  QCommandLineOption demo("demo", "Open the built-in synthetic CT demo case.");
  QCommandLineOption layout("layout", "View layout: conventional, fourUp, 3dOnly, singleSlice.", "NAME");
  QCommandLineOption module("module", "Module to show first.", "NAME");
  QCommandLineOption screenshot("screenshot", "Save the main window as PNG after loading, then quit.", "PATH");
  parser.addOptions({demo, layout, module, screenshot});
  parser.process(app);
  return {parser.positionalArguments(), parser.isSet(demo), parser.value(layout), parser.value(module),
          parser.value(screenshot)};
}

void saveScreenshotAndQuit(hepatica::MainWindow& window, const QString& path) {
  // Let the views render the loaded data before grabbing.
  QTimer::singleShot(300, &window, [&window, path] {
    // Segment surfaces of large grids are meshed in the background: wait for
    // them, so the picture shows what the user sees a moment after loading.
    for (hepatica::ThreeDView* view : window.views()->threeDViews()) view->waitForSegmentSurfaces();
    QApplication::processEvents();
    bool ok = window.grab().save(path);
    std::fprintf(ok ? stdout : stderr, ok ? "screenshot saved: %s\n" : "could not save screenshot: %s\n",
                 qPrintable(path));
    QApplication::exit(ok ? 0 : 1);
  });
}
} // namespace

int main(int argc, char** argv) {
  hepatica::VtkOpenGLWidget::setupDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setApplicationName("Hepatica");
  QApplication::setOrganizationName("Hepatica");
  QApplication::setApplicationVersion(HEPATICA_VERSION);
  const Options options = parse(app);

  hepatica::MainWindow window;
  window.setNonInteractive(!options.screenshot.isEmpty());
  window.loadModules();
  if (!options.module.isEmpty()) window.selectModule(options.module);
  if (!options.layout.isEmpty()) window.scene()->setLayout(options.layout.toStdString());
  window.show();

  auto afterLoading = [&] {
    if (!options.screenshot.isEmpty()) saveScreenshotAndQuit(window, options.screenshot);
  };
  auto openFiles = [&] {
    if (!options.files.isEmpty()) window.openFiles(options.files, afterLoading);
    else afterLoading();
  };
  if (options.demo) window.openDemoCase(openFiles);
  else openFiles();
  return app.exec();
}
