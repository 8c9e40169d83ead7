#include "SceneTreeModel.h"

#include <algorithm>

#include <QFont>
#include <QIcon>
#include <QMimeData>
#include <QUrl>

#include "DataLogic.h"
#include "common/ModuleIcon.h"
#include "scene/DisplayNode.h"
#include "scene/Scene.h"

namespace hepatica {

SceneTreeModel::SceneTreeModel(DataLogic* logic, QObject* parent)
    : QAbstractItemModel(parent), logic_(logic),
      observer_(logic->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); }) {
  rebuild();
}

SceneTreeModel::~SceneTreeModel() = default;

// --- structure --------------------------------------------------------------

QModelIndex SceneTreeModel::index(int row, int column, const QModelIndex& parent) const {
  if (row < 0 || column < 0 || column >= ColumnCount) return {};
  if (!parent.isValid())
    return row < static_cast<int>(groups_.size()) ? createIndex(row, column, nullptr) : QModelIndex();
  if (parent.internalPointer() || parent.row() >= static_cast<int>(groups_.size())) return {};
  Group* g = groups_[parent.row()].get();
  return row < static_cast<int>(g->ids.size()) ? createIndex(row, column, g) : QModelIndex();
}

QModelIndex SceneTreeModel::parent(const QModelIndex& child) const {
  // Node rows carry their group as internal pointer; group rows carry null.
  auto* g = child.isValid() ? static_cast<Group*>(child.internalPointer()) : nullptr;
  if (!g) return {};
  int row = groupRow(g);
  return row < 0 ? QModelIndex() : createIndex(row, 0, nullptr);
}

int SceneTreeModel::rowCount(const QModelIndex& parent) const {
  if (!parent.isValid()) return static_cast<int>(groups_.size());
  if (parent.internalPointer() || parent.column() != 0) return 0;
  if (parent.row() >= static_cast<int>(groups_.size())) return 0;
  return static_cast<int>(groups_[parent.row()]->ids.size());
}

int SceneTreeModel::columnCount(const QModelIndex&) const { return ColumnCount; }

int SceneTreeModel::groupRow(const Group* g) const {
  for (size_t i = 0; i < groups_.size(); ++i)
    if (groups_[i].get() == g) return static_cast<int>(i);
  return -1;
}

int SceneTreeModel::findGroup(const std::string& name) const {
  for (size_t i = 0; i < groups_.size(); ++i)
    if (groups_[i]->name == name) return static_cast<int>(i);
  return -1;
}

QModelIndex SceneTreeModel::groupIndex(int row) const { return createIndex(row, 0, nullptr); }

bool SceneTreeModel::locate(const std::string& id, int& group, int& row) const {
  for (size_t g = 0; g < groups_.size(); ++g) {
    auto& ids = groups_[g]->ids;
    auto it = std::find(ids.begin(), ids.end(), id);
    if (it != ids.end()) {
      group = static_cast<int>(g);
      row = static_cast<int>(it - ids.begin());
      return true;
    }
  }
  return false;
}

Node* SceneTreeModel::nodeAt(const QModelIndex& index) const {
  auto* g = index.isValid() ? static_cast<Group*>(index.internalPointer()) : nullptr;
  if (!g || index.row() >= static_cast<int>(g->ids.size()) || !logic_->scene()) return nullptr;
  return logic_->scene()->nodeByID(g->ids[index.row()]);
}

QModelIndex SceneTreeModel::indexOf(const Node* node, int column) const {
  int g = 0, row = 0;
  if (!node || !locate(node->id(), g, row)) return {};
  return createIndex(row, column, groups_[g].get());
}

// --- data -------------------------------------------------------------------

QVariant SceneTreeModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid()) return {};
  if (!index.internalPointer()) {
    if (index.row() >= static_cast<int>(groups_.size())) return {};
    return groupData(*groups_[index.row()], index.column(), role);
  }
  Node* node = nodeAt(index);
  return node ? nodeData(node, index.column(), role) : QVariant();
}

QVariant SceneTreeModel::groupData(const Group& g, int column, int role) const {
  if (column != NameColumn) return {};
  if (role == Qt::DisplayRole) return QString::fromStdString(g.name);
  if (role == Qt::FontRole) {
    QFont f;
    f.setBold(true);
    return f;
  }
  return {};
}

QVariant SceneTreeModel::nodeData(Node* node, int column, int role) const {
  if (role == NodeIDRole) return QString::fromStdString(node->id());
  if (role == Qt::ToolTipRole) return tr("ID: %1").arg(QString::fromStdString(node->id()));
  switch (column) {
  case NameColumn:
    if (role == Qt::DisplayRole || role == Qt::EditRole) return QString::fromStdString(node->name());
    break;
  case KindColumn:
    if (role == Qt::DisplayRole) return QString::fromStdString(node->kind());
    break;
  case VisibleColumn:
    if (!DataLogic::hasVisibility(node)) break;
    if (role == VisibleRole) return DataLogic::isVisible(node);
    if (role == Qt::DecorationRole)
      return eyeIcon(DataLogic::isVisible(node));
    if (role == Qt::ToolTipRole) return tr("Click to show or hide");
    break;
  }
  return {};
}

