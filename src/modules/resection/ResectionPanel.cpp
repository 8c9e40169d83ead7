#include "ResectionPanel.h"

#include <set>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPointer>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "ResectionLogic.h"
#include "common/NodeComboBox.h"
#include "common/SceneObserver.h"
#include "common/ViewsAdapter.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "shell/ModuleContext.h"
#include "shell/TaskRunner.h"

#ifdef HEPATICA_HAVE_VIEW_LAYOUT
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include "views/SliceView.h"
#include "views/ThreeDView.h"
#endif

namespace hepatica {

namespace attr = resection_attr;

namespace {

QPushButton* button(const QString& text, const QString& name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(name);
  return b;
}

/// Models and segmentations the user brought (not this module's results).
bool isInputNode(const DisplayableNode* n) {
  if (!ModelNode::SafeDownCast(const_cast<DisplayableNode*>(n)) &&
      !SegmentationNode::SafeDownCast(const_cast<DisplayableNode*>(n)))
    return false;
  return !n->hasAttribute(attr::Segments) && !n->hasAttribute(attr::PartsOf) && !n->hasAttribute("mapping.sphereOf");
}

QString ml(double v) { return QString::number(v, 'f', 1); }

/// The plane a click in `view` places is parallel to what the view shows:
/// a slice view's normal, or in 3D the direction towards the viewer.
Vec3 viewNormal(ModuleContext* context, const QString& view, bool* known) {
  *known = false;
#ifdef HEPATICA_HAVE_VIEW_LAYOUT
  if (!views::available(context)) return {};
  if (SliceView* slice = context->views()->sliceView(view)) {
    *known = true;
    return slice->scrollAxis();
  }
  for (ThreeDView* v : context->views()->threeDViews()) {
    if (QString::fromStdString(v->viewName()) != view) continue;
    double d[3];
    v->renderer()->GetActiveCamera()->GetDirectionOfProjection(d);
    *known = true;
    return {-d[0], -d[1], -d[2]};
  }
#else
  (void)context, (void)view;
#endif
  return {};
}

} // namespace

ResectionPanel::ResectionPanel(ResectionLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildPlanGroup());
  layout->addWidget(buildDrawGroup());
  layout->addWidget(buildResectGroup(), 1);
  connect(context->tasks(), &TaskRunner::finished, this, [this](bool ok, const QString&, const QString& message) {
    compute_->setEnabled(true);
    resect_->setEnabled(true);
    cancel_->setEnabled(false);
    if (!ok) planStatus_->setText(message);
  });
  views::onPointPlaced(context_, this, [this](const Vec3& lps, const QString& view) { onPointPlaced(lps, view); });
  observer_ = std::make_unique<SceneObserver>(logic->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
  guessInputs();
  refreshCurves();
  refreshPoints();
}

ResectionPanel::~ResectionPanel() {
  if (drawing() || placePlane_->isChecked()) views::setPlacementMode(context_, false);
}

QWidget* ResectionPanel::buildPlanGroup() {
  auto* box = new QGroupBox(tr("Paths and segments"), this);
  auto* form = new QFormLayout(box);
  Scene* scene = logic_->scene();
  auto combo = [&](const char* name) {
    auto* c = new NodeComboBox<DisplayableNode>(scene, box);
    c->setObjectName(name);
    c->setFilter(isInputNode);
    return c;
  };
  liver_ = combo("liverCombo");
  portal_ = combo("portalCombo");
  hepatic_ = combo("hepaticCombo");
  tumour_ = combo("tumourCombo");
  useTumour_ = new QCheckBox(box);
  useTumour_->setObjectName("tumourCheck");
  auto* tumourRow = new QHBoxLayout;
  tumourRow->addWidget(useTumour_);
  tumourRow->addWidget(tumour_, 1);
  method_ = new QComboBox(box);
  method_->setObjectName("methodCombo");
  method_->addItem(tr("Vessel territory"), int(SegmentMethod::Territory));
  method_->addItem(tr("Planar (Bismuth)"), int(SegmentMethod::Planar));
  leftBoundary_ = new QComboBox(box);
  leftBoundary_->setObjectName("leftBoundaryCombo");
  leftBoundary_->addItem(tr("Umbilical fissure"), true);
  leftBoundary_->addItem(tr("Left hepatic vein (Bismuth)"), false);
  leftBoundary_->setToolTip(tr("What separates segment IV from II and III"));
  spacing_ = new QDoubleSpinBox(box);
  spacing_->setObjectName("spacingSpin");
  spacing_->setRange(0.3, 5.0);
  spacing_->setSingleStep(0.5);
  spacing_->setValue(1.0);
  spacing_->setSuffix(" mm");
  spacing_->setToolTip(tr("Voxel size a liver given as a mesh is voxelised to (a segmentation keeps its own grid)"));
  form->addRow(tr("Liver:"), liver_);
  form->addRow(tr("Portal veins:"), portal_);
  form->addRow(tr("Hepatic veins:"), hepatic_);
  form->addRow(tr("Tumours:"), tumourRow);
  form->addRow(tr("Method:"), method_);
  form->addRow(tr("IV | II–III:"), leftBoundary_);
  form->addRow(tr("Grid spacing:"), spacing_);
  auto* buttons = new QHBoxLayout;
  compute_ = button(tr("Compute paths and segments"), "computeButton", box);
  cancel_ = button(tr("Cancel"), "cancelButton", box);
  cancel_->setEnabled(false);
  buttons->addWidget(compute_, 1);
  buttons->addWidget(cancel_);
  form->addRow(buttons);
  planStatus_ = new QLabel(box);
  planStatus_->setObjectName("planStatusLabel");
  planStatus_->setWordWrap(true);
  form->addRow(planStatus_);
  connect(compute_, &QPushButton::clicked, this, &ResectionPanel::computePlan);
  connect(cancel_, &QPushButton::clicked, context_->tasks(), &TaskRunner::cancel);
  return box;
}

QWidget* ResectionPanel::buildDrawGroup() {
  auto* box = new QGroupBox(tr("Drawn resection"), this);
  auto* v = new QVBoxLayout(box);
  auto* row = new QHBoxLayout;
  drawn_ = new NodeComboBox<MarkupsNode>(logic_->scene(), box);
  drawn_->setObjectName("drawnCurveCombo");
  drawn_->setFilter([](const MarkupsNode* n) { return n->hasAttribute(attr::DrawnCurve); });
  auto* newCurve = button(tr("New curve"), "newCurveButton", box);
  auto* newPlane = button(tr("New plane"), "newPlaneButton", box);
  auto* newSurface = button(tr("New surface"), "newSurfaceButton", box);
  newSurface->setToolTip(tr("A bendable resection surface from the chosen plane (or the default one): drag its handles"));
  row->addWidget(drawn_, 1);
  row->addWidget(newCurve);
  row->addWidget(newPlane);
  row->addWidget(newSurface);
  v->addLayout(row);
  auto* actions = new QHBoxLayout;
  draw_ = button(tr("Draw"), "drawButton", box);
  draw_->setCheckable(true);
  placePlane_ = button(tr("Place plane"), "placePlaneButton", box);
  placePlane_->setCheckable(true);
  placePlane_->setToolTip(tr("A click on the liver puts the plane through that point: parallel to the slice in a slice "
                             "view, to the screen in 3D (its normal towards you)"));
  closed_ = new QCheckBox(tr("Closed"), box);
  closed_->setObjectName("closedCheck");
  auto* move = button(tr("Move point"), "movePointButton", box);
  auto* remove = button(tr("Delete point"), "deletePointButton", box);
  tolerance_ = new QDoubleSpinBox(box);
  tolerance_->setObjectName("toleranceSpin");
  tolerance_->setRange(0.1, 50);
  tolerance_->setValue(logic_->snapToleranceMM());
  tolerance_->setSuffix(" mm");
  tolerance_->setToolTip(tr("Points farther than this from the surface are snapped with a warning"));
  for (QWidget* w : std::initializer_list<QWidget*>{draw_, placePlane_, closed_, move, remove, tolerance_}) actions->addWidget(w);
  v->addLayout(actions);
  points_ = new QTableWidget(0, 2, box);
  points_->setObjectName("pointsTable");
  points_->setHorizontalHeaderLabels({tr("Point"), tr("Position (LPS mm)")});
  points_->horizontalHeader()->setStretchLastSection(true);
  points_->verticalHeader()->hide();
  points_->setSelectionBehavior(QAbstractItemView::SelectRows);
  points_->setSelectionMode(QAbstractItemView::SingleSelection);
  points_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  points_->setMaximumHeight(100);
  v->addWidget(points_);
  drawStatus_ = new QLabel(box);
  drawStatus_->setObjectName("drawStatusLabel");
  drawStatus_->setWordWrap(true);
  v->addWidget(drawStatus_);

  connect(newCurve, &QPushButton::clicked, this, &ResectionPanel::newCurve);
  connect(newPlane, &QPushButton::clicked, this, [this] {
    try {
      DisplayableNode* liver = liver_->currentNode();
      logic_->newResectionPlane(liver ? liver->id() : std::string());
      drawStatus_->setText(tr("Drag the plane's three points in the slice views to place it."));
    } catch (const std::exception& e) {
      context_->showError(tr("Resection plane"), QString::fromStdString(e.what()));
    }
  });
  connect(newSurface, &QPushButton::clicked, this, &ResectionPanel::newSurface);
  // Drawing and placing the plane share the views' clicks: one at a time.
  connect(draw_, &QPushButton::toggled, this, [this](bool on) {
    if (on) placePlane_->setChecked(false);
    views::setPlacementMode(context_, on || placePlane_->isChecked());
    if (!on) moveRow_ = -1;
  });
  connect(placePlane_, &QPushButton::toggled, this, [this](bool on) {
    if (on) draw_->setChecked(false);
    views::setPlacementMode(context_, on || draw_->isChecked());
    if (on) drawStatus_->setText(tr("Click on the liver where the plane should pass."));
  });
  connect(closed_, &QCheckBox::toggled, this, [this](bool on) {
    if (filling_) return;
    if (MarkupsNode* p = currentDrawnPoints()) showWarnings(logic_->setDrawnClosed(p, on));
  });
  connect(move, &QPushButton::clicked, this, [this] {
    const auto rows = points_->selectionModel()->selectedRows();
    if (rows.empty()) return drawStatus_->setText(tr("Select a point in the table first."));
    moveRow_ = rows.front().row();
    setDrawing(true);
    drawStatus_->setText(tr("Click where point %1 should go.").arg(moveRow_ + 1));
  });
  connect(remove, &QPushButton::clicked, this, [this] {
    const auto rows = points_->selectionModel()->selectedRows();
    if (MarkupsNode* p = currentDrawnPoints(); p && !rows.empty()) showWarnings(logic_->removeDrawnPoint(p, rows.front().row()));
  });
  connect(tolerance_, &QDoubleSpinBox::valueChanged, this, [this](double mm) { logic_->setSnapToleranceMM(mm); });
  connect(drawn_, &QComboBox::currentIndexChanged, this, &ResectionPanel::refreshPoints);
  return box;
}

QWidget* ResectionPanel::buildResectGroup() {
  auto* box = new QGroupBox(tr("Virtual resection"), this);
  auto* v = new QVBoxLayout(box);
  auto* form = new QFormLayout;
  segments_ = new NodeComboBox<SegmentationNode>(logic_->scene(), box);
  segments_->setObjectName("segmentsCombo");
  segments_->setFilter([](const SegmentationNode* n) { return n->hasAttribute(attr::Segments); });
  by_ = new QComboBox(box);
  by_->setObjectName("byCombo");
  by_->addItems({tr("Checked segments"), tr("Plane"), tr("Surface through curves"), tr("Bendable surface")});
  form->addRow(tr("Segments:"), segments_);
  form->addRow(tr("Remove:"), by_);
  v->addLayout(form);
  auto* checks = new QGridLayout;
  for (int s = 1; s <= 8; ++s) {
    auto* c = new QCheckBox(segmentName(s), box);
    c->setObjectName(QString("segmentCheck_") + segmentName(s));
    checks->addWidget(c, (s - 1) / 4, (s - 1) % 4);
    segmentChecks_.push_back(c);
  }
  v->addLayout(checks);
  auto* form2 = new QFormLayout;
  plane_ = new NodeComboBox<MarkupsNode>(logic_->scene(), box);
  plane_->setObjectName("planeCombo");
  plane_->setFilter([](const MarkupsNode* n) { return n->type() == MarkupsNode::Type::Plane; });
  surface_ = new NodeComboBox<MarkupsNode>(logic_->scene(), box);
  surface_->setObjectName("surfaceCombo");
  surface_->setFilter([](const MarkupsNode* n) { return n->hasAttribute(attr::SurfaceModel); });
  curves_ = new QListWidget(box);
  curves_->setObjectName("curvesList");
  curves_->setMaximumHeight(90);
  auto* snap = button(tr("Snap onto the liver"), "snapCurvesButton", box);
  snap->setToolTip(tr("Moves the checked curves' points onto the liver surface (curves loaded from files or made elsewhere)"));
  curvesStatus_ = new QLabel(box);
  curvesStatus_->setObjectName("curvesStatusLabel");
  curvesStatus_->setWordWrap(true);
  side_ = new QComboBox(box);
  side_->setObjectName("sideCombo");
  side_->addItem(tr("The smaller side"), int(ResectedSide::Smaller));
  side_->addItem(tr("The side the normal points to"), int(ResectedSide::Positive));
  side_->addItem(tr("The other side"), int(ResectedSide::Negative));
  form2->addRow(tr("Plane:"), plane_);
  form2->addRow(tr("Surface:"), surface_);
  form2->addRow(tr("Curves:"), curves_);
  form2->addRow(snap);
  form2->addRow(curvesStatus_);
  form2->addRow(tr("Resected side:"), side_);
  v->addLayout(form2);
  auto* buttons = new QHBoxLayout;
  resect_ = button(tr("Resect"), "resectButton", box);
  auto* save = button(tr("Save report…"), "saveReportButton", box);
  buttons->addWidget(resect_, 1);
  buttons->addWidget(save);
  v->addLayout(buttons);
  volumes_ = new QTableWidget(0, 4, box);
  volumes_->setObjectName("volumeTable");
  volumes_->setHorizontalHeaderLabels({tr("Part"), tr("Total ml"), tr("Resected ml"), tr("Remnant ml")});
  volumes_->horizontalHeader()->setStretchLastSection(true);
  volumes_->verticalHeader()->hide();
  volumes_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  volumes_->setMinimumHeight(180);
  // The FLRV line above the table: the answer stays readable when the panel is short.
  flrv_ = new QLabel(box);
  flrv_->setObjectName("flrvLabel");
  flrv_->setWordWrap(true);
  v->addWidget(flrv_);
  v->addWidget(volumes_, 1);
  auto enableBy = [this] {
    const int by = by_->currentIndex();
    for (QCheckBox* c : segmentChecks_) c->setEnabled(by == 0);
    plane_->setEnabled(by == 1);
    curves_->setEnabled(by == 2);
    surface_->setEnabled(by == 3);
    side_->setEnabled(by != 0);
  };
  connect(by_, &QComboBox::currentIndexChanged, this, enableBy);
  enableBy();
  connect(resect_, &QPushButton::clicked, this, &ResectionPanel::resect);
  connect(snap, &QPushButton::clicked, this, &ResectionPanel::snapCheckedCurves);
  connect(curves_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    if (!filling_ && item->checkState() == Qt::Checked) checkCurve(item);
  });
  connect(save, &QPushButton::clicked, this, &ResectionPanel::saveReport);
  return box;
}

