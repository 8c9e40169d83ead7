#include "SeedsPanel.h"

#include <optional>

#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QPushButton>
#include <QShortcut>
#include <QTableWidget>
#include <QVBoxLayout>

#include "SeedViewInteractor.h"
#include "SeedsLogic.h"
#include "common/NodeComboBox.h"
#include "common/SceneObserver.h"
#include "common/ViewsAdapter.h"
#include "io/IOCommon.h"
#include "scene/MarkupsNode.h"
#include "scene/TransformNode.h"
#include "scene/VolumeNode.h"
#include "segmentation/LiverSegmentationPipeline.h"
#include "shell/ModuleContext.h"
#include "views/SliceView.h"
#include "views/ViewLayout.h"

namespace hepatica {

namespace {
QTableWidgetItem* readOnly(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

// The seed check of the default pipeline (window 9, -100 .. 300 HU).
const LiverSegmentationParameters& checkParameters() {
  static const LiverSegmentationParameters p = LiverSegmentationParameters::best();
  return p;
}
} // namespace

SeedsPanel::SeedsPanel(SeedsLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildInputBox());
  layout->addWidget(buildSeedBox(), 1);

  interactor_ = new SeedViewInteractor(logic_, [this] { return currentSeeds(); }, this);
  if (views::available(context_))
    for (SliceView* v : context_->views()->sliceViews()) interactor_->attach(v);
  connect(interactor_, &SeedViewInteractor::seedMoved, this, &SeedsPanel::warnAbout);
  connect(interactor_, &SeedViewInteractor::seedDeleted, this,
          [this](int i) { context_->showStatus(tr("Deleted seed %1").arg(i + 1)); });
  views::onPointPlaced(context_, this, [this](const Vec3& lps, const QString& view) {
    if (placing()) placeSeed(lps, view);
  });
  observer_ = std::make_unique<SceneObserver>(logic_->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
  refresh();
}

SeedsPanel::~SeedsPanel() {
  if (placing()) views::setPlacementMode(context_, false);
}

QWidget* SeedsPanel::buildInputBox() {
  auto* box = new QGroupBox(tr("Seed list"), this);
  volume_ = new NodeComboBox<VolumeNode>(logic_->scene(), box);
  volume_->setObjectName(QStringLiteral("seedsVolume"));
  volume_->setToolTip(tr("The CT the seeds are checked against (and that new seed lists belong to)"));
  list_ = new NodeComboBox<MarkupsNode>(logic_->scene(), box);
  list_->setObjectName(QStringLiteral("seedList"));
  list_->setFilter([](const MarkupsNode* m) { return SeedsLogic::isSeedList(m); });
  auto* create = new QPushButton(tr("New"), box);
  create->setObjectName(QStringLiteral("newSeedList"));
  create->setToolTip(tr("A new, empty seed list for the selected CT"));
  auto* listRow = new QHBoxLayout;
  listRow->addWidget(list_, 1);
  listRow->addWidget(create);
  auto* form = new QFormLayout(box);
  form->addRow(tr("CT:"), volume_);
  form->addRow(tr("Seeds:"), listRow);

  connect(create, &QPushButton::clicked, this, &SeedsPanel::newList);
  connect(volume_, &QComboBox::currentIndexChanged, this, &SeedsPanel::refresh);
  connect(list_, &QComboBox::currentIndexChanged, this, &SeedsPanel::refresh);
  return box;
}

QWidget* SeedsPanel::buildSeedBox() {
  auto* box = new QGroupBox(tr("Seeds"), this);
  place_ = new QPushButton(tr("Place seeds"), box);
  place_->setObjectName(QStringLiteral("placeSeedsButton"));
  place_->setCheckable(true);
  place_->setToolTip(tr("Click in a slice view to add a seed, drag a seed to move it, "
                        "Delete over a seed removes it"));
  summary_ = new QLabel(box);
  summary_->setObjectName(QStringLiteral("seedSummary"));
  table_ = new QTableWidget(0, ColumnCount, box);
  table_->setObjectName(QStringLiteral("seedTable"));
  table_->setHorizontalHeaderLabels({tr("Seed"), tr("L"), tr("P"), tr("S"), tr("HU"), tr("Check")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->setVisible(false);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(CheckColumn, QHeaderView::Stretch);
  auto* del = new QShortcut(QKeySequence::Delete, table_, nullptr, nullptr, Qt::WidgetShortcut);
  connect(del, &QShortcut::activated, this, &SeedsPanel::deleteSelectedSeeds);
  warnings_ = new QLabel(box);
  warnings_->setObjectName(QStringLiteral("seedWarnings"));
  warnings_->setWordWrap(true);
  warnings_->setStyleSheet(QStringLiteral("color: #b00000"));

  auto* remove = new QPushButton(tr("Delete"), box);
  remove->setObjectName(QStringLiteral("deleteSeedsButton"));
  auto* jump = new QPushButton(tr("Jump to seed"), box);
  auto* save = new QPushButton(tr("Save…"), box);
  auto* load = new QPushButton(tr("Load…"), box);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(jump);
  buttons->addWidget(remove);
  buttons->addStretch();
  buttons->addWidget(load);
  buttons->addWidget(save);

  auto* layout = new QVBoxLayout(box);
  layout->addWidget(place_);
  layout->addWidget(summary_);
  layout->addWidget(table_, 1);
  layout->addWidget(warnings_);
  layout->addLayout(buttons);

  connect(place_, &QPushButton::toggled, this, [this](bool on) {
    views::setPlacementMode(context_, on);
    interactor_->setPlacing(on);
  });
  connect(remove, &QPushButton::clicked, this, &SeedsPanel::deleteSelectedSeeds);
  connect(jump, &QPushButton::clicked, this, [this] {
    MarkupsNode* m = currentSeeds();
    int row = table_->currentRow();
    if (m && row >= 0 && row < m->pointCount()) views::jumpTo(context_, nodePointToWorld(m, m->point(row).position));
  });
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int) {
    MarkupsNode* m = currentSeeds();
    if (m && row < m->pointCount()) views::jumpTo(context_, nodePointToWorld(m, m->point(row).position));
  });
  connect(save, &QPushButton::clicked, this, &SeedsPanel::save);
  connect(load, &QPushButton::clicked, this, &SeedsPanel::load);
  return box;
}

VolumeNode* SeedsPanel::currentVolume() const { return volume_->currentNode(); }
MarkupsNode* SeedsPanel::currentSeeds() const { return list_->currentNode(); }
bool SeedsPanel::placing() const { return place_->isChecked(); }
void SeedsPanel::setPlacing(bool on) { place_->setChecked(on); }

void SeedsPanel::setActive(bool on) {
  interactor_->setActive(on);
  if (!on) setPlacing(false);
}

void SeedsPanel::newList() {
  MarkupsNode* m = logic_->createSeedList(currentVolume());
  list_->setCurrentNode(m);
}

void SeedsPanel::placeSeed(const hepatica::Vec3& lps, const QString&) {
  MarkupsNode* seeds = currentSeeds();
  if (!seeds) {
    seeds = logic_->createSeedList(currentVolume());
    list_->setCurrentNode(seeds);
  }
  const int index = logic_->addSeed(seeds, lps);
  if (index < 0) return context_->showStatus(tr("%1 is locked.").arg(QString::fromStdString(seeds->name())));
  warnAbout(index);
}

void SeedsPanel::warnAbout(int index) {
  MarkupsNode* seeds = currentSeeds();
  VolumeNode* ct = currentVolume();
  if (!seeds || !ct || index < 0 || index >= seeds->pointCount()) return;
  const SeedCheck c = checkSeed(*ct, index, SeedsLogic::positionInVolume(*seeds, index, *ct), checkParameters());
  if (!c.ok()) context_->showStatus(tr("Warning: %1").arg(QString::fromStdString(c.message)), 8000);
}

void SeedsPanel::deleteSelectedSeeds() {
  MarkupsNode* m = currentSeeds();
  if (!m) return;
  std::vector<int> rows;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows()) rows.push_back(i.row());
  if (rows.empty() && table_->currentRow() >= 0) rows.push_back(table_->currentRow());
  if (rows.empty()) return context_->showStatus(tr("Select the seeds to delete in the table."));
  if (logic_->removeSeeds(m, rows) < int(rows.size())) context_->showStatus(tr("Locked seeds were kept."));
  table_->clearSelection();
}

void SeedsPanel::onSceneEvent(unsigned long event, Node* node) {
  if (event == Scene::EndBatchProcessEvent) return refresh();
  if (logic_->scene()->isBatchProcessing()) return;
  if (event == Scene::NodeModifiedEvent && node && node != currentSeeds() && node != currentVolume()) return;
  if (event == Scene::NodeModifiedEvent || event == Scene::NodeRemovedEvent || event == Scene::NodeAddedEvent)
    refresh();
}

void SeedsPanel::refresh() {
  MarkupsNode* m = currentSeeds();
  VolumeNode* ct = currentVolume();
  const int n = m ? m->pointCount() : 0;
  std::vector<int> selected;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows()) selected.push_back(i.row());
  table_->setRowCount(n);
  QString problems;
  for (int i = 0; i < n; ++i) {
    const ControlPoint& p = m->point(i);
    table_->setItem(i, LabelColumn, readOnly(QString::fromStdString(p.label)));
    for (int a = 0; a < 3; ++a) table_->setItem(i, LColumn + a, readOnly(QString::number(p.position[a], 'f', 1)));
    std::optional<SeedCheck> check;
    if (ct && p.status == PositionStatus::Defined)
      check = checkSeed(*ct, i, SeedsLogic::positionInVolume(*m, i, *ct), checkParameters());
    const SeedCheck* c = check ? &*check : nullptr;
    const bool inside = c && c->status != SeedCheck::Status::OutsideVolume;
    table_->setItem(i, HUColumn, readOnly(inside ? QString::number(c->meanHU, 'f', 0) : QString()));
    QString verdict = !c ? tr("no CT") : c->ok() ? tr("ok")
                      : c->status == SeedCheck::Status::OutsideVolume ? tr("outside the volume")
                                                                      : tr("not liver-like");
    table_->setItem(i, CheckColumn, readOnly(verdict));
    if (c && !c->ok()) problems += (problems.isEmpty() ? "" : "\n") + QString::fromStdString(c->message);
  }
  for (int row : selected)
    if (row < n) table_->selectRow(row);
  summary_->setText(!m ? tr("No seed list: press New or click in a view in place mode.")
                       : tr("%n seed(s)", nullptr, n) + (m->locked() ? tr(", locked") : QString()));
  warnings_->setText(problems);
  warnings_->setVisible(!problems.isEmpty());
}

void SeedsPanel::save() {
  MarkupsNode* m = currentSeeds();
  if (!m) return;
  QString path = QFileDialog::getSaveFileName(this, tr("Save seeds"),
                                              QString::fromStdString(m->name()) + QStringLiteral(".mrk.json"),
                                              tr("Markups (*.mrk.json)"));
  if (path.isEmpty()) return;
  try {
    SeedsLogic::save(m, path.toStdString());
    context_->showStatus(tr("Saved %1").arg(QFileInfo(path).fileName()));
  } catch (const std::exception& e) {
    context_->showError(tr("Save failed"), QString::fromUtf8(e.what()));
  }
}

void SeedsPanel::load() {
  QString path = QFileDialog::getOpenFileName(this, tr("Load seeds"), QString(),
                                              tr("Markups (*.mrk.json *.json *.csv)"));
  if (path.isEmpty()) return;
  try {
    auto nodes = logic_->load(path.toStdString(), currentVolume());
    list_->setCurrentNode(nodes.back());
  } catch (const std::exception& e) {
    context_->showError(tr("Load failed"), QString::fromUtf8(e.what()));
  }
}

} // namespace hepatica
