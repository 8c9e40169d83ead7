#include "SegmentEditorPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include "SegmentEditorLogic.h"
#include "SliceEditInteractor.h"
#include "common/NodeComboBox.h"
#include "common/SceneObserver.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "shell/ModuleContext.h"
#include "shell/TaskRunner.h"
#include "views/SliceView.h"
#include "views/ViewLayout.h"

namespace hepatica {

namespace {
QToolButton* toolButton(const QString& text, const QString& name, const QString& tip, QWidget* parent) {
  auto* b = new QToolButton(parent);
  b->setText(text);
  b->setObjectName(name);
  b->setToolTip(tip);
  b->setCheckable(true);
  b->setToolButtonStyle(Qt::ToolButtonTextOnly);
  b->setMinimumWidth(64);
  return b;
}
} // namespace

SegmentEditorPanel::SegmentEditorPanel(SegmentEditorLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  interactor_ = new SliceEditInteractor(logic_, this);
  summaryTimer_ = new QTimer(this);
  summaryTimer_->setSingleShot(true);
  summaryTimer_->setInterval(300); // counting voxels scans the grid: not at every dab
  connect(summaryTimer_, &QTimer::timeout, this, &SegmentEditorPanel::refreshSummary);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildTargetBox());
  layout->addWidget(buildToolBox());
  layout->addWidget(buildConstraintsBox());
  auto* history = new QHBoxLayout;
  undo_ = new QPushButton(tr("Undo"), this);
  undo_->setObjectName(QStringLiteral("undoButton"));
  redo_ = new QPushButton(tr("Redo"), this);
  redo_->setObjectName(QStringLiteral("redoButton"));
  history->addWidget(undo_);
  history->addWidget(redo_);
  layout->addLayout(history);
  hint_ = new QLabel(this);
  hint_->setWordWrap(true);
  layout->addWidget(hint_);
  layout->addStretch();

