#pragma once
#include <QWidget>

class QTreeView;
class QAction;

namespace hepatica {

class DataLogic;
class ModuleContext;
class Node;
class SceneTreeModel;

/// The Data module's panel: the scene tree and actions on its nodes.
class DataPanel : public QWidget {
  Q_OBJECT
public:
  DataPanel(DataLogic* logic, ModuleContext* context, QWidget* parent = nullptr);

  SceneTreeModel* model() const { return model_; }
  QTreeView* tree() const { return tree_; }
  /// Writes `node` to `path`; errors go to ModuleContext::showError. Returns success.
  bool saveNodeTo(Node* node, const QString& path);

public slots:
  /// saveNodeTo() by node ID (scriptable, used by tests).
  bool saveNodeByID(const QString& nodeID, const QString& path);

private slots:
  void renameCurrent();
  void deleteSelected();
  void saveCurrent();
  void toggleVisibility(const QModelIndex& index);
  void showContextMenu(const QPoint& pos);
  void updateActions();

private:
  Node* currentNode() const;
  QAction* addAction(const QString& text, const QString& tip, void (DataPanel::*slot)());

  DataLogic* logic_;
  ModuleContext* context_;
  SceneTreeModel* model_;
  QTreeView* tree_;
  QAction* renameAction_ = nullptr;
  QAction* deleteAction_ = nullptr;
  QAction* saveAction_ = nullptr;
};

} // namespace hepatica