void ResectionPanel::guessInputs() {
  // Only a choice that does not fit the names yet is changed (never the user's fitting choice).
  auto pick = [](NodeComboBox<DisplayableNode>* c, const QStringList& words) {
    for (const QString& w : words)
      if (c->currentText().contains(w, Qt::CaseInsensitive)) return false;
    for (int i = 0; i < c->count(); ++i)
      for (const QString& w : words)
        if (c->itemText(i).contains(w, Qt::CaseInsensitive)) {
          c->setCurrentIndex(i);
          return true;
        }
    return false;
  };
  pick(liver_, {"liver"});
  pick(portal_, {"portal"});
  pick(hepatic_, {"hepatic"});
  if (pick(tumour_, {"tumour", "tumor", "lesion"})) useTumour_->setChecked(true);
}

void ResectionPanel::startTask() {
  compute_->setEnabled(false);
  resect_->setEnabled(false);
  cancel_->setEnabled(true);
}

void ResectionPanel::computePlan() {
  PlanParameters p;
  auto id = [](NodeComboBox<DisplayableNode>* c) { return c->currentNode() ? c->currentNode()->id() : std::string(); };
  p.liverID = id(liver_);
  p.portalID = id(portal_);
  p.hepaticID = id(hepatic_);
  if (useTumour_->isChecked()) p.tumourID = id(tumour_);
  p.method = SegmentMethod(method_->currentData().toInt());
  p.umbilicalFissure = leftBoundary_->currentData().toBool();
  p.spacingMM = spacing_->value();
  for (const std::string& other : {p.portalID, p.hepaticID, p.tumourID})
    if (!p.liverID.empty() && other == p.liverID)
      return context_->showError(tr("Resection"), tr("The liver and the vessels must be different nodes."));
  std::shared_ptr<const PlanInput> in;
  try {
    in = std::make_shared<const PlanInput>(logic_->gatherPlan(p));
  } catch (const std::exception& e) {
    return context_->showError(tr("Resection"), QString::fromStdString(e.what()));
  }
  QPointer<ResectionPanel> self(this);
  ResectionLogic* logic = logic_;
  const bool started = context_->tasks()->run(tr("Resection paths and segments"), [in, self, logic](Progress& progress) {
    auto r = std::make_shared<const PlanResult>(ResectionLogic::computePlan(*in, progress));
    return TaskRunner::Apply([in, r, self, logic] {
      const PlanNodes ids = logic->applyPlan(*in, *r);
      if (!self) return;
      self->segments_->setCurrentNode(logic->scene()->nodeByID(ids.segmentsID));
      self->showPlan(*r);
    });
  });
  if (!started) return context_->showError(tr("Resection"), tr("Another operation is running; wait for it or cancel it."));
  planStatus_->setText(tr("Computing…"));
  startTask();
}

