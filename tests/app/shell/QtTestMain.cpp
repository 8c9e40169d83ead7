// gtest main with a QApplication set up as the application's main() does.
#include <QApplication>
#include <gtest/gtest.h>

#include "app/DemoCaseCache.h"
#include "views/VtkOpenGLWidget.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  qputenv("QT_QPA_PLATFORM", qgetenv("QT_QPA_PLATFORM").isEmpty() ? QByteArray("xcb") : qgetenv("QT_QPA_PLATFORM"));
  hepatica::VtkOpenGLWidget::setupDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("HepaticaTests");
  QApplication::setApplicationName("test_shell");
  hepatica::test::installDemoCaseCache();
  return RUN_ALL_TESTS();
}
