#pragma once
// Panel of the Spherical Mapping module: inputs, Run (TaskRunner: progress,
// cancel, scene untouched unless it succeeds), the angle-distortion
// histogram and the report table.
#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableWidget;

namespace hepatica {

class HistogramWidget;
class MarkupsNode;
class ModelNode;
class ModuleContext;
class SphereMappingLogic;
struct SphereMappingResult;
struct SphereMappingNodes;
template <class T> class NodeComboBox;

class SphereMappingPanel : public QWidget {
  Q_OBJECT
public:
  SphereMappingPanel(SphereMappingLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~SphereMappingPanel() override;

private:
  void run();
  void showResult(const SphereMappingResult& r, const SphereMappingNodes& ids, bool separateViews);
  void showInViews();
  void showHistogram();

  SphereMappingLogic* logic_;
  ModuleContext* context_;
  NodeComboBox<ModelNode>* sourceModel_;
  NodeComboBox<ModelNode>* targetModel_;
  NodeComboBox<MarkupsNode>* sourceLandmarks_;
  NodeComboBox<MarkupsNode>* targetLandmarks_;
  QLineEdit* subset_;
  QDoubleSpinBox* gamma_;
  QComboBox* display_;
  QComboBox* leftView_;
  QComboBox* rightView_;
  QPushButton* run_;
  QPushButton* cancel_;
  QComboBox* histogramOf_;
  HistogramWidget* histogram_;
  QTableWidget* report_;
  QLabel* notes_;
  struct Histograms;
  Histograms* histograms_;
  SphereMappingNodes* last_; // nodes of the last result (for the view choices)
};

} // namespace hepatica
