#include "ReviewPanel.h"

#include <cmath>

#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>

#include "common/NodeComboBox.h"
#include "common/SceneObserver.h"
#include "common/ViewsAdapter.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "shell/ModuleContext.h"
#include "shell/TaskRunner.h"

namespace hepatica {

namespace {
QTableWidgetItem* cell(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}
QString number(double v, int decimals) {
  return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("∞");
}
} // namespace

ReviewPanel::ReviewPanel(ReviewLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  auto* inputs = new QGroupBox(tr("Compare"), this);
  auto* form = new QFormLayout(inputs);
  segmentation_ = new NodeComboBox<SegmentationNode>(logic_->scene(), inputs);
  segmentation_->setObjectName(QStringLiteral("reviewSegmentation"));
  segment_ = new QComboBox(inputs);
  segment_->setObjectName(QStringLiteral("reviewSegment"));
  reference_ = new QComboBox(inputs);
  reference_->setObjectName(QStringLiteral("reviewReference"));
  reference_->setToolTip(tr("A segmentation or a label map volume on the same voxel grid"));
  referenceLabel_ = new QComboBox(inputs);
  referenceLabel_->setObjectName(QStringLiteral("reviewReferenceLabel"));
  form->addRow(tr("Segmentation:"), segmentation_);
  form->addRow(tr("Segment:"), segment_);
  form->addRow(tr("Reference:"), reference_);
  form->addRow(tr("Reference label:"), referenceLabel_);

  compute_ = new QPushButton(tr("Compute"), this);
  compute_->setObjectName(QStringLiteral("reviewCompute"));
  jump_ = new QPushButton(tr("Jump to largest error"), this);
  jump_->setObjectName(QStringLiteral("reviewJump"));
  jump_->setEnabled(false);
  clear_ = new QPushButton(tr("Clear"), this);
  clear_->setObjectName(QStringLiteral("reviewClear"));
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(compute_);
  buttons->addWidget(jump_);
  buttons->addWidget(clear_);

  table_ = new QTableWidget(RowCount, 3, this);
  table_->setObjectName(QStringLiteral("reviewMetrics"));
  table_->setHorizontalHeaderLabels({tr("Error"), tr("Unit"), tr("Score")});
  table_->setVerticalHeaderLabels({tr("VOE"), tr("RVD"), tr("ASD"), tr("RMSD"), tr("MSD"), tr("Total")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->setMinimumHeight(table_->verticalHeader()->length() + table_->horizontalHeader()->height() + 6);
  summary_ = new QLabel(this);
  summary_->setObjectName(QStringLiteral("reviewSummary"));
  summary_->setWordWrap(true);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(inputs);
  layout->addLayout(buttons);
  layout->addWidget(table_);
  layout->addWidget(summary_);
  layout->addStretch();

  connect(segmentation_, &QComboBox::currentIndexChanged, this, &ReviewPanel::refillSegments);
  connect(reference_, &QComboBox::currentIndexChanged, this, &ReviewPanel::refillReferenceLabels);
  connect(compute_, &QPushButton::clicked, this, &ReviewPanel::compute);
  connect(jump_, &QPushButton::clicked, this, &ReviewPanel::jumpToLargestError);
  connect(clear_, &QPushButton::clicked, this, [this] {
    logic_->clear();
    clearTable();
  });
  observer_ = std::make_unique<SceneObserver>(logic_->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
  refillSegments();
  refillReferences();
  clearTable();
}

ReviewPanel::~ReviewPanel() = default;

void ReviewPanel::refillSegments() {
  SegmentationNode* seg = segmentation_->currentNode();
  const QString current = segment_->currentData().toString();
  QSignalBlocker block(segment_);
  segment_->clear();
  if (seg)
    for (const Segment& s : seg->segments()) segment_->addItem(QString::fromStdString(s.name), QString::fromStdString(s.id));
  const int i = segment_->findData(current);
  segment_->setCurrentIndex(i >= 0 ? i : (segment_->count() ? 0 : -1));
}

void ReviewPanel::refillReferences() {
  // Segmentations and integer label volumes; the helper nodes stay out.
  const QString current = reference_->currentData().toString();
  {
    QSignalBlocker block(reference_);
    reference_->clear();
    for (Node* n : logic_->scene()->nodes()) {
      if (n->hideFromEditors()) continue;
      if (SegmentationNode::SafeDownCast(n))
        reference_->addItem(QString::fromStdString(n->name()), QString::fromStdString(n->id()));
      else if (auto* v = VolumeNode::SafeDownCast(n); v && !ReviewLogic::labelValues(*v).empty())
        reference_->addItem(tr("%1 (label map)").arg(QString::fromStdString(n->name())), QString::fromStdString(n->id()));
    }
    int i = reference_->findData(current);
    if (i < 0) {
      // A different node than the one reviewed: the ground truth is usually another node.
      const QString seg = segmentation_->currentNode() ? QString::fromStdString(segmentation_->currentNode()->id()) : QString();
      for (int k = 0; k < reference_->count() && i < 0; ++k)
        if (reference_->itemData(k).toString() != seg) i = k;
    }
    reference_->setCurrentIndex(i >= 0 ? i : (reference_->count() ? 0 : -1));
  }
  refillReferenceLabels();
}

void ReviewPanel::refillReferenceLabels() {
  const QString current = referenceLabel_->currentData().toString();
  QSignalBlocker block(referenceLabel_);
  referenceLabel_->clear();
  Node* n = logic_->scene()->nodeByID(reference_->currentData().toString().toStdString());
  if (auto* seg = SegmentationNode::SafeDownCast(n)) {
    for (const Segment& s : seg->segments()) referenceLabel_->addItem(QString::fromStdString(s.name), QString::fromStdString(s.id));
  } else if (auto* v = VolumeNode::SafeDownCast(n)) {
    referenceLabel_->addItem(tr("any nonzero"), QStringLiteral("0"));
    for (int label : ReviewLogic::labelValues(*v)) referenceLabel_->addItem(QString::number(label), QString::number(label));
  }
  int i = referenceLabel_->findData(current);
  if (i < 0) i = referenceLabel_->findText(segment_->currentText()); // same name as the reviewed segment
  referenceLabel_->setCurrentIndex(i >= 0 ? i : (referenceLabel_->count() ? 0 : -1));
}

void ReviewPanel::onSceneEvent(unsigned long event, Node* node) {
  if (event == Scene::StartBatchProcessEvent) batch_ = true;
  if (event == Scene::EndBatchProcessEvent) batch_ = false;
  if (batch_) return;
  if (node && (node->hideFromEditors() || (!SegmentationNode::SafeDownCast(node) && !VolumeNode::SafeDownCast(node))))
    return;
  if (event == Scene::NodeAddedEvent || event == Scene::NodeRemovedEvent || event == Scene::EndBatchProcessEvent)
    refillReferences();
  if (event == Scene::NodeModifiedEvent || event == Scene::EndBatchProcessEvent) {
    if (node == segmentation_->currentNode() || event == Scene::EndBatchProcessEvent) refillSegments();
  }
}

ReviewLogic::Inputs ReviewPanel::inputs() const {
  ReviewLogic::Inputs in;
  if (SegmentationNode* seg = segmentation_->currentNode()) in.segmentationID = seg->id();
  in.segmentId = segment_->currentData().toString().toStdString();
  in.referenceID = reference_->currentData().toString().toStdString();
  Node* ref = logic_->scene()->nodeByID(in.referenceID);
  if (SegmentationNode::SafeDownCast(ref)) in.referenceSegmentId = referenceLabel_->currentData().toString().toStdString();
  else in.referenceLabel = referenceLabel_->currentData().toString().toInt();
  return in;
}

bool ReviewPanel::compute() {
  std::shared_ptr<ReviewLogic::Job> job;
  try {
    job = std::make_shared<ReviewLogic::Job>(logic_->prepare(inputs()));
  } catch (const std::exception& e) {
    context_->showError(tr("Review"), QString::fromUtf8(e.what()));
    return false;
  }
  const bool started = context_->tasks()->run(tr("Reviewing %1").arg(QString::fromStdString(job->description)),
                                              [this, job](Progress& progress) {
    auto result = std::make_shared<ReviewLogic::Result>(ReviewLogic::compute(*job, progress));
    return TaskRunner::Apply([this, job, result] {
      try {
        logic_->show(*job, *result);
        showResult(*result, job->segmentationGeometry);
      } catch (const std::exception& e) {
        context_->showError(tr("Review"), QString::fromUtf8(e.what()));
      }
    });
  });
  if (!started) context_->showStatus(tr("Another task is running; try again when it has finished."));
  return started;
}

void ReviewPanel::showResult(const ReviewLogic::Result& r, const ImageGeometry& geometry) {
  const SegmentationMetrics& m = r.metrics;
  const double errors[] = {m.voe, m.rvd, m.asd, m.rmsd, m.msd};
  const double scores[] = {m.scores.voe, m.scores.rvd, m.scores.asd, m.scores.rmsd, m.scores.msd};
  const QString units[] = {tr("%"), tr("%"), tr("mm"), tr("mm"), tr("mm")};
  for (int row = 0; row < Total; ++row) {
    table_->setItem(row, 0, cell(number(errors[row], 2)));
    table_->setItem(row, 1, cell(units[row]));
    table_->setItem(row, 2, cell(number(scores[row], 1)));
  }
  table_->setItem(Total, 0, cell(QString()));
  table_->setItem(Total, 1, cell(QString()));
  table_->setItem(Total, 2, cell(number(m.scores.total, 1)));
  Vec3 p;
  largestError_.reset();
  if (ReviewLogic::largestErrorPoint(r, geometry, p)) largestError_ = p;
  jump_->setEnabled(largestError_.has_value());
  summary_->setText(tr("Surface distance: mean |d| %1 mm, from %2 to %3 mm (colours span ±%4 mm). "
                       "%5 segmentation voxels, %6 reference voxels.")
                        .arg(r.distance.meanAbsolute, 0, 'f', 2)
                        .arg(r.distance.minimum, 0, 'f', 2)
                        .arg(r.distance.maximum, 0, 'f', 2)
                        .arg(r.colourRangeMM, 0, 'f', 1)
                        .arg(m.segmentationVoxels)
                        .arg(m.referenceVoxels));
}

void ReviewPanel::clearTable() {
  for (int row = 0; row < RowCount; ++row)
    for (int c = 0; c < 3; ++c) table_->setItem(row, c, cell(QString()));
  largestError_.reset();
  jump_->setEnabled(false);
  summary_->clear();
}

void ReviewPanel::jumpToLargestError() {
  if (largestError_ && views::jumpTo(context_, *largestError_))
    context_->showStatus(tr("Largest error at (%1, %2, %3) mm LPS")
                             .arg((*largestError_)[0], 0, 'f', 1)
                             .arg((*largestError_)[1], 0, 'f', 1)
                             .arg((*largestError_)[2], 0, 'f', 1));
}

} // namespace hepatica