void ResectionPanel::showPlan(const PlanResult& r) {
  QStringList lines;
  QStringList segs;
  for (int s = 1; s <= 8; ++s) segs << QString("%1 %2").arg(segmentName(s)).arg(ml(r.plan.segments.volumeML[size_t(s)]));
  lines << tr("Liver %1 ml; segments (ml): %2").arg(ml(r.plan.segments.liverVolumeML), segs.join(", "));
  QStringList paths;
  for (const SurfaceCurve& c : r.plan.paths) paths << QString("%1 %2 mm").arg(QString::fromStdString(c.name)).arg(int(c.length()));
  lines << tr("Paths: %1").arg(paths.join(", "));
  for (const std::string& w : r.plan.warnings) lines << tr("warning: ") + QString::fromStdString(w);
  planStatus_->setText(lines.join("\n"));
  context_->showStatus(tr("Paths and segments computed in %1 s").arg(r.seconds, 0, 'f', 1));
}

bool ResectionPanel::drawing() const { return draw_->isChecked(); }
void ResectionPanel::setDrawing(bool on) {
  draw_->setChecked(on);
  if (!on) placePlane_->setChecked(false); // leaving the module ends either use of the views' clicks
}

MarkupsNode* ResectionPanel::currentDrawnPoints() const { return drawn_->currentNode(); }

