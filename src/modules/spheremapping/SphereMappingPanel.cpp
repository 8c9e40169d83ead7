#include "SphereMappingPanel.h"

#include <memory>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPointer>
#include <QPushButton>
#include <QScrollArea>
#include <QTableWidget>
#include <QVBoxLayout>

#include "HistogramWidget.h"
#include "SphereMappingLogic.h"
#include "common/NodeComboBox.h"
#include "common/PanelWidgets.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "shell/ModuleContext.h"
#include "shell/TaskRunner.h"
#include "common/ViewsAdapter.h"
#if __has_include("views/ThreeDView.h")
#include <vtkRenderer.h>

#include "views/ThreeDView.h"
#endif

namespace hepatica {

struct SphereMappingPanel::Histograms {
  std::vector<double> sourceEdges, targetEdges;
  std::vector<int> source, target;
};

SphereMappingPanel::SphereMappingPanel(SphereMappingLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context), histograms_(new Histograms),
      last_(new SphereMappingNodes) {
  Scene* scene = context->scene();
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  sourceModel_ = new NodeComboBox<ModelNode>(scene, this);
  targetModel_ = new NodeComboBox<ModelNode>(scene, this);
  sourceLandmarks_ = new NodeComboBox<MarkupsNode>(scene, this);
  targetLandmarks_ = new NodeComboBox<MarkupsNode>(scene, this);
  sourceModel_->setObjectName("sourceModelCombo");
  targetModel_->setObjectName("targetModelCombo");
  sourceLandmarks_->setObjectName("sourceLandmarksCombo");
  targetLandmarks_->setObjectName("targetLandmarksCombo");
  // Spheres and registered results are outputs, not inputs.
  const auto notResult = [](const ModelNode* m) {
    return !m->hasAttribute("mapping.sphereOf") && !m->hasAttribute("mapping.registeredOnto");
  };
  sourceModel_->setFilter(notResult);
  targetModel_->setFilter(notResult);
  const auto pointList = [](const MarkupsNode* n) { return n->type() == MarkupsNode::Type::PointList; };
  sourceLandmarks_->setFilter(pointList);
  targetLandmarks_->setFilter(pointList);
  subset_ = new QLineEdit(this);
  subset_->setObjectName("subsetEdit");
  subset_->setPlaceholderText(tr("all shared labels, or e.g. 1,2,3,4,10"));
  gamma_ = new QDoubleSpinBox(this);
  gamma_->setObjectName("gammaSpin");
  gamma_->setRange(0.01, 1e4);
  gamma_->setDecimals(2);
  gamma_->setValue(10.0);
  display_ = new QComboBox(this);
  display_->setObjectName("displayCombo");
  display_->addItem(tr("In two 3D views"), int(MappingDisplay::SeparateViews));
  display_->addItem(tr("Side by side in one 3D view"), int(MappingDisplay::SideBySide));
  // What the two 3D views show (after a run in two views).
  const QList<QPair<QString, MappingShown>> shownChoices = {
      {tr("Source sphere"), MappingShown::SourceSphere}, {tr("Target sphere"), MappingShown::TargetSphere},
      {tr("Source liver"), MappingShown::SourceLiver},   {tr("Target liver"), MappingShown::TargetLiver},
      {tr("Registered source"), MappingShown::Registered}};
  leftView_ = new QComboBox(this);
  rightView_ = new QComboBox(this);
  leftView_->setObjectName("leftViewCombo");
  rightView_->setObjectName("rightViewCombo");
  for (const auto& [text, what] : shownChoices) leftView_->addItem(text, int(what)), rightView_->addItem(text, int(what));
  rightView_->setCurrentIndex(1);
  auto* viewsRow = new QHBoxLayout;
  viewsRow->addWidget(leftView_);
  viewsRow->addWidget(rightView_);
  form->addRow(tr("Source model:"), sourceModel_);
  form->addRow(tr("Source landmarks:"), sourceLandmarks_);
  form->addRow(tr("Target model:"), targetModel_);
  form->addRow(tr("Target landmarks:"), targetLandmarks_);
  form->addRow(tr("Landmark subset:"), subset_);
  form->addRow(tr("γ (landmark weight):"), gamma_);
  form->addRow(tr("Show results:"), display_);
  form->addRow(tr("Left | right 3D view:"), viewsRow);
  layout->addLayout(form);

  const RunCancelButtons buttons = addRunCancelRow(this, layout, context->tasks());
  run_ = buttons.run;
  cancel_ = buttons.cancel;

  histogramOf_ = new QComboBox(this);
  histogramOf_->addItems({tr("Source map"), tr("Target map")});
  histogram_ = new HistogramWidget(this);
  histogram_->setObjectName("histogramWidget");
  layout->addWidget(histogramOf_);
  layout->addWidget(histogram_);
  report_ = addReportTable(this, layout);
  notes_ = new QLabel(this);
  notes_->setObjectName("notesLabel");
  notes_->setWordWrap(true);
  notes_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  // FLASH's warnings name every landmark: scrolled, so the report stays readable.
  auto* notesArea = new QScrollArea(this);
  notesArea->setWidget(notes_);
  notesArea->setWidgetResizable(true);
  notesArea->setFrameShape(QFrame::NoFrame);
  notesArea->setMaximumHeight(110);
  layout->addWidget(notesArea);

  connect(run_, &QPushButton::clicked, this, &SphereMappingPanel::run);
  connect(histogramOf_, &QComboBox::currentIndexChanged, this, &SphereMappingPanel::showHistogram);
  connect(leftView_, &QComboBox::currentIndexChanged, this, &SphereMappingPanel::showInViews);
  connect(rightView_, &QComboBox::currentIndexChanged, this, &SphereMappingPanel::showInViews);
  connect(sourceModel_, &QComboBox::currentIndexChanged, this,
          [this] { selectLandmarksOf(context_->scene(), sourceModel_, sourceLandmarks_); });
  connect(targetModel_, &QComboBox::currentIndexChanged, this,
          [this] { selectLandmarksOf(context_->scene(), targetModel_, targetLandmarks_); });
  connect(context->tasks(), &TaskRunner::finished, this, [this] {
    run_->setEnabled(true);
    cancel_->setEnabled(false);
  });
  if (targetModel_->count() > 1) targetModel_->setCurrentIndex(1);
  selectLandmarksOf(context_->scene(), sourceModel_, sourceLandmarks_);
  selectLandmarksOf(context_->scene(), targetModel_, targetLandmarks_);
}

SphereMappingPanel::~SphereMappingPanel() {
  delete histograms_;
  delete last_;
}

void SphereMappingPanel::run() {
  SphereMappingParameters p;
  auto id = [](auto* combo) { return combo->currentNode() ? combo->currentNode()->id() : std::string(); };
  p.sourceModelID = id(sourceModel_);
  p.targetModelID = id(targetModel_);
  p.sourceLandmarksID = id(sourceLandmarks_);
  p.targetLandmarksID = id(targetLandmarks_);
  p.subset = subset_->text().toStdString();
  p.gamma = gamma_->value();
  p.display = MappingDisplay(display_->currentData().toInt());
  std::shared_ptr<const SphereMappingInput> in;
  try {
    in = std::make_shared<const SphereMappingInput>(logic_->gather(p));
  } catch (const std::exception& e) {
    context_->showError(tr("Spherical mapping"), QString::fromStdString(e.what()));
    return;
  }
  QPointer<SphereMappingPanel> self(this);
  SphereMappingLogic* logic = logic_;
  const bool started = context_->tasks()->run(tr("Spherical mapping"), [in, self, logic](Progress& progress) {
    auto r = std::make_shared<const SphereMappingResult>(SphereMappingLogic::compute(*in, progress));
    return TaskRunner::Apply([in, r, self, logic] {
      const SphereMappingNodes ids = logic->apply(*in, *r);
      if (self) self->showResult(*r, ids, in->parameters.display == MappingDisplay::SeparateViews);
    });
  });
  if (!started) {
    context_->showError(tr("Spherical mapping"), tr("Another operation is running; wait for it or cancel it."));
    return;
  }
  run_->setEnabled(false);
  cancel_->setEnabled(true);
}

namespace {
std::string shownID(const SphereMappingNodes& ids, MappingShown what) {
  switch (what) {
    case MappingShown::SourceSphere: return ids.sourceSphereID;
    case MappingShown::TargetSphere: return ids.targetSphereID;
    case MappingShown::SourceLiver: return ids.sourceModelID;
    case MappingShown::TargetLiver: return ids.targetModelID;
    case MappingShown::Registered: return ids.registeredID;
  }
  return {};
}

// Each 3D view framed on what it was chosen to show: the unit spheres are
// lost in a camera that also frames the livers, seeds or volumes (in mm)
// other nodes still show in every 3D view.
void frameThreeDViews(ModuleContext* context, Scene* scene, const SphereMappingNodes& ids, MappingShown left,
                      MappingShown right) {
#ifdef HEPATICA_HAVE_VIEW_LAYOUT
  if (!views::available(context)) return;
  for (ThreeDView* v : context->views()->threeDViews()) {
    const MappingShown what = v->viewName() == kRightThreeDView ? right : left;
    auto* model = ModelNode::SafeDownCast(scene->nodeByID(shownID(ids, what)));
    if (!model || !model->polyData() || model->polyData()->GetNumberOfPoints() == 0) {
      v->resetCamera();
      continue;
    }
    double b[6];
    model->polyData()->GetBounds(b);
    v->renderer()->ResetCamera(b);
    v->requestRender();
  }
#else
  (void)context, (void)scene, (void)ids, (void)left, (void)right;
#endif
}
} // namespace

void SphereMappingPanel::showInViews() {
  if (last_->sourceSphereID.empty()) return;
  const auto left = MappingShown(leftView_->currentData().toInt()), right = MappingShown(rightView_->currentData().toInt());
  logic_->showInViews(*last_, left, right);
  frameThreeDViews(context_, context_->scene(), *last_, left, right);
}

void SphereMappingPanel::showResult(const SphereMappingResult& r, const SphereMappingNodes& ids, bool separateViews) {
  *last_ = separateViews ? ids : SphereMappingNodes{};
  if (separateViews) {
    Scene* scene = context_->scene();
    if (scene->layout().rfind("dual3d", 0) != 0) scene->setLayout("dual3d");
    // apply() showed the default pair; other choices are a step of their own.
    const auto left = MappingShown(leftView_->currentData().toInt()), right = MappingShown(rightView_->currentData().toInt());
    if (left != MappingShown::SourceSphere || right != MappingShown::TargetSphere) logic_->showInViews(ids, left, right);
    frameThreeDViews(context_, scene, ids, left, right);
  }
  const auto rows = SphereMappingLogic::reportRows(r);
  report_->setRowCount(int(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    report_->setItem(int(i), 0, new QTableWidgetItem(QString::fromStdString(rows[i].first)));
    report_->setItem(int(i), 1, new QTableWidgetItem(QString::fromStdString(rows[i].second)));
  }
  report_->resizeColumnToContents(0);
  histograms_->sourceEdges = r.sourceQuality.histogramEdges;
  histograms_->source = r.sourceQuality.histogramCounts;
  histograms_->targetEdges = r.targetQuality.histogramEdges;
  histograms_->target = r.targetQuality.histogramCounts;
  showHistogram();
  QStringList notes;
  for (const auto& w : r.warnings) notes << tr("warning: ") + QString::fromStdString(w);
  for (const auto& n : r.notes) notes << QString::fromStdString(n);
  notes_->setText(notes.join("\n"));
  context_->showStatus(tr("Spherical mapping done in %1 s").arg(r.seconds, 0, 'f', 2));
}

void SphereMappingPanel::showHistogram() {
  const bool source = histogramOf_->currentIndex() == 0;
  histogram_->setHistogram(source ? histograms_->sourceEdges : histograms_->targetEdges,
                           source ? histograms_->source : histograms_->target,
                           source ? tr("Angle distortion, source") : tr("Angle distortion, target"));
}

} // namespace hepatica
