#pragma once
#include <memory>

#include <QWidget>

#include "scene/ImageGeometry.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace hepatica {

class MarkupsNode;
class ModuleContext;
class Node;
class SceneObserver;
class SeedViewInteractor;
class SeedsLogic;
class VolumeNode;
template <class T> class NodeComboBox;

/// The Seeds module's panel: the CT, its seed list, placing / dragging /
/// deleting seeds in the slice views, the seed table with the input check.
class SeedsPanel : public QWidget {
  Q_OBJECT
public:
  enum Column { LabelColumn, LColumn, PColumn, SColumn, HUColumn, CheckColumn, ColumnCount };

  SeedsPanel(SeedsLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~SeedsPanel() override;

  VolumeNode* currentVolume() const;
  MarkupsNode* currentSeeds() const;
  void setPlacing(bool on);
  bool placing() const;
  /// The module is shown / hidden.
  void setActive(bool on);

public slots:
  /// A point placed in a view: a seed of the current list (a new list for
  /// the current volume when there is none).
  void placeSeed(const hepatica::Vec3& lps, const QString& viewName);
  void deleteSelectedSeeds();

private:
  QWidget* buildInputBox();
  QWidget* buildSeedBox();
  void onSceneEvent(unsigned long event, Node* node);
  void refresh();
  void warnAbout(int index);
  void newList();
  void save();
  void load();

  SeedsLogic* logic_;
  ModuleContext* context_;
  NodeComboBox<VolumeNode>* volume_ = nullptr;
  NodeComboBox<MarkupsNode>* list_ = nullptr;
  QPushButton* place_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* summary_ = nullptr;
  QLabel* warnings_ = nullptr;
  SeedViewInteractor* interactor_ = nullptr;
  std::unique_ptr<SceneObserver> observer_;
};

} // namespace hepatica