void ResectionPanel::newCurve() {
  DisplayableNode* liver = liver_->currentNode();
  if (!liver) return context_->showError(tr("Resection curve"), tr("Choose the liver the curve is drawn on."));
  try {
    const DrawnCurveNodes ids = logic_->newDrawnCurve(liver->id());
    drawn_->setCurrentNode(logic_->scene()->nodeByID(ids.pointsID));
    setDrawing(true);
    drawStatus_->setText(tr("Click points on the liver surface."));
  } catch (const std::exception& e) {
    context_->showError(tr("Resection curve"), QString::fromStdString(e.what()));
  }
}

void ResectionPanel::onPointPlaced(const std::array<double, 3>& lps, const QString& view) {
  if (placePlane_->isChecked()) return placePlaneAt(lps, view);
  if (!drawing()) return;
  MarkupsNode* points = currentDrawnPoints();
  if (!points) return drawStatus_->setText(tr("Create a curve first (New curve)."));
  try {
    if (moveRow_ >= 0) {
      showWarnings(logic_->moveDrawnPoint(points, moveRow_, lps));
      moveRow_ = -1;
      setDrawing(false);
    } else {
      showWarnings(logic_->addDrawnPoint(points, lps));
    }
  } catch (const std::exception& e) {
    drawStatus_->setText(QString::fromStdString(e.what()));
  }
}

