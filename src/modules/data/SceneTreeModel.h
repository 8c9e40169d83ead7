#pragma once
// Item model of the data tree: the scene's user-visible nodes grouped by
// kind (Volumes, Segmentations, Models, Markups, ...). Follows scene events
// row by row, and rebuilds once at the end of batch processing (loading,
// undo) instead of reacting to every node.
#include <memory>
#include <string>
#include <vector>

#include <QAbstractItemModel>
#include <QStringList>

#include "common/SceneObserver.h"

namespace hepatica {

class DataLogic;
class Node;

class SceneTreeModel : public QAbstractItemModel {
  Q_OBJECT
public:
  enum Column { NameColumn, KindColumn, VisibleColumn, ColumnCount };
  enum Role {
    NodeIDRole = Qt::UserRole + 1, ///< QString node ID (empty for group rows)
    VisibleRole,                   ///< bool; setData() toggles the display node (undoable)
  };

  explicit SceneTreeModel(DataLogic* logic, QObject* parent = nullptr);
  ~SceneTreeModel() override;

  QModelIndex index(int row, int column, const QModelIndex& parent = {}) const override;
  QModelIndex parent(const QModelIndex& child) const override;
  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  QVariant headerData(int section, Qt::Orientation o, int role = Qt::DisplayRole) const override;

  // Dropping files (text/uri-list) anywhere on the tree emits filesDropped().
  QStringList mimeTypes() const override;
  Qt::DropActions supportedDropActions() const override;
  bool canDropMimeData(const QMimeData* data, Qt::DropAction action, int row, int column,
                       const QModelIndex& parent) const override;
  bool dropMimeData(const QMimeData* data, Qt::DropAction action, int row, int column,
                    const QModelIndex& parent) override;

  /// The node of a row (any column), or nullptr for group rows.
  Node* nodeAt(const QModelIndex& index) const;
  QModelIndex indexOf(const Node* node, int column = NameColumn) const;

signals:
  void filesDropped(const QStringList& paths);

private:
  struct Group {
    std::string name;
    std::vector<std::string> ids;
  };

  void onSceneEvent(unsigned long event, Node* node);
  void rebuild();
  void insertNode(Node* node);
  void removeNode(const std::string& id);
  void nodeChanged(Node* node);
  int groupRow(const Group* g) const;
  int findGroup(const std::string& name) const;
  QModelIndex groupIndex(int row) const;
  bool locate(const std::string& id, int& group, int& row) const;
  QVariant groupData(const Group& g, int column, int role) const;
  QVariant nodeData(Node* node, int column, int role) const;

  DataLogic* logic_;
  std::vector<std::unique_ptr<Group>> groups_; // only non-empty groups, in DataLogic::groupOrder()
  bool batch_ = false;
  SceneObserver observer_;
};

} // namespace hepatica
