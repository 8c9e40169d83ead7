#include "DataPanel.h"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QToolButton>
#include <QTreeView>
#include <QVBoxLayout>

#include "DataLogic.h"
#include "SceneTreeModel.h"
#include "io/IOCommon.h"
#include "scene/Node.h"
#include "scene/Scene.h"
#include "shell/ModuleContext.h"

namespace hepatica {

DataPanel::DataPanel(DataLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context), model_(new SceneTreeModel(logic, this)),
      tree_(new QTreeView(this)) {
  tree_->setObjectName(QStringLiteral("dataTree"));
  tree_->setModel(model_);
  tree_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  tree_->setSelectionBehavior(QAbstractItemView::SelectRows);
  tree_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  tree_->setDragDropMode(QAbstractItemView::DropOnly);
  tree_->setAcceptDrops(true);
  tree_->setDropIndicatorShown(false);
  tree_->setContextMenuPolicy(Qt::CustomContextMenu);
  tree_->header()->setStretchLastSection(false);
  tree_->header()->setSectionResizeMode(SceneTreeModel::NameColumn, QHeaderView::Stretch);
  tree_->header()->setSectionResizeMode(SceneTreeModel::KindColumn, QHeaderView::ResizeToContents);
  tree_->header()->setSectionResizeMode(SceneTreeModel::VisibleColumn, QHeaderView::ResizeToContents);
  tree_->expandAll();

  auto* buttons = new QHBoxLayout;
  renameAction_ = addAction(tr("Rename"), tr("Rename the selected node (F2)"), &DataPanel::renameCurrent);
  renameAction_->setShortcut(Qt::Key_F2);
  deleteAction_ = addAction(tr("Delete"), tr("Delete the selected nodes (undoable)"), &DataPanel::deleteSelected);
  deleteAction_->setShortcut(QKeySequence::Delete);
  saveAction_ = addAction(tr("Save node…"), tr("Write the selected node to a file"), &DataPanel::saveCurrent);
  for (QAction* a : {renameAction_, deleteAction_, saveAction_}) {
    a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    auto* b = new QToolButton(this);
    b->setDefaultAction(a);
    buttons->addWidget(b);
  }
  buttons->addStretch();

  auto* hint = new QLabel(tr("Drop files here to load them."), this);
  hint->setEnabled(false);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(tree_);
  layout->addLayout(buttons);
  layout->addWidget(hint);

  connect(model_, &SceneTreeModel::filesDropped, this, [this](const QStringList& paths) {
    for (const QString& p : paths) context_->openFile(p);
  });
  // New groups appear collapsed otherwise.
  connect(model_, &QAbstractItemModel::rowsInserted, tree_, [this](const QModelIndex& parent) {
    if (!parent.isValid()) tree_->expandAll();
  });
  connect(model_, &QAbstractItemModel::modelReset, tree_, &QTreeView::expandAll);
  connect(tree_, &QTreeView::clicked, this, &DataPanel::toggleVisibility);
  connect(tree_, &QTreeView::customContextMenuRequested, this, &DataPanel::showContextMenu);
  connect(tree_->selectionModel(), &QItemSelectionModel::selectionChanged, this, &DataPanel::updateActions);
  connect(model_, &QAbstractItemModel::modelReset, this, &DataPanel::updateActions);
  updateActions();
}

QAction* DataPanel::addAction(const QString& text, const QString& tip, void (DataPanel::*slot)()) {
  auto* a = new QAction(text, this);
  a->setToolTip(tip);
  connect(a, &QAction::triggered, this, slot);
  QWidget::addAction(a);
  return a;
}

Node* DataPanel::currentNode() const { return model_->nodeAt(tree_->currentIndex()); }

void DataPanel::updateActions() {
  Node* n = currentNode();
  renameAction_->setEnabled(n != nullptr);
  deleteAction_->setEnabled(!tree_->selectionModel()->selectedRows().isEmpty());
  saveAction_->setEnabled(n && !DataLogic::saveExtensions(n).empty());
}

void DataPanel::renameCurrent() {
  QModelIndex i = tree_->currentIndex();
  if (model_->nodeAt(i)) tree_->edit(i.siblingAtColumn(SceneTreeModel::NameColumn));
}

void DataPanel::deleteSelected() {
  std::vector<Node*> nodes;
  for (const QModelIndex& i : tree_->selectionModel()->selectedRows())
    if (Node* n = model_->nodeAt(i)) nodes.push_back(n);
  logic_->deleteNodes(nodes);
}

void DataPanel::toggleVisibility(const QModelIndex& index) {
  if (index.column() != SceneTreeModel::VisibleColumn) return;
  QVariant v = model_->data(index, SceneTreeModel::VisibleRole);
  if (v.isValid()) model_->setData(index, !v.toBool(), SceneTreeModel::VisibleRole);
}

void DataPanel::showContextMenu(const QPoint& pos) {
  if (!model_->nodeAt(tree_->indexAt(pos))) return;
  QMenu menu(this);
  menu.addActions({renameAction_, saveAction_});
  menu.addSeparator();
  menu.addAction(deleteAction_);
  menu.exec(tree_->viewport()->mapToGlobal(pos));
}

void DataPanel::saveCurrent() {
  Node* node = currentNode();
  if (!node) return;
  QStringList filters;
  for (const std::string& ext : DataLogic::saveExtensions(node))
    filters << tr("%1 (*%1)").arg(QString::fromStdString(ext));
  if (filters.isEmpty()) return;
  QString suggested = QString::fromStdString(node->name() + DataLogic::saveExtensions(node).front());
  QString path = QFileDialog::getSaveFileName(this, tr("Save %1").arg(QString::fromStdString(node->name())),
                                              suggested, filters.join(QStringLiteral(";;")));
  if (!path.isEmpty()) saveNodeTo(node, path);
}

bool DataPanel::saveNodeByID(const QString& nodeID, const QString& path) {
  Node* node = logic_->scene() ? logic_->scene()->nodeByID(nodeID.toStdString()) : nullptr;
  return node && saveNodeTo(node, path);
}

bool DataPanel::saveNodeTo(Node* node, const QString& path) {
  try {
    DataLogic::saveNode(node, path.toStdString());
  } catch (const io::IOError& e) {
    context_->showError(tr("Save failed"), tr("Could not save %1:\n%2")
                                               .arg(QString::fromStdString(e.path), QString::fromStdString(e.reason)));
    return false;
  } catch (const std::exception& e) {
    context_->showError(tr("Save failed"), tr("Could not save %1:\n%2").arg(path, QString::fromUtf8(e.what())));
    return false;
  }
  context_->showStatus(tr("Saved %1").arg(QFileInfo(path).fileName()));
  return true;
}

} // namespace hepatica