void ResectionPanel::placePlaneAt(const std::array<double, 3>& lps, const QString& view) {
  bool known = false;
  const Vec3 normal = viewNormal(context_, view, &known);
  if (!known) return drawStatus_->setText(tr("No direction for a plane from view '%1'.").arg(view));
  DisplayableNode* liver = liver_->currentNode();
  MarkupsNode* current = plane_->currentNode();
  try {
    const std::string id = logic_->placeResectionPlane(liver ? liver->id() : std::string(), current ? current->id() : std::string(),
                                                       lps, normal);
    plane_->setCurrentNode(logic_->scene()->nodeByID(id));
    by_->setCurrentIndex(int(ResectBy::Plane));
    drawStatus_->setText(tr("Plane through %1, %2, %3 (normal %4, %5, %6).")
                             .arg(lps[0], 0, 'f', 1).arg(lps[1], 0, 'f', 1).arg(lps[2], 0, 'f', 1)
                             .arg(normal[0], 0, 'f', 2).arg(normal[1], 0, 'f', 2).arg(normal[2], 0, 'f', 2));
  } catch (const std::exception& e) {
    context_->showError(tr("Resection plane"), QString::fromStdString(e.what()));
  }
}

void ResectionPanel::newSurface() {
  DisplayableNode* liver = liver_->currentNode();
  if (!liver) return context_->showError(tr("Resection surface"), tr("Choose the liver the surface cuts."));
  MarkupsNode* plane = plane_->currentNode();
  try {
    const SurfaceNodes ids = logic_->newResectionSurface(liver->id(), plane ? plane->id() : std::string());
    surface_->setCurrentNode(logic_->scene()->nodeByID(ids.handlesID));
    by_->setCurrentIndex(int(ResectBy::Surface));
    drawStatus_->setText(tr("Drag the surface's handles in the slice views or in 3D to bend it."));
  } catch (const std::exception& e) {
    context_->showError(tr("Resection surface"), QString::fromStdString(e.what()));
  }
}

