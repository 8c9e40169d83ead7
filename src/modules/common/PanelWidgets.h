#pragma once
// Pieces several module panels build the same way: the Run / Cancel row of a
// task, the read-only "Quantity / Value" report table, and a landmark list
// that follows the liver chosen beside it.
// Header-only and moc-free, like the rest of common/.
#include <QBoxLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QPushButton>
#include <QTableWidget>

#include "common/NodeComboBox.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "shell/TaskRunner.h"

namespace hepatica {

struct RunCancelButtons {
  QPushButton* run = nullptr;
  QPushButton* cancel = nullptr;
};

/// "Run" and "Cancel" (object names runButton / cancelButton) in a row added
/// to `layout`; Cancel starts disabled and cancels the runner's task.
inline RunCancelButtons addRunCancelRow(QWidget* parent, QBoxLayout* layout, TaskRunner* tasks) {
  RunCancelButtons b;
  auto* row = new QHBoxLayout;
  b.run = new QPushButton(QObject::tr("Run"), parent);
  b.run->setObjectName("runButton");
  b.cancel = new QPushButton(QObject::tr("Cancel"), parent);
  b.cancel->setObjectName("cancelButton");
  b.cancel->setEnabled(false);
  row->addWidget(b.run);
  row->addWidget(b.cancel);
  layout->addLayout(row);
  QObject::connect(b.cancel, &QPushButton::clicked, tasks, &TaskRunner::cancel);
  return b;
}

/// A read-only two-column "Quantity / Value" table (object name reportTable)
/// added to `layout` with stretch, for a run's figures.
inline QTableWidget* addReportTable(QWidget* parent, QBoxLayout* layout) {
  auto* t = new QTableWidget(0, 2, parent);
  t->setObjectName("reportTable");
  t->setHorizontalHeaderLabels({QObject::tr("Quantity"), QObject::tr("Value")});
  t->horizontalHeader()->setStretchLastSection(true);
  t->verticalHeader()->hide();
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(t, 1);
  return t;
}

/// Selects in `landmarks` the first point list bound to the liver chosen in
/// `model` (role::LandmarksOf); leaves it alone when the liver has none.
inline void selectLandmarksOf(Scene* scene, const NodeComboBox<ModelNode>* model,
                              NodeComboBox<MarkupsNode>* landmarks) {
  const ModelNode* m = model->currentNode();
  if (!m || !scene) return;
  for (auto* n : scene->nodesOfType<MarkupsNode>())
    if (n->referenceID(role::LandmarksOf) == m->id()) return landmarks->setCurrentNode(n);
}

} // namespace hepatica
