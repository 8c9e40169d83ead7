// gtest main for GUI tests: the demo case comes from a cache (DemoCaseCache.h);
// the surface format must be set before the
// QApplication exists. Test discovery (--gtest_list_tests) runs at build
// time without a display, so no QApplication is created then.
#include <QApplication>
#include <gtest/gtest.h>

#include "DemoCaseCache.h"
#include "views/VtkOpenGLWidget.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  hepatica::VtkOpenGLWidget::setupDefaultSurfaceFormat();
  QApplication app(argc, argv);
  hepatica::test::installDemoCaseCache();
  return RUN_ALL_TESTS();
}
