#include "MarkupsPanel.h"

#include <QCheckBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPushButton>
#include <QTableWidget>
#include <QToolButton>
#include <QVBoxLayout>

#include "MarkupsLogic.h"
#include "common/NodeListWidget.h"
#include "common/SceneObserver.h"
#include "common/ViewsAdapter.h"
#include "io/IOCommon.h"
#include "scene/MarkupsNode.h"
#include "scene/TransformNode.h"
#include "shell/ModuleContext.h"

namespace hepatica {

namespace {

QString typeLabel(MarkupsNode::Type t) {
  switch (t) {
  case MarkupsNode::Type::PointList: return QObject::tr("point list");
  case MarkupsNode::Type::OpenCurve: return QObject::tr("open curve");
  case MarkupsNode::Type::ClosedCurve: return QObject::tr("closed curve");
  case MarkupsNode::Type::Plane: return QObject::tr("plane");
  }
  return {};
}

QTableWidgetItem* readOnly(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

} // namespace

MarkupsPanel::MarkupsPanel(MarkupsLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  list_ = new NodeListWidget<MarkupsNode>(logic->scene(), this);
  list_->setObjectName(QStringLiteral("markupsList"));
  list_->setMaximumHeight(140);

  auto* create = new QToolButton(this);
  create->setText(tr("New"));
  create->setPopupMode(QToolButton::InstantPopup);
  auto* menu = new QMenu(create);
  for (auto type : {MarkupsNode::Type::PointList, MarkupsNode::Type::OpenCurve, MarkupsNode::Type::ClosedCurve,
                    MarkupsNode::Type::Plane}) {
    QAction* a = menu->addAction(tr("New %1").arg(typeLabel(type)));
    connect(a, &QAction::triggered, this, [this, type] { setCurrentMarkups(logic_->createMarkups(type)); });
  }
  create->setMenu(menu);
  place_ = new QPushButton(tr("Place"), this);
  place_->setObjectName(QStringLiteral("placeButton"));
  place_->setCheckable(true);
  place_->setToolTip(tr("Click in a slice or 3D view to add points to the selected markups"));
  auto* top = new QHBoxLayout;
  top->addWidget(create);
  top->addWidget(place_);
  top->addStretch();

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(list_);
  layout->addLayout(top);
  layout->addWidget(nodeBox_ = buildNodeBox());
  layout->addWidget(pointsBox_ = buildPointsBox(), 1);

  connect(place_, &QPushButton::toggled, this, [this](bool on) { views::setPlacementMode(context_, on); });
  views::onPointPlaced(context_, this, [this](const Vec3& lps, const QString& view) {
    if (placing()) placePoint(lps, view);
  });
  connect(list_, &QListWidget::currentRowChanged, this, &MarkupsPanel::onCurrentChanged);
  observer_ = std::make_unique<SceneObserver>(logic->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
  onCurrentChanged();
}

MarkupsPanel::~MarkupsPanel() {
  if (placing()) views::setPlacementMode(context_, false);
}

QWidget* MarkupsPanel::buildNodeBox() {
  auto* box = new QGroupBox(tr("Markups"), this);
  auto* form = new QFormLayout(box);
  name_ = new QLineEdit(box);
  name_->setObjectName(QStringLiteral("markupsName"));
  locked_ = new QCheckBox(tr("Locked (no adding, moving or deleting points)"), box);
  summary_ = new QLabel(box);
  auto* save = new QPushButton(tr("Save as .mrk.json…"), box);
  form->addRow(tr("Name:"), name_);
  form->addRow(locked_);
  form->addRow(summary_);
  form->addRow(save);
  connect(name_, &QLineEdit::editingFinished, this, [this] {
    logic_->renameMarkups(currentMarkups(), name_->text().trimmed().toStdString());
  });
  connect(locked_, &QCheckBox::toggled, this, [this](bool on) { if (!updating_) logic_->setLocked(currentMarkups(), on); });
  connect(save, &QPushButton::clicked, this, &MarkupsPanel::saveCurrent);
  return box;
}

QWidget* MarkupsPanel::buildPointsBox() {
  auto* box = new QGroupBox(tr("Control points"), this);
  table_ = new QTableWidget(0, ColumnCount, box);
  table_->setObjectName(QStringLiteral("pointTable"));
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->verticalHeader()->setVisible(false);
  table_->horizontalHeader()->setSectionResizeMode(LabelColumn, QHeaderView::Stretch);
  ras_ = new QCheckBox(tr("Show RAS"), box);
  ras_->setToolTip(tr("Coordinates in RAS (as Slicer shows them) instead of LPS; both in mm"));
  auto* remove = new QPushButton(tr("Delete points"), box);
  auto* jump = new QPushButton(tr("Jump to point"), box);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(ras_);
  buttons->addStretch();
  buttons->addWidget(jump);
  buttons->addWidget(remove);
  auto* layout = new QVBoxLayout(box);
  layout->addWidget(table_);
  layout->addLayout(buttons);

  connect(table_, &QTableWidget::cellChanged, this, &MarkupsPanel::onCellChanged);
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) { jumpToRow(row); });
  connect(ras_, &QCheckBox::toggled, this, &MarkupsPanel::refreshTable);
  connect(remove, &QPushButton::clicked, this, &MarkupsPanel::deleteSelectedPoints);
  connect(jump, &QPushButton::clicked, this, [this] { jumpToRow(table_->currentRow()); });
  return box;
}

MarkupsNode* MarkupsPanel::currentMarkups() const { return list_->currentNode(); }
void MarkupsPanel::setCurrentMarkups(MarkupsNode* node) { list_->setCurrentNode(node); }

bool MarkupsPanel::placing() const { return place_->isChecked(); }
void MarkupsPanel::setPlacing(bool on) { place_->setChecked(on); }

void MarkupsPanel::placePoint(const hepatica::Vec3& lps, const QString& viewName) {
  MarkupsNode* node = currentMarkups();
  if (!node) node = logic_->createMarkups(MarkupsNode::Type::PointList);
  if (logic_->addPoint(node, worldPointToNode(node, lps)) < 0)
    context_->showStatus(node->locked() ? tr("%1 is locked.").arg(QString::fromStdString(node->name()))
                                        : tr("%1 is full.").arg(QString::fromStdString(node->name())));
}

void MarkupsPanel::onSceneEvent(unsigned long event, Node* node) {
  if (event == Scene::EndBatchProcessEvent) return onCurrentChanged();
  if (event != Scene::NodeModifiedEvent || logic_->scene()->isBatchProcessing()) return;
  if (node && node == currentMarkups()) refreshNode();
}

void MarkupsPanel::onCurrentChanged() {
  logic_->setActiveMarkups(currentMarkups());
  refreshNode();
}

void MarkupsPanel::refreshNode() {
  MarkupsNode* m = currentMarkups();
  nodeBox_->setEnabled(m != nullptr);
  pointsBox_->setEnabled(m != nullptr);
  updating_ = true;
  name_->setText(m ? QString::fromStdString(m->name()) : QString());
  locked_->setChecked(m && m->locked());
  QString summary;
  if (m) {
    summary = tr("%1, %2 point(s)").arg(typeLabel(m->type())).arg(m->pointCount());
    if (m->type() == MarkupsNode::Type::OpenCurve || m->type() == MarkupsNode::Type::ClosedCurve)
      summary += tr(", length %1 mm").arg(m->curveLength(), 0, 'f', 1);
  }
  summary_->setText(summary);
  updating_ = false;
  refreshTable();
}

void MarkupsPanel::refreshTable() {
  MarkupsNode* m = currentMarkups();
  const bool ras = ras_->isChecked();
  std::vector<int> selected = selectedRows();
  updating_ = true;
  table_->blockSignals(true);
  table_->setHorizontalHeaderLabels({tr("Label"), ras ? tr("R") : tr("L"), ras ? tr("A") : tr("P"), tr("S"),
                                     tr("Status"), tr("Locked")});
  table_->setRowCount(m ? m->pointCount() : 0);
  for (int i = 0; m && i < m->pointCount(); ++i) {
    const ControlPoint& p = m->point(i);
    Vec3 shown = ras ? MarkupsLogic::lpsToRas(p.position) : p.position;
    table_->setItem(i, LabelColumn, new QTableWidgetItem(QString::fromStdString(p.label)));
    for (int a = 0; a < 3; ++a) {
      auto* item = new QTableWidgetItem(QString::number(shown[a], 'f', 2));
      if (p.locked || m->locked()) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
      table_->setItem(i, XColumn + a, item);
    }
    table_->setItem(i, StatusColumn, readOnly(QString::fromStdString(toString(p.status))));
    auto* lock = readOnly(QString());
    lock->setFlags(lock->flags() | Qt::ItemIsUserCheckable);
    lock->setCheckState(p.locked ? Qt::Checked : Qt::Unchecked);
    table_->setItem(i, LockedColumn, lock);
  }
  for (int row : selected)
    if (row < table_->rowCount()) table_->selectRow(row);
  table_->blockSignals(false);
  updating_ = false;
}

void MarkupsPanel::onCellChanged(int row, int column) {
  MarkupsNode* m = currentMarkups();
  if (updating_ || !m || row >= m->pointCount()) return;
  QTableWidgetItem* item = table_->item(row, column);
  bool changed = false;
  if (column == LabelColumn) {
    changed = logic_->renamePoint(m, row, item->text().toStdString());
  } else if (column == LockedColumn) {
    changed = logic_->setPointLocked(m, row, item->checkState() == Qt::Checked);
  } else if (column >= XColumn && column <= ZColumn) {
    bool ok = false;
    double value = item->text().toDouble(&ok);
    Vec3 shown = ras_->isChecked() ? MarkupsLogic::lpsToRas(m->point(row).position) : m->point(row).position;
    shown[column - XColumn] = value;
    Vec3 lps = ras_->isChecked() ? MarkupsLogic::rasToLps(shown) : shown;
    changed = ok && logic_->movePoint(m, row, lps);
  }
  if (!changed) refreshTable(); // put back what the node holds
}

std::vector<int> MarkupsPanel::selectedRows() const {
  std::vector<int> rows;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows()) rows.push_back(i.row());
  return rows;
}

