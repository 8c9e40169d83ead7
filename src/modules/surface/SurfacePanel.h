#pragma once
// Panel of the Surface module: input (model, or segmentation and segment),
// repair / smoothing / remeshing options, Check, Run (TaskRunner: progress,
// cancel, scene untouched unless it succeeds) and the report table.
#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace hepatica {

class DisplayableNode;
class ModuleContext;
class SceneObserver;
class SurfaceLogic;
struct SurfaceParameters;
template <class T> class NodeComboBox;

class SurfacePanel : public QWidget {
  Q_OBJECT
public:
  SurfacePanel(SurfaceLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~SurfacePanel() override;

private:
  SurfaceParameters parameters() const;
  void fillSegments();
  void check();
  void run();
  void showRows(const std::vector<std::pair<std::string, std::string>>& rows);

  SurfaceLogic* logic_;
  ModuleContext* context_;
  NodeComboBox<DisplayableNode>* input_;
  QComboBox* segment_;
  QCheckBox* repair_;
  QCheckBox* volumetric_;
  QCheckBox* cutHandles_;
  QDoubleSpinBox* maxHandleLoop_;
  QSpinBox* smoothing_;
  QSpinBox* vertices_;
  QDoubleSpinBox* edgeLength_;
  QCheckBox* hideInput_;
  QPushButton* check_;
  QPushButton* run_;
  QPushButton* cancel_;
  QTableWidget* report_;
  QLabel* message_;
  SceneObserver* segmentsObserver_;
};

} // namespace hepatica
