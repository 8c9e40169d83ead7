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

class ModuleContext;
class Node;
class SceneObserver;
class VolumeNode;
class VolumesLogic;
template <class T> class NodeComboBox;

/// The Volumes module's panel: pick a volume, read its geometry, adjust its
/// display and resample it.
class VolumesPanel : public QWidget {
  Q_OBJECT
public:
  VolumesPanel(VolumesLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~VolumesPanel() override;

  VolumeNode* currentVolume() const;
  void setCurrentVolume(VolumeNode* volume);
public slots:
  /// Starts resampling the current volume with the panel's settings through
  /// ModuleContext::tasks(); false when it could not start.
  bool startResample();

private:
  QWidget* buildInfoBox();
  QWidget* buildDisplayBox();
  QWidget* buildResampleBox();
  void onSceneEvent(unsigned long event, Node* node);
  void refresh();
  void refreshInfo();
  void refreshDisplay();
  void applyWindowLevel(double window, double level);

  VolumesLogic* logic_;
  ModuleContext* context_;
  NodeComboBox<VolumeNode>* volumeCombo_ = nullptr;
  QLabel* info_ = nullptr;
  QSlider* windowSlider_ = nullptr;
  QSlider* levelSlider_ = nullptr;
  QDoubleSpinBox* windowSpin_ = nullptr;
  QDoubleSpinBox* levelSpin_ = nullptr;
  QComboBox* colorMap_ = nullptr;
  QCheckBox* interpolate_ = nullptr;
  QDoubleSpinBox* spacing_[3] = {nullptr, nullptr, nullptr};
  QComboBox* interpolation_ = nullptr;
  QPushButton* resampleButton_ = nullptr;
  QWidget* displayBox_ = nullptr;
  std::unique_ptr<SceneObserver> observer_;
  bool updating_ = false;
};

} // namespace hepatica