void MarkupsPanel::deleteSelectedPoints() {
  MarkupsNode* m = currentMarkups();
  if (!m) return;
  std::vector<int> rows = selectedRows();
  if (rows.empty() && table_->currentRow() >= 0) rows.push_back(table_->currentRow());
  int removed = logic_->removePoints(m, rows);
  if (removed < static_cast<int>(rows.size()))
    context_->showStatus(tr("Locked points were kept."));
  table_->clearSelection();
}

void MarkupsPanel::jumpToRow(int row) {
  MarkupsNode* m = currentMarkups();
  if (m && row >= 0 && row < m->pointCount()) views::jumpTo(context_, m->point(row).position);
}

void MarkupsPanel::saveCurrent() {
  MarkupsNode* m = currentMarkups();
  if (!m) return;
  QString path = QFileDialog::getSaveFileName(this, tr("Save markups"),
                                              QString::fromStdString(m->name()) + QStringLiteral(".mrk.json"),
                                              tr("Markups (*.mrk.json);;CSV (*.csv)"));
  if (path.isEmpty()) return;
  try {
    MarkupsLogic::save({m}, path.toStdString());
    context_->showStatus(tr("Saved %1").arg(QFileInfo(path).fileName()));
  } catch (const io::IOError& e) {
    context_->showError(tr("Save failed"), tr("Could not save %1:\n%2")
                                               .arg(QString::fromStdString(e.path), QString::fromStdString(e.reason)));
  } catch (const std::exception& e) {
    context_->showError(tr("Save failed"), tr("Could not save %1:\n%2").arg(path, QString::fromUtf8(e.what())));
  }
}

} // namespace hepatica
