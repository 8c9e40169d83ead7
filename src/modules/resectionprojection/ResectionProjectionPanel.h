#pragma once
// Panel of the Resection Projection module: livers, landmarks, curves,
// optional reference, landmark subsets, gamma and the shape refinement; Run on the TaskRunner
// (progress, cancel, scene untouched unless it succeeds); the Table-4-style
// table and the Figure-10-style chart, with "Save chart" (PNG/SVG).
#include <map>
#include <memory>
#include <string>

#include <QWidget>

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QPushButton;
class QTableWidget;

namespace hepatica {

class MarkupsNode;
class Node;
class ModelNode;
class ModuleContext;
class ResectionProjectionLogic;
class SceneObserver;
class SegmentationNode;
struct ResectionProjectionResult;
template <class T> class NodeComboBox;

class ResectionProjectionPanel : public QWidget {
  Q_OBJECT
public:
  ResectionProjectionPanel(ResectionProjectionLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~ResectionProjectionPanel() override;

  /// Writes the last chart (.png or .svg); false (with a message) when there is none.
  bool saveChart(const QString& path);

private:
  void run();
  void showResult(const ResectionProjectionResult& r);
  void refillCurves();
  /// Whether a change of `node` changes what the curve lists show: a curve
  /// appearing, going or renamed (not its points moving, e.g. in a drag).
  bool changesCurveLists(unsigned long event, Node* node) const;
  void chooseChartFile();

  ResectionProjectionLogic* logic_;
  ModuleContext* context_;
  NodeComboBox<ModelNode>* sourceModel_;
  NodeComboBox<ModelNode>* targetModel_;
  NodeComboBox<ModelNode>* referenceModel_;
  NodeComboBox<MarkupsNode>* sourceLandmarks_;
  NodeComboBox<MarkupsNode>* targetLandmarks_;
  NodeComboBox<MarkupsNode>* referenceLandmarks_;
  QCheckBox* useReference_;
  QCheckBox* projectSegments_;
  NodeComboBox<SegmentationNode>* targetSegments_;
  NodeComboBox<SegmentationNode>* sourceLabel_;
  QTableWidget* segmentTable_;
  QListWidget* targetCurves_;
  QListWidget* sourceCurves_;
  QLineEdit* subsets_;
  QDoubleSpinBox* gamma_;
  QCheckBox* refineByShape_;
  QCheckBox* anchorNotch_;   // the named curves' end at the umbilical notch onto the source's proposed notch
  QLineEdit* anchorCurves_;  // their names
  QCheckBox* anchorSuperior_; // and their other end onto the proposed superior end
  QPushButton* run_;
  QPushButton* cancel_;
  QTableWidget* table_;
  QLabel* chart_;
  QPushButton* saveChart_;
  QLabel* notes_;
  std::unique_ptr<SceneObserver> observer_;
  std::map<std::string, std::string> listedNames_; // curve ID -> the name the lists show
  std::shared_ptr<const ResectionProjectionResult> last_;
};

} // namespace hepatica
