#include "views/ViewLayout.h"

#include <QGridLayout>

#include "scene/Scene.h"
#include "views/SliceView.h"
#include "views/ThreeDView.h"

namespace hepatica {

const QStringList& ViewLayout::layoutNames() {
  static const QStringList names{"conventional", "fourUp", "3dOnly", "singleSlice", "axial",
                                 "sagittal",     "coronal", "dual3d", "dual3dOnly"};
  return names;
}

ViewLayout::ViewLayout(QWidget* parent) : QWidget(parent) {
  grid_ = new QGridLayout(this);
  grid_->setContentsMargins(0, 0, 0, 0);
  grid_->setSpacing(2);
  cursor_ = new SliceCursor(this);
  axial_ = new SliceView(SliceView::Orientation::Axial, this);
  sagittal_ = new SliceView(SliceView::Orientation::Sagittal, this);
  coronal_ = new SliceView(SliceView::Orientation::Coronal, this);
  threeD_ = new ThreeDView(this);
  for (SliceView* v : sliceViews()) {
    v->setSliceCursor(cursor_);
    threeD_->addSliceView(v);
    connect(v, &SliceView::pointPlaced, this, &ViewLayout::pointPlaced);
  }
  connect(threeD_, &ThreeDView::pointPlaced, this, &ViewLayout::pointPlaced);
  applyLayout("conventional");
}

ThreeDView* ViewLayout::secondThreeDView() {
  if (!threeD2_) {
    // Created on demand: every 3D view builds its own props (segment surfaces too).
    threeD2_ = new ThreeDView(kSecondThreeDViewName, this);
    threeD2_->hide();
    connect(threeD2_, &ThreeDView::pointPlaced, this, &ViewLayout::pointPlaced);
    threeD2_->setPlacementMode(placementMode_);
    threeD2_->setPointMover(mover_);
    threeD2_->setScene(scene_);
  }
  return threeD2_;
}

std::vector<ThreeDView*> ViewLayout::threeDViews() const {
  std::vector<ThreeDView*> v{threeD_};
  if (threeD2_) v.push_back(threeD2_);
  return v;
}

ViewLayout::ViewLayout(Scene* scene, QWidget* parent) : ViewLayout(parent) { setScene(scene); }

ViewLayout::~ViewLayout() { setScene(nullptr); }

void ViewLayout::setScene(Scene* scene) {
  if (scene_ && layoutTag_) scene_->RemoveObserver(layoutTag_);
  layoutTag_ = 0;
  scene_ = scene;
  for (SliceView* v : sliceViews()) v->setScene(scene);
  for (ThreeDView* v : threeDViews()) v->setScene(scene);
  if (scene_) {
    layoutTag_ = scene_->AddObserver(Scene::LayoutChangedEvent, this, &ViewLayout::onLayoutEvent);
    applyLayout(QString::fromStdString(scene_->layout()));
  }
}

void ViewLayout::onLayoutEvent(vtkObject*, unsigned long, void*) {
  applyLayout(QString::fromStdString(scene_->layout()));
}

void ViewLayout::setLayoutName(const QString& name) {
  if (scene_) scene_->setLayout(name.toStdString()); // comes back through the event
  else applyLayout(name);
}

void ViewLayout::applyLayout(const QString& requested) {
  const QString name = layoutNames().contains(requested) ? requested : QString("conventional");
  // Widgets stay children of this widget (no reparenting: that would
  // destroy their GL contexts); they are only re-placed and shown/hidden.
  if (name.startsWith("dual3d")) secondThreeDView();
  for (QWidget* w : std::initializer_list<QWidget*>{axial_, sagittal_, coronal_, threeD_, threeD2_}) {
    if (!w) continue;
    grid_->removeWidget(w);
    w->hide();
  }
  for (int i = 0; i < 3; ++i) grid_->setRowStretch(i, 0);
  for (int i = 0; i < 6; ++i) grid_->setColumnStretch(i, 0);
  auto place = [&](QWidget* w, int r, int c, int rs = 1, int cs = 1) {
    grid_->addWidget(w, r, c, rs, cs);
    w->show();
  };
  if (name == "conventional") {
    place(threeD_, 0, 0, 1, 3);
    place(axial_, 1, 0), place(sagittal_, 1, 1), place(coronal_, 1, 2);
    grid_->setRowStretch(0, 3), grid_->setRowStretch(1, 2);
    for (int c = 0; c < 3; ++c) grid_->setColumnStretch(c, 1);
  } else if (name == "fourUp") {
    place(axial_, 0, 0), place(threeD_, 0, 1), place(sagittal_, 1, 0), place(coronal_, 1, 1);
    for (int i = 0; i < 2; ++i) grid_->setRowStretch(i, 1), grid_->setColumnStretch(i, 1);
  } else if (name == "3dOnly") {
    place(threeD_, 0, 0);
  } else if (name == "dual3d") {
    // Six grid columns: the two 3D views take three each, the slices two each.
    place(threeD_, 0, 0, 1, 3), place(threeD2_, 0, 3, 1, 3);
    place(axial_, 1, 0, 1, 2), place(sagittal_, 1, 2, 1, 2), place(coronal_, 1, 4, 1, 2);
    grid_->setRowStretch(0, 3), grid_->setRowStretch(1, 2);
    for (int c = 0; c < 6; ++c) grid_->setColumnStretch(c, 1);
  } else if (name == "dual3dOnly") {
    place(threeD_, 0, 0), place(threeD2_, 0, 1);
    grid_->setColumnStretch(0, 1), grid_->setColumnStretch(1, 1);
  } else if (name == "sagittal") {
    place(sagittal_, 0, 0);
  } else if (name == "coronal") {
    place(coronal_, 0, 0);
  } else { // "singleSlice", "axial"
    place(axial_, 0, 0);
  }
  if (name != current_) {
    current_ = name;
    emit layoutChanged(name);
  }
}

SliceView* ViewLayout::sliceView(const QString& name) const {
  if (name == "axial") return axial_;
  if (name == "sagittal") return sagittal_;
  if (name == "coronal") return coronal_;
  return nullptr;
}

std::vector<SliceView*> ViewLayout::sliceViews() const { return {axial_, sagittal_, coronal_}; }

void ViewLayout::setPlacementMode(bool on) {
  placementMode_ = on;
  for (SliceView* v : sliceViews()) v->setPlacementMode(on);
  for (ThreeDView* v : threeDViews()) v->setPlacementMode(on);
}

void ViewLayout::addPointMover(PointMover mover) {
  if (!mover) return;
  movers_.push_back(std::move(mover));
  mover_ = [this](MarkupsNode* node, int index, const Vec3& world, const std::string& view) {
    for (const PointMover& m : movers_)
      if (m(node, index, world, view)) return true;
    return false;
  };
  for (SliceView* v : sliceViews()) v->setPointMover(mover_);
  for (ThreeDView* v : threeDViews()) v->setPointMover(mover_);
}

void ViewLayout::resetViews() {
  for (SliceView* v : sliceViews()) v->fitToVolume();
  for (ThreeDView* v : threeDViews()) v->resetCamera();
}

} // namespace hepatica