bool SceneTreeModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  Node* node = nodeAt(index);
  if (!node) return false;
  if (index.column() == NameColumn && role == Qt::EditRole) {
    QString name = value.toString().trimmed();
    return !name.isEmpty() && logic_->renameNode(node, name.toStdString());
  }
  if (index.column() == VisibleColumn && role == VisibleRole)
    return logic_->setVisible(node, value.toBool());
  return false; // the scene's events update the rows
}

Qt::ItemFlags SceneTreeModel::flags(const QModelIndex& index) const {
  if (!index.isValid()) return Qt::ItemIsDropEnabled;
  if (!index.internalPointer()) return Qt::ItemIsEnabled | Qt::ItemIsDropEnabled;
  Qt::ItemFlags f = Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsDropEnabled;
  if (index.column() == NameColumn) f |= Qt::ItemIsEditable;
  return f;
}

QVariant SceneTreeModel::headerData(int section, Qt::Orientation o, int role) const {
  if (o != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
  case NameColumn: return tr("Name");
  case KindColumn: return tr("Kind");
  case VisibleColumn: return tr("Visible");
  }
  return {};
}

// --- drops ------------------------------------------------------------------

QStringList SceneTreeModel::mimeTypes() const { return {QStringLiteral("text/uri-list")}; }

Qt::DropActions SceneTreeModel::supportedDropActions() const {
  return Qt::CopyAction | Qt::MoveAction | Qt::LinkAction;
}

bool SceneTreeModel::canDropMimeData(const QMimeData* data, Qt::DropAction, int, int, const QModelIndex&) const {
  if (!data || !data->hasUrls()) return false;
  const auto urls = data->urls();
  return std::any_of(urls.begin(), urls.end(), [](const QUrl& u) { return u.isLocalFile(); });
}

bool SceneTreeModel::dropMimeData(const QMimeData* data, Qt::DropAction action, int row, int column,
                                  const QModelIndex& parent) {
  if (!canDropMimeData(data, action, row, column, parent)) return false;
  QStringList paths;
  for (const QUrl& u : data->urls())
    if (u.isLocalFile()) paths << u.toLocalFile();
  emit filesDropped(paths);
  return true;
}

// --- following the scene ----------------------------------------------------

void SceneTreeModel::onSceneEvent(unsigned long event, Node* node) {
  switch (event) {
  case Scene::StartBatchProcessEvent: batch_ = true; return;
  case Scene::EndBatchProcessEvent:
    batch_ = false;
    rebuild();
    return;
  default: break;
  }
  if (batch_ || !node) return;
  if (event == Scene::NodeAddedEvent && DataLogic::isEditable(node)) insertNode(node);
  else if (event == Scene::NodeAboutToBeRemovedEvent) removeNode(node->id());
  else if (event == Scene::NodeModifiedEvent) nodeChanged(node);
}

void SceneTreeModel::rebuild() {
  beginResetModel();
  groups_.clear();
  std::vector<Node*> nodes = logic_->editableNodes();
  for (const std::string& name : DataLogic::groupOrder()) {
    auto g = std::make_unique<Group>();
    g->name = name;
    for (Node* n : nodes)
      if (DataLogic::groupOf(n) == name) g->ids.push_back(n->id());
    if (!g->ids.empty()) groups_.push_back(std::move(g));
  }
  endResetModel();
}

void SceneTreeModel::insertNode(Node* node) {
  int g = 0, row = 0;
  if (locate(node->id(), g, row)) return;
  const std::string name = DataLogic::groupOf(node);
  g = findGroup(name);
  if (g < 0) {
    // New group: its place follows DataLogic::groupOrder().
    const auto& order = DataLogic::groupOrder();
    auto rank = [&](const std::string& n) { return std::find(order.begin(), order.end(), n) - order.begin(); };
    g = 0;
    while (g < static_cast<int>(groups_.size()) && rank(groups_[g]->name) < rank(name)) ++g;
    beginInsertRows({}, g, g);
    auto group = std::make_unique<Group>();
    group->name = name;
    groups_.insert(groups_.begin() + g, std::move(group));
    endInsertRows();
  }
  auto& ids = groups_[g]->ids;
  beginInsertRows(groupIndex(g), static_cast<int>(ids.size()), static_cast<int>(ids.size()));
  ids.push_back(node->id());
  endInsertRows();
}

void SceneTreeModel::removeNode(const std::string& id) {
  int g = 0, row = 0;
  if (!locate(id, g, row)) return;
  auto& ids = groups_[g]->ids;
  if (ids.size() == 1) { // the group goes with its last node
    beginRemoveRows({}, g, g);
    groups_.erase(groups_.begin() + g);
    endRemoveRows();
    return;
  }
  beginRemoveRows(groupIndex(g), row, row);
  ids.erase(ids.begin() + row);
  endRemoveRows();
}

void SceneTreeModel::nodeChanged(Node* node) {
  int g = 0, row = 0;
  bool shown = locate(node->id(), g, row);
  bool editable = DataLogic::isEditable(node) && logic_->scene()->contains(node);
  if (shown && !editable) return removeNode(node->id());
  if (!shown && editable) return insertNode(node);
  if (shown) emit dataChanged(indexOf(node, 0), indexOf(node, ColumnCount - 1));
  // A display node changed: its data node's eye may have to follow.
  if (DisplayNode::SafeDownCast(node))
    for (Node* owner : logic_->scene()->referencingNodes(node, role::Display))
      if (QModelIndex i = indexOf(owner, VisibleColumn); i.isValid()) emit dataChanged(i, i);
}

} // namespace hepatica
