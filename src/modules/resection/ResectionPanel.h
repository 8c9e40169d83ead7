#pragma once
// Panel of the Resection module: inputs and "Compute paths and segments"
// (TaskRunner: progress, cancel, scene untouched unless it succeeds), the
// hand-drawn resection curve and plane, and the virtual resection with its
// volume table and report.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QListWidgetItem;
class QPushButton;
class QTableWidget;

namespace hepatica {

class DisplayableNode;
class MarkupsNode;
class ModuleContext;
class Node;
class ResectionLogic;
class SceneObserver;
class SegmentationNode;
struct ResectionResult;
struct PlanResult;
template <class T> class NodeComboBox;

class ResectionPanel : public QWidget {
  Q_OBJECT
public:
  ResectionPanel(ResectionLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~ResectionPanel() override;

  bool drawing() const;
  void setDrawing(bool on);
  MarkupsNode* currentDrawnPoints() const;

private:
  QWidget* buildPlanGroup();
  QWidget* buildDrawGroup();
  QWidget* buildResectGroup();
  void guessInputs();
  void computePlan();
  void showPlan(const PlanResult& r);
  void newCurve();
  void onPointPlaced(const std::array<double, 3>& lps, const QString& view);
  void placePlaneAt(const std::array<double, 3>& lps, const QString& view);
  void newSurface();
  /// The liver curves are checked against: the chosen segments' liver, else the chosen liver.
  std::string curveLiverID() const;
  void checkCurve(QListWidgetItem* item);
  void snapCheckedCurves();
  void showWarnings(const std::vector<std::string>& warnings);
  void refreshPoints();
  void refreshCurves();
  void resect();
  void showResection(const ResectionResult& r);
  void saveReport();
  void onSceneEvent(unsigned long event, Node* node);
  void startTask(); ///< disables Compute and Resect, enables Cancel, until the task finishes

  ResectionLogic* logic_;
  ModuleContext* context_;
  NodeComboBox<DisplayableNode>* liver_;
  NodeComboBox<DisplayableNode>* portal_;
  NodeComboBox<DisplayableNode>* hepatic_;
  NodeComboBox<DisplayableNode>* tumour_;
  QCheckBox* useTumour_;
  QComboBox* method_;
  QComboBox* leftBoundary_;
  QDoubleSpinBox* spacing_;
  QPushButton* compute_;
  QPushButton* cancel_;
  QLabel* planStatus_;
  NodeComboBox<MarkupsNode>* drawn_;
  QPushButton* draw_;
  QPushButton* placePlane_;
  QCheckBox* closed_;
  QDoubleSpinBox* tolerance_;
  QTableWidget* points_;
  QLabel* drawStatus_;
  NodeComboBox<SegmentationNode>* segments_;
  QComboBox* by_;
  std::vector<QCheckBox*> segmentChecks_;
  NodeComboBox<MarkupsNode>* plane_;
  NodeComboBox<MarkupsNode>* surface_;
  QListWidget* curves_;
  QLabel* curvesStatus_;
  QComboBox* side_;
  QPushButton* resect_;
  QTableWidget* volumes_;
  QLabel* flrv_;
  int moveRow_ = -1; // the next click moves this control point instead of adding one
  bool filling_ = false;
  std::unique_ptr<SceneObserver> observer_;
};

} // namespace hepatica
