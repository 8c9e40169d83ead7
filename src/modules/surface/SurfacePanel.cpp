#include "SurfacePanel.h"

#include <memory>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPointer>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "SurfaceLogic.h"
#include "common/NodeComboBox.h"
#include "common/PanelWidgets.h"
#include "common/SceneObserver.h"
#include "scene/ModelNode.h"
#include "scene/SegmentationNode.h"
#include "shell/ModuleContext.h"
#include "shell/TaskRunner.h"

namespace hepatica {

namespace {
constexpr const char* kAllSegments = "*"; // no segment ID looks like this

// Spheres and registration results of the Spherical Mapping module are outputs, not livers.
bool preparable(const DisplayableNode* n) {
  if (SegmentationNode::SafeDownCast(const_cast<DisplayableNode*>(n))) return true;
  return ModelNode::SafeDownCast(const_cast<DisplayableNode*>(n)) && !n->hasAttribute("mapping.sphereOf") &&
         !n->hasAttribute("mapping.registeredOnto");
}
} // namespace

SurfacePanel::SurfacePanel(SurfaceLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  Scene* scene = context->scene();
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  input_ = new NodeComboBox<DisplayableNode>(scene, this);
  input_->setObjectName("inputCombo");
  input_->setFilter(preparable);
  input_->setToolTip(tr("A model (mesh file) or a segmentation (its surface is made from the voxels)"));
  segment_ = new QComboBox(this);
  segment_->setObjectName("segmentCombo");
  repair_ = new QCheckBox(tr("Repair defects"), this);
  repair_->setObjectName("repairCheck");
  repair_->setChecked(true);
  repair_->setToolTip(tr("Duplicate and degenerate faces, smaller pieces, self-intersections, holes, orientation; "
                         "off: a surface with any defect is refused"));
  volumetric_ = new QCheckBox(tr("Voxel rebuild for large folds"), this);
  volumetric_->setObjectName("volumetricCheck");
  volumetric_->setToolTip(tr("Where cutting out self-intersections would lose over 3 % of the area, rebuild the "
                             "surface from a voxelisation instead of refusing"));
  cutHandles_ = new QCheckBox(tr("Cut handles with loops up to"), this);
  cutHandles_->setObjectName("cutHandlesCheck");
  cutHandles_->setToolTip(tr("A surface with tunnels (genus > 0): cut each handle along its shortest loop and close "
                             "both sides, if that loop is at most this long; longer ones are refused"));
  maxHandleLoop_ = new QDoubleSpinBox(this);
  maxHandleLoop_->setObjectName("maxHandleLoopSpin");
  maxHandleLoop_->setRange(0.0, 1000.0);
  maxHandleLoop_->setDecimals(0);
  maxHandleLoop_->setSuffix(tr(" mm"));
  maxHandleLoop_->setValue(SurfaceParameters().maxHandleLoop);
  smoothing_ = new QSpinBox(this);
  smoothing_->setObjectName("smoothingSpin");
  smoothing_->setRange(0, 500);
  smoothing_->setSpecialValueText(tr("none"));
  smoothing_->setToolTip(tr("Windowed-sinc iterations; the volume is kept"));
  vertices_ = new QSpinBox(this);
  vertices_->setObjectName("verticesSpin");
  vertices_->setRange(0, 2000000);
  vertices_->setSingleStep(1000);
  vertices_->setValue(12000);
  vertices_->setSpecialValueText(tr("keep the resolution"));
  edgeLength_ = new QDoubleSpinBox(this);
  edgeLength_->setObjectName("edgeLengthSpin");
  edgeLength_->setRange(0.0, 100.0);
  edgeLength_->setDecimals(2);
  edgeLength_->setSuffix(tr(" mm"));
  edgeLength_->setSpecialValueText(tr("from the vertex count"));
  hideInput_ = new QCheckBox(tr("Hide the input"), this);
  hideInput_->setObjectName("hideInputCheck");
  hideInput_->setChecked(true);
  form->addRow(tr("Input:"), input_);
  form->addRow(tr("Segment:"), segment_);
  form->addRow(QString(), repair_);
  form->addRow(QString(), volumetric_);
  form->addRow(cutHandles_, maxHandleLoop_);
  form->addRow(tr("Smoothing:"), smoothing_);
  form->addRow(tr("Remesh to vertices:"), vertices_);
  form->addRow(tr("or edge length:"), edgeLength_);
  form->addRow(QString(), hideInput_);
  layout->addLayout(form);

  check_ = new QPushButton(tr("Check"), this);
  check_->setObjectName("checkButton");
  check_->setToolTip(tr("List the defects of the input without changing it"));
  layout->addWidget(check_);
  const RunCancelButtons buttons = addRunCancelRow(this, layout, context->tasks());
  run_ = buttons.run;
  cancel_ = buttons.cancel;
  message_ = new QLabel(this);
  message_->setObjectName("messageLabel");
  message_->setWordWrap(true);
  layout->addWidget(message_);
  report_ = addReportTable(this, layout);

  connect(input_, &QComboBox::currentIndexChanged, this, &SurfacePanel::fillSegments);
  connect(repair_, &QCheckBox::toggled, volumetric_, &QWidget::setEnabled);
  connect(repair_, &QCheckBox::toggled, cutHandles_, &QWidget::setEnabled);
  connect(repair_, &QCheckBox::toggled, maxHandleLoop_, &QWidget::setEnabled);
  connect(check_, &QPushButton::clicked, this, &SurfacePanel::check);
  connect(run_, &QPushButton::clicked, this, &SurfacePanel::run);
  connect(context->tasks(), &TaskRunner::finished, this, [this] {
    run_->setEnabled(true);
    cancel_->setEnabled(false);
  });
  // Segments added or renamed in the Segment Editor show up here.
  segmentsObserver_ = new SceneObserver(scene, [this](unsigned long event, Node* node) {
    if (event == Scene::NodeModifiedEvent && node && node == input_->currentNode()) fillSegments();
  });
  fillSegments();
}

SurfacePanel::~SurfacePanel() { delete segmentsObserver_; }

void SurfacePanel::fillSegments() {
  const QString current = segment_->currentData().toString();
  segment_->clear();
  auto* seg = SegmentationNode::SafeDownCast(input_->currentNode());
  segment_->setEnabled(seg != nullptr);
  if (!seg) return;
  segment_->addItem(tr("all segments together"), QString::fromLatin1(kAllSegments));
  for (const Segment& s : seg->segments()) segment_->addItem(QString::fromStdString(s.name), QString::fromStdString(s.id));
  // A liver segment is what a user prepares most of the time.
  int i = current.isEmpty() ? -1 : segment_->findData(current);
  if (i < 0) i = segment_->findText("liver", Qt::MatchFixedString);
  if (i < 0 && segment_->count() == 2) i = 1;
  segment_->setCurrentIndex(std::max(i, 0));
}

SurfaceParameters SurfacePanel::parameters() const {
  SurfaceParameters p;
  if (input_->currentNode()) p.inputID = input_->currentNode()->id();
  const QString segment = segment_->currentData().toString();
  if (segment_->isEnabled() && segment != kAllSegments) p.segmentID = segment.toStdString();
  p.repair = repair_->isChecked();
  p.volumetric = volumetric_->isChecked();
  p.cutHandles = cutHandles_->isChecked();
  p.maxHandleLoop = maxHandleLoop_->value();
  p.smoothingIterations = smoothing_->value();
  p.targetVertices = vertices_->value();
  p.targetEdgeLength = edgeLength_->value();
  p.hideInput = hideInput_->isChecked();
  return p;
}

void SurfacePanel::showRows(const std::vector<std::pair<std::string, std::string>>& rows) {
  report_->setRowCount(int(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    report_->setItem(int(i), 0, new QTableWidgetItem(QString::fromStdString(rows[i].first)));
    report_->setItem(int(i), 1, new QTableWidgetItem(QString::fromStdString(rows[i].second)));
  }
  report_->resizeColumnToContents(0);
}

void SurfacePanel::check() {
  try {
    const auto defects = logic_->check(parameters());
    if (defects.empty()) {
      message_->setText(tr("No defects: one closed, outward-oriented genus-0 surface, ready for mapping "
                           "(remesh it to 12,000 vertices for the paper's resolution)."));
      showRows({});
      return;
    }
    message_->setText(tr("%n defect(s): press Run with 'Repair defects' ticked.", nullptr, int(defects.size())));
    std::vector<std::pair<std::string, std::string>> rows;
    for (const auto& d : defects) rows.push_back({"defect", d});
    showRows(rows);
  } catch (const std::exception& e) {
    context_->showError(tr("Surface"), QString::fromStdString(e.what()));
  }
}

void SurfacePanel::run() {
  std::shared_ptr<const SurfaceInput> in;
  try {
    in = std::make_shared<const SurfaceInput>(logic_->gather(parameters()));
  } catch (const std::exception& e) {
    context_->showError(tr("Surface"), QString::fromStdString(e.what()));
    return;
  }
  QPointer<SurfacePanel> self(this);
  SurfaceLogic* logic = logic_;
  const bool started = context_->tasks()->run(tr("Preparing surface"), [in, self, logic](Progress& progress) {
    auto r = std::make_shared<const SurfaceResult>(SurfaceLogic::compute(*in, progress));
    return TaskRunner::Apply([in, r, self, logic] {
      const std::string id = logic->apply(*in, *r);
      if (!self) return;
      self->showRows(SurfaceLogic::reportRows(*r));
      self->message_->setText(tr("Added '%1': %2 vertices, genus %3 - place its landmarks in the Landmarks module.")
                                  .arg(QString::fromStdString(self->context_->scene()->nodeByID(id)->name()))
                                  .arg(r->preparation.topology.vertices)
                                  .arg(r->preparation.topology.genus()));
      self->context_->showStatus(tr("Surface prepared in %1 s").arg(r->preparation.seconds, 0, 'f', 2));
    });
  });
  if (!started) {
    context_->showError(tr("Surface"), tr("Another operation is running; wait for it or cancel it."));
    return;
  }
  message_->clear();
  run_->setEnabled(false);
  cancel_->setEnabled(true);
}

} // namespace hepatica