  connect(undo_, &QPushButton::clicked, this, [this] { logic_->scene()->undoStack().undo(); });
  connect(redo_, &QPushButton::clicked, this, [this] { logic_->scene()->undoStack().redo(); });
  connect(interactor_, &SliceEditInteractor::message, this, [this](const QString& m) { context_->showStatus(m); });
  connect(interactor_, &SliceEditInteractor::edited, this, [this](qulonglong n) {
    if (n) summaryTimer_->start();
  });
  observer_ = std::make_unique<SceneObserver>(logic_->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
  undoTag_ = logic_->scene()->AddObserver(Scene::UndoStackChangedEvent, this, &SegmentEditorPanel::refreshUndo);
  onSegmentationChanged();
  refreshUndo();
}

SegmentEditorPanel::~SegmentEditorPanel() {
  logic_->scene()->RemoveObserver(undoTag_);
  deactivate();
}

QWidget* SegmentEditorPanel::buildTargetBox() {
  auto* box = new QGroupBox(tr("Segmentation"), this);
  auto* form = new QFormLayout(box);
  segmentation_ = new NodeComboBox<SegmentationNode>(logic_->scene(), box);
  segmentation_->setObjectName(QStringLiteral("segmentationCombo"));
  auto* create = new QPushButton(tr("New"), box);
  create->setToolTip(tr("A new, empty segmentation on the grid of the background volume"));
  auto* row = new QHBoxLayout;
  row->addWidget(segmentation_, 1);
  row->addWidget(create);
  segment_ = new QComboBox(box);
  segment_->setObjectName(QStringLiteral("segmentCombo"));
  auto* add = new QPushButton(tr("Add"), box);
  add->setObjectName(QStringLiteral("addSegmentButton"));
  auto* segRow = new QHBoxLayout;
  segRow->addWidget(segment_, 1);
  segRow->addWidget(add);
  summary_ = new QLabel(box);
  summary_->setObjectName(QStringLiteral("segmentSummary"));
  form->addRow(tr("Segmentation:"), row);
  form->addRow(tr("Segment:"), segRow);
  form->addRow(summary_);
  connect(segmentation_, &QComboBox::currentIndexChanged, this, &SegmentEditorPanel::onSegmentationChanged);
  connect(segment_, &QComboBox::currentIndexChanged, this, &SegmentEditorPanel::onSegmentChanged);
  connect(create, &QPushButton::clicked, this, &SegmentEditorPanel::createSegmentation);
  connect(add, &QPushButton::clicked, this, [this] {
    SegmentationNode* seg = segmentation_->currentNode();
    if (!seg) return;
    const QString name = tr("Segment %1").arg(seg->segments().size() + 1);
    if (!logic_->addSegment(name.toStdString()).empty()) refillSegments();
  });
  return box;
}

QWidget* SegmentEditorPanel::buildToolBox() {
  auto* box = new QGroupBox(tr("Tools"), this);
  auto* layout = new QVBoxLayout(box);
  auto* tools = new QHBoxLayout;
  paint_ = toolButton(tr("Paint"), QStringLiteral("paintTool"), tr("Drag to paint the segment"), box);
  erase_ = toolButton(tr("Erase"), QStringLiteral("eraseTool"), tr("Drag to erase the segment"), box);
  scissors_ = toolButton(tr("Scissors"), QStringLiteral("scissorsTool"), tr("Drag an outline to cut or fill"), box);
  islands_ = toolButton(tr("Islands"), QStringLiteral("islandsTool"), tr("Click a piece of the segment to remove it"), box);
  for (QToolButton* b : {paint_, erase_, scissors_, islands_}) {
    tools->addWidget(b);
    connect(b, &QToolButton::clicked, this, [this, b] { onToolClicked(b); });
  }
  tools->addStretch();
  layout->addLayout(tools);

  auto* form = new QFormLayout;
  diameter_ = new QDoubleSpinBox(box);
  diameter_->setObjectName(QStringLiteral("brushDiameter"));
  diameter_->setRange(0.5, 100);
  diameter_->setDecimals(1);
  diameter_->setSuffix(tr(" mm"));
  diameter_->setValue(logic_->brushDiameterMM());
  sphere_ = new QCheckBox(tr("3D brush (sphere through the slices)"), box);
  sphere_->setObjectName(QStringLiteral("brushSphere"));
  scissorsOperation_ = new QComboBox(box);
  scissorsOperation_->setObjectName(QStringLiteral("scissorsOperation"));
  scissorsOperation_->addItems({tr("Erase inside"), tr("Erase outside"), tr("Fill inside")});
  scissorsExtent_ = new QComboBox(box);
  scissorsExtent_->setObjectName(QStringLiteral("scissorsExtent"));
  scissorsExtent_->addItems({tr("This slice"), tr("All slices (along the view normal)")});
  auto* largest = new QPushButton(tr("Keep largest island"), box);
  largest->setObjectName(QStringLiteral("keepLargestIsland"));
  form->addRow(tr("Brush diameter:"), diameter_);
  form->addRow(sphere_);
  form->addRow(tr("Scissors:"), scissorsOperation_);
  form->addRow(tr("Scissors extent:"), scissorsExtent_);
  form->addRow(largest);
  layout->addLayout(form);

  connect(diameter_, &QDoubleSpinBox::valueChanged, this, &SegmentEditorPanel::applyOptions);
  connect(sphere_, &QCheckBox::toggled, this, &SegmentEditorPanel::applyOptions);
  connect(scissorsOperation_, &QComboBox::currentIndexChanged, this, &SegmentEditorPanel::applyOptions);
  connect(scissorsExtent_, &QComboBox::currentIndexChanged, this, &SegmentEditorPanel::applyOptions);
  connect(largest, &QPushButton::clicked, this, [this] {
    const size_t removed = logic_->keepLargestIsland();
    context_->showStatus(removed ? tr("Removed %1 voxels in smaller islands.").arg(removed)
                                 : tr("The segment is one island already."));
    refreshSummary();
  });
  applyOptions();
  return box;
}

QWidget* SegmentEditorPanel::buildConstraintsBox() {
  auto* box = new QGroupBox(tr("Anatomical constraints"), this);
  auto* form = new QFormLayout(box);
  ct_ = new NodeComboBox<VolumeNode>(logic_->scene(), box);
  ct_->setObjectName(QStringLiteral("constraintsVolume"));
  ct_->setToolTip(tr("The CT on the segmentation's grid: keeps bright large holes (the IVC) open"));
  reapply_ = new QPushButton(tr("Re-apply anatomical constraints"), box);
  reapply_->setObjectName(QStringLiteral("reapplyConstraints"));
  reapply_->setToolTip(tr("After erasing e.g. the IVC on a few slices: inter-slice constraint, hole filling "
                          "and the largest component, as in the paper (§2.6)"));
  form->addRow(tr("CT:"), ct_);
  form->addRow(reapply_);
  connect(reapply_, &QPushButton::clicked, this, &SegmentEditorPanel::reapplyConstraints);
  return box;
}

void SegmentEditorPanel::activate() {
  if (ViewLayout* views = context_->views()) interactor_->attach(views->sliceViews());
}

void SegmentEditorPanel::deactivate() {
  interactor_->detach();
}

void SegmentEditorPanel::onSegmentationChanged() {
  SegmentationNode* seg = segmentation_->currentNode();
  if (seg && ct_) {
    // Its own CT is the natural choice for the hole rule.
    if (auto* v = seg->referenced<VolumeNode>(role::SegmentationOf)) ct_->setCurrentNode(v);
    else if (auto* r = seg->referenced<VolumeNode>(role::ReferenceVolume)) ct_->setCurrentNode(r);
  }
  refillSegments();
}

void SegmentEditorPanel::refillSegments() {
  SegmentationNode* seg = segmentation_->currentNode();
  const QString current = segment_->currentData().toString();
  {
    QSignalBlocker block(segment_);
    segment_->clear();
    if (seg)
      for (const Segment& s : seg->segments()) {
        QPixmap swatch(12, 12);
        swatch.fill(QColor::fromRgbF(s.color[0], s.color[1], s.color[2]));
        segment_->addItem(QIcon(swatch), QString::fromStdString(s.name), QString::fromStdString(s.id));
      }
    int i = segment_->findData(current);
    if (i < 0 && !logic_->segmentId().empty()) i = segment_->findData(QString::fromStdString(logic_->segmentId()));
    segment_->setCurrentIndex(i >= 0 ? i : (segment_->count() > 0 ? 0 : -1));
  }
  onSegmentChanged();
}

void SegmentEditorPanel::onSegmentChanged() {
  logic_->setTarget(segmentation_->currentNode(), segment_->currentData().toString().toStdString());
  const bool ok = logic_->hasTarget();
  for (QToolButton* b : {paint_, erase_, scissors_, islands_}) b->setEnabled(ok);
  reapply_->setEnabled(ok);
  hint_->setText(ok ? QString() : tr("Load or create a segmentation to edit."));
  refreshSummary();
}

void SegmentEditorPanel::onToolClicked(QToolButton* button) {
  // Exclusive, and a second click on the active tool switches it off.
  for (QToolButton* b : {paint_, erase_, scissors_, islands_})
    if (b != button) b->setChecked(false);
  using Tool = SliceEditInteractor::Tool;
  Tool tool = Tool::None;
  if (button->isChecked())
    tool = button == paint_ ? Tool::Paint : button == erase_ ? Tool::Erase : button == scissors_ ? Tool::Scissors : Tool::Islands;
  interactor_->setTool(tool);
}

void SegmentEditorPanel::applyOptions() {
  logic_->setBrushDiameterMM(diameter_->value());
  logic_->setBrushShape(sphere_->isChecked() ? BrushShape::Sphere : BrushShape::Disc);
  const int op = scissorsOperation_->currentIndex();
  interactor_->setScissors(op == 1 ? PolygonRegion::Outside : PolygonRegion::Inside,
                           scissorsExtent_->currentIndex() == 1 ? PolygonExtent::AllSlices : PolygonExtent::Slice,
                           op == 2 ? EditAction::Paint : EditAction::Erase);
}

void SegmentEditorPanel::refreshSummary() {
  SegmentationNode* seg = logic_->segmentation();
  if (!seg) {
    summary_->clear();
    return;
  }
  const std::string& id = logic_->segmentId();
  summary_->setText(tr("%1 voxels, %2 mL").arg(seg->voxelCount(id)).arg(seg->volumeML(id), 0, 'f', 1));
}

void SegmentEditorPanel::refreshUndo() {
  const UndoStack& u = logic_->scene()->undoStack();
  undo_->setEnabled(u.canUndo());
  redo_->setEnabled(u.canRedo());
  undo_->setToolTip(u.canUndo() ? tr("Undo %1").arg(QString::fromStdString(u.undoLabel())) : QString());
  redo_->setToolTip(u.canRedo() ? tr("Redo %1").arg(QString::fromStdString(u.redoLabel())) : QString());
}

void SegmentEditorPanel::onSceneEvent(unsigned long event, Node* node) {
  if (event == Scene::EndBatchProcessEvent) return refillSegments();
  if (logic_->scene()->isBatchProcessing()) return;
  if (event == Scene::NodeModifiedEvent && node && node == segmentation_->currentNode()) {
    // Segment list changes (names, colours, added/removed segments), not voxels.
    auto* seg = SegmentationNode::SafeDownCast(node);
    bool same = int(seg->segments().size()) == segment_->count();
    for (int i = 0; same && i < segment_->count(); ++i)
      same = segment_->itemData(i).toString().toStdString() == seg->segments()[i].id &&
             segment_->itemText(i).toStdString() == seg->segments()[i].name;
    if (!same) refillSegments();
    if (!logic_->inStroke()) summaryTimer_->start(); // undo/redo or another module changed it
  }
}

void SegmentEditorPanel::createSegmentation() {
  VolumeNode* volume = nullptr;
  if (ViewLayout* views = context_->views())
    for (SliceView* v : views->sliceViews())
      if (!volume) volume = v->backgroundVolume();
  if (!volume) volume = ct_->currentNode();
  if (!volume) {
    context_->showError(tr("New segmentation"), tr("Load a volume first: a segmentation takes its voxel grid."));
    return;
  }
  SegmentationNode* seg = logic_->createSegmentation(volume, "Liver");
  segmentation_->setCurrentNode(seg);
  refillSegments();
}

void SegmentEditorPanel::reapplyConstraints() {
  SegmentEditorLogic::ConstraintJob job;
  try {
    job = logic_->prepareConstraints(ct_->currentNode(), SegmentEditorLogic::defaultConstraints());
  } catch (const std::exception& e) {
    context_->showError(tr("Re-apply anatomical constraints"), QString::fromUtf8(e.what()));
    return;
  }
  const bool withCT = job.ct.size() > 0;
  auto shared = std::make_shared<SegmentEditorLogic::ConstraintJob>(std::move(job));
  const bool started = context_->tasks()->run(tr("Re-applying anatomical constraints"), [this, shared, withCT](Progress& progress) {
    auto result = std::make_shared<Mask>(SegmentEditorLogic::computeConstraints(*shared, 2, progress));
    return TaskRunner::Apply([this, shared, result, withCT] {
      try {
        const size_t changed = logic_->applyConstraints(*shared, *result);
        context_->showStatus(tr("Anatomical constraints re-applied: %1 voxels changed%2.")
                                 .arg(changed)
                                 .arg(withCT ? QString() : tr(" (no CT on the grid: holes filled without the IVC rule)")));
        refreshSummary();
      } catch (const std::exception& e) {
        context_->showError(tr("Re-apply anatomical constraints"), QString::fromUtf8(e.what()));
      }
    });
  });
  if (!started) context_->showStatus(tr("Another task is running; try again when it has finished."));
}

} // namespace hepatica