std::string ResectionPanel::curveLiverID() const {
  if (SegmentationNode* s = segments_->currentNode(); s && s->hasAttribute(attr::Liver)) return s->attribute(attr::Liver);
  DisplayableNode* liver = liver_->currentNode();
  return liver ? liver->id() : std::string();
}

void ResectionPanel::checkCurve(QListWidgetItem* item) {
  auto* curve = MarkupsNode::SafeDownCast(logic_->scene()->nodeByID(item->data(Qt::UserRole).toString().toStdString()));
  if (!curve || logic_->madeOnSurface(curve)) return;
  QStringList lines;
  try {
    for (const std::string& w : logic_->checkCurveOnSurface(*curve, curveLiverID())) lines << tr("warning: ") + QString::fromStdString(w);
  } catch (const std::exception& e) {
    lines << QString::fromStdString(e.what());
  }
  curvesStatus_->setText(lines.isEmpty() ? tr("%1 lies on the liver surface.").arg(QString::fromStdString(curve->name()))
                                         : lines.join("\n"));
}

void ResectionPanel::snapCheckedCurves() {
  QStringList lines;
  int snapped = 0;
  for (int i = 0; i < curves_->count(); ++i) {
    if (curves_->item(i)->checkState() != Qt::Checked) continue;
    auto* curve = MarkupsNode::SafeDownCast(logic_->scene()->nodeByID(curves_->item(i)->data(Qt::UserRole).toString().toStdString()));
    if (!curve || logic_->madeOnSurface(curve)) continue;
    try {
      for (const std::string& w : logic_->snapCurve(curve, curveLiverID())) lines << tr("warning: ") + QString::fromStdString(w);
      ++snapped;
    } catch (const std::exception& e) {
      lines << QString::fromStdString(e.what());
    }
  }
  lines.prepend(snapped ? tr("Snapped %1 curve(s) onto the liver.").arg(snapped)
                        : tr("Check a curve loaded from a file (paths and drawn curves are on the surface already)."));
  curvesStatus_->setText(lines.join("\n"));
}

