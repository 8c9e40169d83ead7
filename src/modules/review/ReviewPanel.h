#pragma once
#include <memory>
#include <optional>

#include <QWidget>

#include "ReviewLogic.h"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace hepatica {

class ModuleContext;
class Node;
class SceneObserver;
class SegmentationNode;
template <class T> class NodeComboBox;

/// The Review module's panel: inputs, Compute (on the task runner), the
/// metrics table, jump to the largest error, clear.
class ReviewPanel : public QWidget {
  Q_OBJECT
public:
  enum Row { VOE, RVD, ASD, RMSD, MSD, Total, RowCount };
  ReviewPanel(ReviewLogic* logic, ModuleContext* context, QWidget* parent = nullptr);
  ~ReviewPanel() override;

  /// Starts the comparison of the chosen inputs; false when it could not start.
  bool compute();

private:
  void refillSegments();
  void refillReferences();
  void refillReferenceLabels();
  void onSceneEvent(unsigned long event, Node* node);
  void showResult(const ReviewLogic::Result& result, const ImageGeometry& geometry);
  void clearTable();
  void jumpToLargestError();
  ReviewLogic::Inputs inputs() const;

  ReviewLogic* logic_;
  ModuleContext* context_;
  NodeComboBox<SegmentationNode>* segmentation_ = nullptr;
  QComboBox* segment_ = nullptr;
  QComboBox* reference_ = nullptr;
  QComboBox* referenceLabel_ = nullptr;
  QPushButton* compute_ = nullptr;
  QPushButton* jump_ = nullptr;
  QPushButton* clear_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* summary_ = nullptr;
  std::unique_ptr<SceneObserver> observer_;
  std::optional<Vec3> largestError_;
  bool batch_ = false;
};

} // namespace hepatica
