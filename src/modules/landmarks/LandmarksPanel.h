#pragma once
// Panel of the Landmarks module: model + template + landmark node, "place
// next" mode for clicks in the 3D and slice views, the template's table with
// placed / proposed / skipped / unplaced state, proposal, save and load.
#include <array>
#include <memory>

#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace hepatica {

class LandmarksLogic;
class MarkupsNode;
class ModelNode;
class ModuleContext;
class Node;
class SceneObserver;
template <class T> class NodeComboBox;

class LandmarksPanel : public QWidget {
  Q_OBJECT
public:
  LandmarksPanel(LandmarksLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~LandmarksPanel() override;

  bool placing() const;
  void setPlacing(bool on);
  MarkupsNode* currentLandmarks() const;

private:
  void onPointPlaced(const std::array<double, 3>& lps);
  void onSceneEvent(unsigned long event, Node* node);
  void refreshTemplates();
  void refreshTable();
  int selectedRow() const;
  void createLandmarks();
  void loadTemplate();
  void propose();
  void placeOnPaths();
  void save();
  void load();
  void withSelected(bool (LandmarksLogic::*edit)(MarkupsNode*, int));
  void onCellChanged(int row, int column);

  LandmarksLogic* logic_;
  ModuleContext* context_;
  NodeComboBox<ModelNode>* model_;
  NodeComboBox<MarkupsNode>* landmarks_;
  QComboBox* template_;
  QComboBox* frame_; // the frame the proposal rules read the surface in (ProposalFrame)
  QCheckBox* pair_;   // propose in one frame with the other liver of a pair (pairWith_)
  NodeComboBox<ModelNode>* pairWith_;
  QPushButton* place_;
  QTableWidget* table_;
  QLabel* status_;
  int replaceRow_ = -1; // the next click re-places this row instead of the next unplaced one
  bool filling_ = false;
  std::unique_ptr<SceneObserver> observer_;
};

} // namespace hepatica
