#pragma once
#include <chrono>
#include <map>
#include <memory>
#include <string>

#include <QWidget>

#include "LiverSegmentationLogic.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QToolBox;

namespace hepatica {

class MarkupsNode;
class ModuleContext;
class Node;
class SceneObserver;
class VolumeNode;
template <class T> class NodeComboBox;

/// The Liver Segmentation module's panel: inputs, every parameter (by stage),
/// Run/Cancel through the task runner, per-stage timings, map overlays.
class LiverSegmentationPanel : public QWidget {
  Q_OBJECT
public:
  LiverSegmentationPanel(LiverSegmentationLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~LiverSegmentationPanel() override;

  VolumeNode* currentVolume() const;
  MarkupsNode* currentSeeds() const;
  /// The parameters the form shows.
  LiverSegmentationParameters parameters() const;
  void setParameters(const LiverSegmentationParameters& params);
  bool running() const { return running_; }

public slots:
  /// Starts the segmentation; false (with a message) when the inputs are
  /// bad or another task runs.
  bool startRun();
  void cancelRun();
  void applyPreset(const QString& name);

private:
  QWidget* buildInputBox();
  QWidget* buildParameterBox();
  QWidget* buildRunBox();
  QWidget* fieldWidget(const ParameterField& f, QWidget* parent);
  void setFieldValue(QWidget* w, const ParameterField& f);
  nlohmann::json fieldValue(const ParameterField& f) const;
  void markChanged();
  void onSceneEvent(unsigned long event, Node* node);
  void onFinished(bool ok, const QString& message);
  void showResult(const LiverSegmentationResult& r, double wallSeconds, double applySeconds);
  void loadParameters();
  void saveParameters();
  std::string overlayKind() const;

  LiverSegmentationLogic* logic_;
  ModuleContext* context_;
  NodeComboBox<VolumeNode>* volume_ = nullptr;
  NodeComboBox<MarkupsNode>* seeds_ = nullptr;
  QComboBox* preset_ = nullptr;
  QToolBox* stages_ = nullptr;
  std::vector<ParameterField> fields_;         ///< layout of the form (values: the preset's)
  std::map<std::string, QWidget*> editors_;    ///< by field path
  std::map<std::string, QLabel*> labels_;
  QCheckBox* keepMaps_ = nullptr;
  QComboBox* overlay_ = nullptr;
  QPushButton* run_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* stage_ = nullptr;
  QLabel* summary_ = nullptr;
  QTableWidget* timings_ = nullptr;
  std::unique_ptr<SceneObserver> observer_;
  bool running_ = false;
  bool updating_ = false;
  std::chrono::steady_clock::time_point runStart_;
};

} // namespace hepatica
