#pragma once
#include <memory>

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;

namespace hepatica {

class ModelNode;
class ModelsLogic;
class ModuleContext;
class Node;
class SceneObserver;
template <class T> class NodeListWidget;

/// The Models module's panel: the model list, display controls, scalar
/// colouring and mesh information.
class ModelsPanel : public QWidget {
  Q_OBJECT
public:
  ModelsPanel(ModelsLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~ModelsPanel() override;

  ModelNode* currentModel() const;
  void setCurrentModel(ModelNode* model);

private:
  QWidget* buildDisplayBox();
  QWidget* buildScalarsBox();
  void onSceneEvent(unsigned long event, Node* node);
  void refresh();
  void refreshInfo();
  void refreshDisplay();
  void refreshArrays();
  void pickColor();
  void applyScalars();
  void resetRangeToData();

  ModelsLogic* logic_;
  ModuleContext* context_;
  NodeListWidget<ModelNode>* list_ = nullptr;
  QLabel* info_ = nullptr;
  QWidget* displayBox_ = nullptr;
  QWidget* scalarsBox_ = nullptr;
  QCheckBox* visible_ = nullptr;
  QPushButton* color_ = nullptr;
  QSlider* opacity_ = nullptr;
  QCheckBox* edges_ = nullptr;
  QCheckBox* sliceIntersection_ = nullptr;
  QComboBox* arrays_ = nullptr;
  QComboBox* colorMap_ = nullptr;
  QDoubleSpinBox* rangeMin_ = nullptr;
  QDoubleSpinBox* rangeMax_ = nullptr;
  std::unique_ptr<SceneObserver> observer_;
  bool updating_ = false;
};

} // namespace hepatica
