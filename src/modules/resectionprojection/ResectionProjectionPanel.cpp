#include "ResectionProjectionPanel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPixmap>
#include <QPointer>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>
#include <vtkPolyData.h>

#include "ResectionProjectionLogic.h"
#include "common/NodeComboBox.h"
#include "common/PanelWidgets.h"
#include "common/SceneObserver.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "shell/ModuleContext.h"
#include "shell/TaskRunner.h"

namespace hepatica {

namespace {

bool isCurve(const MarkupsNode* n) {
  return n->type() == MarkupsNode::Type::OpenCurve || n->type() == MarkupsNode::Type::ClosedCurve;
}

/// The liver model a curve lies on (its first points within 3 mm of the
/// model's vertices), so that same-named curves of two livers can be told apart.
const ModelNode* liverUnder(Scene* scene, const MarkupsNode& curve) {
  const ModelNode* best = nullptr;
  double bestDistance = 3.0;
  for (const ModelNode* m : scene->nodesOfType<ModelNode>()) {
    vtkPolyData* poly = m->polyData();
    if (!poly || m->hasAttribute("mapping.sphereOf") || m->hasAttribute("mapping.registeredOnto")) continue;
    double worst = 0;
    for (int i = 0; i < std::min(curve.pointCount(), 3); ++i) {
      const Vec3& p = curve.point(i).position;
      double nearest = std::numeric_limits<double>::infinity();
      for (vtkIdType v = 0; v < poly->GetNumberOfPoints(); ++v) {
        double q[3];
        poly->GetPoint(v, q);
        nearest = std::min(nearest, std::hypot(q[0] - p[0], q[1] - p[1], q[2] - p[2]));
      }
      worst = std::max(worst, nearest);
    }
    if (curve.pointCount() > 0 && worst < bestDistance) best = m, bestDistance = worst;
  }
  return best;
}

/// IDs of the checked items.
std::vector<std::string> checkedIDs(const QListWidget* list) {
  std::vector<std::string> out;
  for (int i = 0; i < list->count(); ++i)
    if (list->item(i)->checkState() == Qt::Checked) out.push_back(list->item(i)->data(Qt::UserRole).toString().toStdString());
  return out;
}

QListWidget* curveList(const char* name, QWidget* parent) {
  auto* list = new QListWidget(parent);
  list->setObjectName(name);
  list->setMaximumHeight(110);
  return list;
}

} // namespace

ResectionProjectionPanel::ResectionProjectionPanel(ResectionProjectionLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  Scene* scene = context->scene();
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  const auto liver = [](const ModelNode* m) {
    return !m->hasAttribute("mapping.sphereOf") && !m->hasAttribute("mapping.registeredOnto");
  };
  const auto pointList = [](const MarkupsNode* n) { return n->type() == MarkupsNode::Type::PointList; };
  auto modelCombo = [&](const char* name) {
    auto* c = new NodeComboBox<ModelNode>(scene, this);
    c->setObjectName(name);
    c->setFilter(liver);
    return c;
  };
  auto landmarkCombo = [&](const char* name) {
    auto* c = new NodeComboBox<MarkupsNode>(scene, this);
    c->setObjectName(name);
    c->setFilter(pointList);
    return c;
  };
  sourceModel_ = modelCombo("sourceModelCombo");
  targetModel_ = modelCombo("targetModelCombo");
  referenceModel_ = modelCombo("referenceModelCombo");
  sourceLandmarks_ = landmarkCombo("sourceLandmarksCombo");
  targetLandmarks_ = landmarkCombo("targetLandmarksCombo");
  referenceLandmarks_ = landmarkCombo("referenceLandmarksCombo");
  useReference_ = new QCheckBox(tr("Through a reference liver"), this);
  useReference_->setObjectName("useReferenceCheck");
  projectSegments_ = new QCheckBox(tr("Project the target's segments"), this);
  projectSegments_->setObjectName("projectSegmentsCheck");
  targetSegments_ = new NodeComboBox<SegmentationNode>(scene, this);
  targetSegments_->setObjectName("targetSegmentsCombo");
  sourceLabel_ = new NodeComboBox<SegmentationNode>(scene, this);
  sourceLabel_->setObjectName("sourceLabelCombo");
  targetCurves_ = curveList("targetCurvesList", this);
  sourceCurves_ = curveList("sourceCurvesList", this);
  subsets_ = new QLineEdit(QStringLiteral("all"), this);
  subsets_->setObjectName("subsetsEdit");
  subsets_->setPlaceholderText(tr("e.g. all; 1,2,3,4,10"));
  subsets_->setToolTip(tr("Landmark subsets to compare, separated by ';': 'all' or labels / 1-based positions"));
  gamma_ = new QDoubleSpinBox(this);
  gamma_->setObjectName("gammaSpin");
  gamma_->setRange(0.01, 1e4);
  gamma_->setValue(10.0);
  refineByShape_ = new QCheckBox(tr("Refine by shape"), this);
  refineByShape_->setObjectName("refineByShapeCheck");
  refineByShape_->setToolTip(tr("After the landmark alignment, warp the source's sphere so that the two livers' "
                                "hull depth and concavity agree (landmarks kept). Costs seconds per alignment "
                                "(each subset, each leg of a reference route)."));
  anchorNotch_ = new QCheckBox(tr("Anchor on the umbilical notch:"), this);
  anchorNotch_->setObjectName("anchorNotchCheck");
  anchorNotch_->setToolTip(tr("The named curves (a falciform ligament) end on the source's umbilical notch, proposed "
                              "on both livers' surfaces: the end nearer the target's notch is moved there, the shift "
                              "fading along the curve (docs/resection.md, Session 10)"));
  anchorCurves_ = new QLineEdit(QStringLiteral("ligament"), this);
  anchorCurves_->setObjectName("anchorCurvesEdit");
  anchorCurves_->setToolTip(tr("Names of the target curves to anchor, comma-separated"));
  anchorSuperior_ = new QCheckBox(tr("Anchor the superior end too"), this);
  anchorSuperior_->setObjectName("anchorSuperiorCheck");
  anchorSuperior_->setToolTip(tr("The curves' other end on the source's proposed superior end of the ligament "
                                 "(hepatectomy-11 landmark 1)"));
  form->addRow(tr("Source liver:"), sourceModel_);
  form->addRow(tr("Source landmarks:"), sourceLandmarks_);
  form->addRow(tr("Target liver:"), targetModel_);
  form->addRow(tr("Target landmarks:"), targetLandmarks_);
  form->addRow(tr("Target curves:"), targetCurves_);
  form->addRow(tr("Source's own curves:"), sourceCurves_);
  form->addRow(useReference_);
  form->addRow(tr("Reference liver:"), referenceModel_);
  form->addRow(tr("Reference landmarks:"), referenceLandmarks_);
  form->addRow(projectSegments_);
  form->addRow(tr("Target segments:"), targetSegments_);
  form->addRow(tr("Source liver label:"), sourceLabel_);
  form->addRow(tr("Landmark subsets:"), subsets_);
  form->addRow(tr("γ (landmark weight):"), gamma_);
  form->addRow(refineByShape_);
  form->addRow(anchorNotch_, anchorCurves_);
  form->addRow(anchorSuperior_);
  layout->addLayout(form);
  const RunCancelButtons buttons = addRunCancelRow(this, layout, context->tasks());
  run_ = buttons.run;
  cancel_ = buttons.cancel;
  table_ = new QTableWidget(0, 6, this);
  table_->setObjectName("distanceTable");
  table_->setHorizontalHeaderLabels({tr("Subset"), tr("Curve"), tr("Max (mm)"), tr("Min (mm)"), tr("Mean (mm)"), tr("RMS (mm)")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMinimumHeight(150);
  layout->addWidget(table_, 1);
  segmentTable_ = new QTableWidget(0, 3, this);
  segmentTable_->setObjectName("segmentTable");
  segmentTable_->setHorizontalHeaderLabels({tr("Segment"), tr("Projected (ml)"), tr("Target (ml)")});
  segmentTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  segmentTable_->verticalHeader()->hide();
  segmentTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  segmentTable_->hide();
  layout->addWidget(segmentTable_);
  chart_ = new QLabel(this);
  chart_->setObjectName("chartLabel");
  chart_->setAlignment(Qt::AlignCenter);
  chart_->setMinimumHeight(200);
  layout->addWidget(chart_, 1);
  saveChart_ = new QPushButton(tr("Save chart…"), this);
  saveChart_->setObjectName("saveChartButton");
  saveChart_->setEnabled(false);
  layout->addWidget(saveChart_);
  notes_ = new QLabel(this);
  notes_->setObjectName("notesLabel");
  notes_->setWordWrap(true);
  layout->addWidget(notes_);

  const auto referenceEnabled = [this](bool on) {
    referenceModel_->setEnabled(on);
    referenceLandmarks_->setEnabled(on);
  };
  referenceEnabled(false);
  connect(useReference_, &QCheckBox::toggled, this, referenceEnabled);
  const auto segmentsEnabled = [this](bool on) {
    targetSegments_->setEnabled(on);
    sourceLabel_->setEnabled(on);
  };
  segmentsEnabled(false);
  connect(projectSegments_, &QCheckBox::toggled, this, segmentsEnabled);
  connect(run_, &QPushButton::clicked, this, &ResectionProjectionPanel::run);
  connect(saveChart_, &QPushButton::clicked, this, &ResectionProjectionPanel::chooseChartFile);
  connect(sourceModel_, &QComboBox::currentIndexChanged, this, [this] { selectLandmarksOf(context_->scene(), sourceModel_, sourceLandmarks_); });
  connect(targetModel_, &QComboBox::currentIndexChanged, this, [this] { selectLandmarksOf(context_->scene(), targetModel_, targetLandmarks_); });
  connect(referenceModel_, &QComboBox::currentIndexChanged, this,
          [this] { selectLandmarksOf(context_->scene(), referenceModel_, referenceLandmarks_); });
  connect(context->tasks(), &TaskRunner::finished, this, [this](bool ok, const QString&, const QString& message) {
    run_->setEnabled(true);
    cancel_->setEnabled(false);
    if (!ok) notes_->setText(message);
  });
  observer_ = std::make_unique<SceneObserver>(scene, [this](unsigned long event, Node* node) {
    if (changesCurveLists(event, node)) refillCurves();
  });
  if (targetModel_->count() > 1) targetModel_->setCurrentIndex(1);
  selectLandmarksOf(context_->scene(), sourceModel_, sourceLandmarks_);
  selectLandmarksOf(context_->scene(), targetModel_, targetLandmarks_);
  refillCurves();
}

ResectionProjectionPanel::~ResectionProjectionPanel() = default;

bool ResectionProjectionPanel::changesCurveLists(unsigned long event, Node* node) const {
  auto* m = MarkupsNode::SafeDownCast(node);
  if (event == Scene::NodeAddedEvent || event == Scene::NodeRemovedEvent) return !node || m;
  if (event != Scene::NodeModifiedEvent || !m) return false;
  const auto listed = listedNames_.find(m->id());
  const bool offered = isCurve(m) && !m->hasAttribute("projection.subset");
  if (offered != (listed != listedNames_.end())) return true; // became a curve, or stopped being one
  return offered && listed->second != m->name();
}

// Both lists show every curve; check states survive a refill. Projected
// curves (our own output) are not offered as inputs.
void ResectionProjectionPanel::refillCurves() {
  // The entries (and the liver each curve lies on, a search over every vertex) once for both lists.
  std::vector<std::pair<std::string, QString>> entries; // id, text
  listedNames_.clear();
  for (auto* n : context_->scene()->nodesOfType<MarkupsNode>()) {
    if (!isCurve(n) || n->hasAttribute("projection.subset")) continue;
    listedNames_[n->id()] = n->name();
    const ModelNode* liver = liverUnder(context_->scene(), *n);
    entries.emplace_back(n->id(), liver ? tr("%1 (on %2)").arg(QString::fromStdString(n->name()), QString::fromStdString(liver->name()))
                                        : QString::fromStdString(n->name()));
  }
  for (QListWidget* list : {targetCurves_, sourceCurves_}) {
    const std::vector<std::string> checked = checkedIDs(list);
    QSignalBlocker block(list);
    list->clear();
    for (const auto& [id, text] : entries) {
      auto* item = new QListWidgetItem(text, list);
      item->setData(Qt::UserRole, QString::fromStdString(id));
      item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
      const bool on = std::find(checked.begin(), checked.end(), id) != checked.end();
      item->setCheckState(on ? Qt::Checked : Qt::Unchecked);
    }
  }
}

void ResectionProjectionPanel::run() {
  ResectionProjectionParameters p;
  auto id = [](auto* combo) { return combo->currentNode() ? combo->currentNode()->id() : std::string(); };
  p.sourceModelID = id(sourceModel_);
  p.targetModelID = id(targetModel_);
  p.sourceLandmarksID = id(sourceLandmarks_);
  p.targetLandmarksID = id(targetLandmarks_);
  if (useReference_->isChecked()) {
    p.referenceModelID = id(referenceModel_);
    p.referenceLandmarksID = id(referenceLandmarks_);
    if (p.referenceModelID.empty()) {
      context_->showError(tr("Resection projection"), tr("Select the reference liver (or untick 'Through a reference liver')."));
      return;
    }
  }
  if (projectSegments_->isChecked()) {
    p.targetSegmentsID = id(targetSegments_);
    p.sourceLabelID = id(sourceLabel_);
  }
  p.targetCurveIDs = checkedIDs(targetCurves_);
  p.sourceCurveIDs = checkedIDs(sourceCurves_);
  p.subsets = subsets_->text().toStdString();
  p.gamma = gamma_->value();
  p.refineByShape = refineByShape_->isChecked();
  if (anchorNotch_->isChecked()) {
    p.notchAnchoredCurves = anchorCurves_->text().toStdString();
    p.anchorSuperiorEnd = anchorSuperior_->isChecked();
  }
  std::shared_ptr<const ResectionProjectionInput> in;
  try {
    in = std::make_shared<const ResectionProjectionInput>(logic_->gather(p));
  } catch (const std::exception& e) {
    notes_->setText(QString::fromStdString(e.what()));
    context_->showError(tr("Resection projection"), QString::fromStdString(e.what()));
    return;
  }
  QPointer<ResectionProjectionPanel> self(this);
  ResectionProjectionLogic* logic = logic_;
  const bool started = context_->tasks()->run(tr("Resection projection"), [in, self, logic](Progress& progress) {
    auto r = std::make_shared<const ResectionProjectionResult>(ResectionProjectionLogic::compute(*in, progress));
    return TaskRunner::Apply([in, r, self, logic] {
      logic->apply(*in, *r);
      if (self) {
        self->last_ = r;
        self->showResult(*r);
      }
    });
  });
  if (!started) {
    context_->showError(tr("Resection projection"), tr("Another operation is running; wait for it or cancel it."));
    return;
  }
  notes_->clear();
  run_->setEnabled(false);
  cancel_->setEnabled(true);
}

void ResectionProjectionPanel::showResult(const ResectionProjectionResult& r) {
  table_->setRowCount(int(r.table.size()));
  for (size_t i = 0; i < r.table.size(); ++i) {
    const ProjectionTableRow& row = r.table[i];
    const double values[4] = {row.distance.max, row.distance.min, row.distance.mean, row.distance.rms};
    table_->setItem(int(i), 0, new QTableWidgetItem(QString::fromStdString(row.subset)));
    table_->setItem(int(i), 1, new QTableWidgetItem(QString::fromStdString(row.curve)));
    for (int c = 0; c < 4; ++c) table_->setItem(int(i), 2 + c, new QTableWidgetItem(QString::number(values[c], 'f', 2)));
  }
  const auto& volumes = r.segments.volumes;
  segmentTable_->setVisible(!volumes.empty());
  segmentTable_->setRowCount(int(volumes.size()));
  for (size_t i = 0; i < volumes.size(); ++i) {
    segmentTable_->setItem(int(i), 0, new QTableWidgetItem(QString::fromStdString(volumes[i].name)));
    segmentTable_->setItem(int(i), 1, new QTableWidgetItem(QString::number(volumes[i].sourceML, 'f', 1)));
    segmentTable_->setItem(int(i), 2, new QTableWidgetItem(QString::number(volumes[i].targetML, 'f', 1)));
  }
  QPixmap pixmap;
  if (!r.chartPng.empty()) pixmap.loadFromData(r.chartPng.data(), uint(r.chartPng.size()), "PNG");
  chart_->setPixmap(pixmap.isNull() ? QPixmap()
                                    : pixmap.scaledToWidth(std::min(pixmap.width(), std::max(320, width() - 20)),
                                                           Qt::SmoothTransformation));
  chart_->setText(pixmap.isNull() ? tr("Tick the source's own curves to compare the projection with them.") : QString());
  saveChart_->setEnabled(!pixmap.isNull());
  QStringList notes;
  for (const auto& w : r.study.warnings) notes << tr("warning: ") + QString::fromStdString(w);
  notes << tr("%1 curves projected %2 in %3 s")
               .arg(r.study.subsets.empty() ? 0 : int(r.study.subsets.front().projected.size()))
               .arg(r.study.throughReference ? tr("through the reference") : tr("directly"))
               .arg(r.seconds, 0, 'f', 2);
  notes_->setText(notes.join("\n"));
  context_->showStatus(tr("Resection projection done in %1 s").arg(r.seconds, 0, 'f', 2));
}

bool ResectionProjectionPanel::saveChart(const QString& path) {
  try {
    if (!last_) throw std::invalid_argument("no chart yet: run the projection first");
    ResectionProjectionLogic::saveChart(*last_, path.toStdString());
  } catch (const std::exception& e) {
    context_->showError(tr("Save chart"), QString::fromStdString(e.what()));
    return false;
  }
  context_->showStatus(tr("Chart saved to %1").arg(path));
  return true;
}

void ResectionProjectionPanel::chooseChartFile() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Save chart"), QStringLiteral("projection-chart.png"),
                                                    tr("PNG image (*.png);;SVG drawing (*.svg)"));
  if (!path.isEmpty()) saveChart(path);
}

} // namespace hepatica