void ResectionPanel::showWarnings(const std::vector<std::string>& warnings) {
  QStringList lines;
  if (MarkupsNode* curve = logic_->drawnCurve(currentDrawnPoints()))
    lines << tr("%1: %2 points, %3 mm along the surface")
                 .arg(QString::fromStdString(curve->name()))
                 .arg(currentDrawnPoints()->pointCount())
                 .arg(curve->curveLength(), 0, 'f', 1);
  for (const std::string& w : warnings) lines << tr("warning: ") + QString::fromStdString(w);
  drawStatus_->setText(lines.join("\n"));
  if (!warnings.empty()) context_->showStatus(QString::fromStdString(warnings.front()));
}

void ResectionPanel::refreshPoints() {
  filling_ = true;
  MarkupsNode* p = currentDrawnPoints();
  points_->setRowCount(p ? p->pointCount() : 0);
  for (int i = 0; p && i < p->pointCount(); ++i) {
    const Vec3& x = p->point(i).position;
    points_->setItem(i, 0, new QTableWidgetItem(QString::fromStdString(p->point(i).label)));
    points_->setItem(i, 1, new QTableWidgetItem(QString("%1, %2, %3").arg(x[0], 0, 'f', 1).arg(x[1], 0, 'f', 1).arg(x[2], 0, 'f', 1)));
  }
  closed_->setChecked(p && p->attribute(attr::Closed) == "1");
  closed_->setEnabled(p != nullptr);
  filling_ = false;
}

void ResectionPanel::refreshCurves() {
  std::set<QString> checked;
  for (int i = 0; i < curves_->count(); ++i)
    if (curves_->item(i)->checkState() == Qt::Checked) checked.insert(curves_->item(i)->data(Qt::UserRole).toString());
  const bool wasFilling = filling_;
  filling_ = true; // restoring check states is not the user choosing a curve
  curves_->clear();
  for (MarkupsNode* n : logic_->scene()->nodesOfType<MarkupsNode>()) {
    if (n->type() != MarkupsNode::Type::OpenCurve && n->type() != MarkupsNode::Type::ClosedCurve) continue;
    auto* item = new QListWidgetItem(QString::fromStdString(n->name()), curves_);
    const QString id = QString::fromStdString(n->id());
    item->setData(Qt::UserRole, id);
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(checked.count(id) ? Qt::Checked : Qt::Unchecked);
  }
  filling_ = wasFilling;
}

void ResectionPanel::onSceneEvent(unsigned long event, Node* node) {
  if (event == Scene::NodeAddedEvent || event == Scene::NodeRemovedEvent || event == Scene::EndBatchProcessEvent)
    refreshCurves();
  if ((event == Scene::NodeAddedEvent && !logic_->scene()->isBatchProcessing()) || event == Scene::EndBatchProcessEvent)
    guessInputs();
  if (event == Scene::NodeModifiedEvent && node && node == surface_->currentNode() && !logic_->lastWarnings().empty())
    drawStatus_->setText(tr("warning: ") + QString::fromStdString(logic_->lastWarnings().front()));
  if (event == Scene::NodeModifiedEvent && node && node == currentDrawnPoints()) {
    refreshPoints();
    if (!logic_->lastWarnings().empty()) showWarnings(logic_->lastWarnings());
  }
  if (event == Scene::NodeRemovedEvent || event == Scene::EndBatchProcessEvent) refreshPoints();
}

