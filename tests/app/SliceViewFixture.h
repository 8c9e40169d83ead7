#pragma once
// A scene and an axial slice view showing it (400 x 400, shown), shared by
// the slice view tests.
#include <QApplication>
#include <gtest/gtest.h>
#include <vtkNew.h>

#include "scene/Scene.h"
#include "views/SliceView.h"

namespace hepatica::test {

struct SliceViewFixture : ::testing::Test {
  vtkNew<Scene> scene;
  SliceView view{SliceView::Orientation::Axial};
  void SetUp() override {
    view.resize(400, 400);
    view.show();
    view.setScene(scene);
    QApplication::processEvents();
  }
};

} // namespace hepatica::test
