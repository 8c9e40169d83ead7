#pragma once
#include <memory>

#include <QWidget>

#include "scene/ImageGeometry.h"

class QCheckBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableWidget;

namespace hepatica {

class MarkupsLogic;
class MarkupsNode;
class ModuleContext;
class Node;
class SceneObserver;
template <class T> class NodeListWidget;

/// The Markups module's panel: markups nodes, their control-point table and
/// placing points in the views.
class MarkupsPanel : public QWidget {
  Q_OBJECT
public:
  enum Column { LabelColumn, XColumn, YColumn, ZColumn, StatusColumn, LockedColumn, ColumnCount };

  MarkupsPanel(MarkupsLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~MarkupsPanel() override;

  MarkupsNode* currentMarkups() const;
  void setCurrentMarkups(MarkupsNode* node);
  /// Place mode on/off (also the "Place" button's state).
  void setPlacing(bool on);
  bool placing() const;

public slots:
  /// A point placed in a view: added to the current node (a new point list
  /// when there is none). A slot so tests and other callers can feed points.
  void placePoint(const hepatica::Vec3& lps, const QString& viewName);

private:
  QWidget* buildNodeBox();
  QWidget* buildPointsBox();
  void onSceneEvent(unsigned long event, Node* node);
  void onCurrentChanged();
  void refreshNode();
  void refreshTable();
  void onCellChanged(int row, int column);
  void deleteSelectedPoints();
  void jumpToRow(int row);
  void saveCurrent();
  std::vector<int> selectedRows() const;

  MarkupsLogic* logic_;
  ModuleContext* context_;
  NodeListWidget<MarkupsNode>* list_ = nullptr;
  QLineEdit* name_ = nullptr;
  QCheckBox* locked_ = nullptr;
  QLabel* summary_ = nullptr;
  QPushButton* place_ = nullptr;
  QCheckBox* ras_ = nullptr;
  QTableWidget* table_ = nullptr;
  QWidget* nodeBox_ = nullptr;
  QWidget* pointsBox_ = nullptr;
  std::unique_ptr<SceneObserver> observer_;
  bool updating_ = false;
};

} // namespace hepatica