void ResectionPanel::resect() {
  ResectionParameters p;
  if (SegmentationNode* s = segments_->currentNode()) p.segmentsID = s->id();
  p.by = ResectBy(by_->currentIndex());
  for (int s = 1; s <= 8; ++s)
    if (segmentChecks_[size_t(s - 1)]->isChecked()) p.removedSegments.push_back(s);
  if (MarkupsNode* plane = plane_->currentNode()) p.planeID = plane->id();
  if (MarkupsNode* surface = surface_->currentNode()) p.surfaceID = surface->id();
  for (int i = 0; i < curves_->count(); ++i)
    if (curves_->item(i)->checkState() == Qt::Checked)
      p.curveIDs.push_back(curves_->item(i)->data(Qt::UserRole).toString().toStdString());
  p.side = ResectedSide(side_->currentData().toInt());
  std::shared_ptr<const ResectionInput> in;
  try {
    in = std::make_shared<const ResectionInput>(logic_->gatherResection(p));
  } catch (const std::exception& e) {
    return context_->showError(tr("Virtual resection"), QString::fromStdString(e.what()));
  }
  QStringList warnings;
  for (const std::string& w : in->warnings) warnings << tr("warning: ") + QString::fromStdString(w);
  curvesStatus_->setText(warnings.join("\n"));
  QPointer<ResectionPanel> self(this);
  ResectionLogic* logic = logic_;
  const bool started = context_->tasks()->run(tr("Virtual resection"), [in, self, logic](Progress& progress) {
    auto r = std::make_shared<const ResectionResult>(ResectionLogic::computeResection(*in, progress));
    return TaskRunner::Apply([in, r, self, logic] {
      logic->applyResection(*in, *r);
      if (self) self->showResection(*r);
    });
  });
  if (!started) return context_->showError(tr("Virtual resection"), tr("Another operation is running; wait for it or cancel it."));
  startTask();
}

void ResectionPanel::showResection(const ResectionResult& r) {
  const auto rows = ResectionLogic::volumeRows(r);
  volumes_->setRowCount(int(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    volumes_->setItem(int(i), 0, new QTableWidgetItem(QString::fromStdString(rows[i].name)));
    volumes_->setItem(int(i), 1, new QTableWidgetItem(ml(rows[i].totalML)));
    volumes_->setItem(int(i), 2, new QTableWidgetItem(ml(rows[i].resectedML)));
    volumes_->setItem(int(i), 3, new QTableWidgetItem(ml(rows[i].remnantML)));
  }
  volumes_->resizeColumnsToContents();
  const ResectionVolumes& v = r.resection.volumes;
  flrv_->setText(tr("Resected %1 ml, remnant %2 ml; FLRV %3 ml = %4 % of the functional liver (tumours %5 ml excluded)")
                     .arg(ml(v.resectedML), ml(v.remnantML), ml(v.flrvML))
                     .arg(v.flrvPercent, 0, 'f', 1)
                     .arg(ml(v.tumourML)));
  context_->showStatus(tr("FLRV %1 ml (%2 %)").arg(ml(v.flrvML)).arg(v.flrvPercent, 0, 'f', 1));
}

void ResectionPanel::saveReport() {
  SegmentationNode* s = segments_->currentNode();
  if (!s) return context_->showError(tr("Save report"), tr("Compute the functional segments first."));
  const QString path = QFileDialog::getSaveFileName(this, tr("Save resection report"), QString(), tr("JSON (*.json)"));
  if (path.isEmpty()) return;
  try {
    logic_->saveReport(s->id(), path.toStdString());
    context_->showStatus(tr("Wrote %1").arg(path));
  } catch (const std::exception& e) {
    context_->showError(tr("Save report"), QString::fromStdString(e.what()));
  }
}

} // namespace hepatica
