#pragma once
#include <memory>

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTimer;
class QToolButton;

namespace hepatica {

class ModuleContext;
class Node;
class SceneObserver;
class SegmentEditorLogic;
class SegmentationNode;
class SliceEditInteractor;
class VolumeNode;
template <class T> class NodeComboBox;

/// The Segment Editor's panel: target segmentation and segment, the tools
/// and their options, re-applying the anatomical constraints, undo/redo.
class SegmentEditorPanel : public QWidget {
  Q_OBJECT
public:
  SegmentEditorPanel(SegmentEditorLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~SegmentEditorPanel() override;

  /// Hooks the tools to the slice views (module shown) or unhooks them.
  void activate();
  void deactivate();
  SliceEditInteractor* interactor() const { return interactor_; }

  /// Runs "Re-apply anatomical constraints" on the task runner.
  void reapplyConstraints();

private:
  QWidget* buildTargetBox();
  QWidget* buildToolBox();
  QWidget* buildConstraintsBox();
  void onSegmentationChanged();
  void refillSegments();
  void onSegmentChanged();
  void onToolClicked(QToolButton* button);
  void applyOptions();
  void refreshSummary();
  void refreshUndo();
  void onSceneEvent(unsigned long event, Node* node);
  void createSegmentation();

  SegmentEditorLogic* logic_;
  ModuleContext* context_;
  SliceEditInteractor* interactor_ = nullptr;
  NodeComboBox<SegmentationNode>* segmentation_ = nullptr;
  QComboBox* segment_ = nullptr;
  QToolButton *paint_ = nullptr, *erase_ = nullptr, *scissors_ = nullptr, *islands_ = nullptr;
  QDoubleSpinBox* diameter_ = nullptr;
  QCheckBox* sphere_ = nullptr;
  QComboBox* scissorsOperation_ = nullptr;
  QComboBox* scissorsExtent_ = nullptr;
  NodeComboBox<VolumeNode>* ct_ = nullptr;
  QPushButton* reapply_ = nullptr;
  QPushButton* undo_ = nullptr;
  QPushButton* redo_ = nullptr;
  QLabel* summary_ = nullptr;
  QLabel* hint_ = nullptr;
  QTimer* summaryTimer_ = nullptr;
  std::unique_ptr<SceneObserver> observer_;
  unsigned long undoTag_ = 0;
};

} // namespace hepatica
