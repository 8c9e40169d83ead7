#include "LandmarksPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>

#include "LandmarksLogic.h"
#include "common/NodeComboBox.h"
#include "common/SceneObserver.h"
#include "common/ViewsAdapter.h"
#include "io/IOCommon.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "shell/ModuleContext.h"

namespace hepatica {

namespace {
QPushButton* button(const QString& text, const QString& name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(name);
  return b;
}
} // namespace

LandmarksPanel::LandmarksPanel(LandmarksLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  model_ = new NodeComboBox<ModelNode>(logic->scene(), this);
  model_->setObjectName("modelCombo");
  template_ = new QComboBox(this);
  template_->setObjectName("templateCombo");
  auto* loadTemplateButton = button(tr("Load…"), "loadTemplateButton", this);
  auto* templateRow = new QHBoxLayout;
  templateRow->addWidget(template_, 1);
  templateRow->addWidget(loadTemplateButton);
  landmarks_ = new NodeComboBox<MarkupsNode>(logic->scene(), this);
  landmarks_->setObjectName("landmarksCombo");
  landmarks_->setFilter([](const MarkupsNode* n) { return n->hasAttribute(kTemplateAttribute); });
  auto* newButton = button(tr("New"), "newLandmarksButton", this);
  auto* nodeRow = new QHBoxLayout;
  nodeRow->addWidget(landmarks_, 1);
  nodeRow->addWidget(newButton);
  form->addRow(tr("Model:"), model_);
  form->addRow(tr("Template:"), templateRow);
  form->addRow(tr("Landmarks:"), nodeRow);
  layout->addLayout(form);

  auto* actions = new QHBoxLayout;
  place_ = button(tr("Place next"), "placeButton", this);
  place_->setCheckable(true);
  auto* proposeButton = button(tr("Propose"), "proposeButton", this);
  auto* acceptButton = button(tr("Accept all"), "acceptAllButton", this);
  auto* pathsButton = button(tr("On paths"), "onPathsButton", this);
  pathsButton->setToolTip(tr("Place the landmarks defined on the resection paths (hepatectomy-11: 3-5, 7-11) on this "
                             "model's LHV ... RPV curves from the Resection module"));
  // Automatic: the model's axes unless its shape shows they are not the
  // patient's; from the shape: the same proposals however the model is turned.
  frame_ = new QComboBox(this);
  frame_->setObjectName("proposalFrameCombo");
  frame_->addItem(tr("Frame: automatic"), int(ProposalFrame::Auto));
  frame_->addItem(tr("Frame: patient (LPS)"), int(ProposalFrame::Patient));
  frame_->addItem(tr("Frame: from the shape"), int(ProposalFrame::Shape));
  frame_->setToolTip(tr("The frame the proposal rules read the surface in (docs/landmarks.md)"));
  actions->addWidget(place_);
  actions->addWidget(proposeButton);
  actions->addWidget(frame_);
  actions->addWidget(pathsButton);
  actions->addWidget(acceptButton);
  layout->addLayout(actions);
  // Two livers exported in different frames are read alike only when their
  // frame is chosen for the pair (docs/landmarks.md "Session 8").
  pair_ = new QCheckBox(tr("Same frame as the other liver:"), this);
  pair_->setObjectName("pairFrameCheck");
  pair_->setToolTip(tr("With the frame on automatic, choose one frame for this liver and the other one of the pair, "
                       "so that the proposals on both correspond (as hepatica-cli landmarks --frame-with)"));
  pairWith_ = new NodeComboBox<ModelNode>(logic->scene(), this);
  pairWith_->setObjectName("pairModelCombo");
  pairWith_->setEnabled(false);
  auto* pairRow = new QHBoxLayout;
  pairRow->addWidget(pair_);
  pairRow->addWidget(pairWith_, 1);
  layout->addLayout(pairRow);
  connect(pair_, &QCheckBox::toggled, pairWith_, &QWidget::setEnabled);

  table_ = new QTableWidget(0, 4, this);
  table_->setObjectName("landmarkTable");
  table_->setHorizontalHeaderLabels({tr("Label"), tr("Name"), tr("State"), tr("Position (LPS)")});
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  layout->addWidget(table_, 1);

  auto* rowActions = new QHBoxLayout;
  auto* replaceButton = button(tr("Re-place"), "replaceButton", this);
  auto* acceptButtonRow = button(tr("Accept"), "acceptButton", this);
  auto* skipButton = button(tr("Skip"), "skipButton", this);
  auto* clearButton = button(tr("Clear"), "clearButton", this);
  auto* deleteButton = button(tr("Delete"), "deleteButton", this);
  for (auto* b : {replaceButton, acceptButtonRow, skipButton, clearButton, deleteButton}) rowActions->addWidget(b);
  layout->addLayout(rowActions);

  auto* files = new QHBoxLayout;
  auto* saveButton = button(tr("Save…"), "saveButton", this);
  auto* loadButton = button(tr("Load…"), "loadButton", this);
  files->addWidget(saveButton);
  files->addWidget(loadButton);
  files->addStretch(1);
  layout->addLayout(files);
  status_ = new QLabel(this);
  status_->setObjectName("statusLabel");
  status_->setWordWrap(true);
  layout->addWidget(status_);

  connect(newButton, &QPushButton::clicked, this, &LandmarksPanel::createLandmarks);
  connect(loadTemplateButton, &QPushButton::clicked, this, &LandmarksPanel::loadTemplate);
  connect(place_, &QPushButton::toggled, this, [this](bool on) {
    views::setPlacementMode(context_, on);
    if (!on) replaceRow_ = -1;
  });
  connect(proposeButton, &QPushButton::clicked, this, &LandmarksPanel::propose);
  connect(pathsButton, &QPushButton::clicked, this, &LandmarksPanel::placeOnPaths);
  connect(acceptButton, &QPushButton::clicked, this, [this] { logic_->confirmAll(currentLandmarks()); });
  connect(replaceButton, &QPushButton::clicked, this, [this] {
    replaceRow_ = selectedRow();
    if (replaceRow_ >= 0) setPlacing(true);
  });
  connect(acceptButtonRow, &QPushButton::clicked, this, [this] { withSelected(&LandmarksLogic::confirm); });
  connect(skipButton, &QPushButton::clicked, this, [this] { withSelected(&LandmarksLogic::skip); });
  connect(clearButton, &QPushButton::clicked, this, [this] { withSelected(&LandmarksLogic::unplace); });
  connect(deleteButton, &QPushButton::clicked, this, [this] { withSelected(&LandmarksLogic::remove); });
  connect(saveButton, &QPushButton::clicked, this, &LandmarksPanel::save);
  connect(loadButton, &QPushButton::clicked, this, &LandmarksPanel::load);
  connect(landmarks_, &QComboBox::currentIndexChanged, this, [this] {
    if (ModelNode* m = logic_->modelOf(currentLandmarks())) model_->setCurrentNode(m);
    refreshTable();
  });
  connect(table_, &QTableWidget::cellChanged, this, &LandmarksPanel::onCellChanged);
  views::onPointPlaced(context_, this, [this](const Vec3& lps, const QString&) { onPointPlaced(lps); });
  observer_ = std::make_unique<SceneObserver>(logic->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
  refreshTemplates();
  refreshTable();
}

LandmarksPanel::~LandmarksPanel() {
  if (placing()) views::setPlacementMode(context_, false);
}

bool LandmarksPanel::placing() const { return place_->isChecked(); }
void LandmarksPanel::setPlacing(bool on) { place_->setChecked(on); }

MarkupsNode* LandmarksPanel::currentLandmarks() const { return landmarks_->currentNode(); }

void LandmarksPanel::refreshTemplates() {
  const QString current = template_->currentData().toString();
  QSignalBlocker block(template_);
  template_->clear();
  for (const auto& t : logic_->templates())
    template_->addItem(QString::fromStdString(t.name), QString::fromStdString(t.id));
  const int i = template_->findData(current);
  template_->setCurrentIndex(i >= 0 ? i : 0);
}

void LandmarksPanel::onPointPlaced(const Vec3& lps) {
  MarkupsNode* node = currentLandmarks();
  if (!placing() || !node) return;
  if (!logic_->modelOf(node)) {
    status_->setText(tr("These landmarks belong to no model: create them for a model first."));
    return;
  }
  const int row = replaceRow_ >= 0 ? (logic_->place(node, replaceRow_, lps) ? replaceRow_ : -1)
                                   : logic_->placeNext(node, lps);
  replaceRow_ = -1;
  if (row < 0) {
    status_->setText(tr("Nothing placed: every landmark is placed or skipped (select a row and press Re-place), "
                        "or the node is locked."));
    return;
  }
  status_->setText(tr("Placed %1.").arg(QString::fromStdString(node->point(row).label)));
  if (nextUnplaced(*node) < 0) setPlacing(false);
}

void LandmarksPanel::onSceneEvent(unsigned long event, Node* node) {
  if (event == Scene::EndBatchProcessEvent || !node || node == currentLandmarks()) refreshTable();
}

int LandmarksPanel::selectedRow() const {
  const auto rows = table_->selectionModel()->selectedRows();
  return rows.isEmpty() ? -1 : rows.front().row();
}

void LandmarksPanel::refreshTable() {
  MarkupsNode* node = currentLandmarks();
  const int selected = selectedRow();
  filling_ = true;
  table_->setRowCount(node ? node->pointCount() : 0);
  for (int i = 0; node && i < node->pointCount(); ++i) {
    const ControlPoint& p = node->point(i);
    const LandmarkState s = landmarkState(*node, i);
    auto item = [&](const QString& text, bool editable) {
      auto* it = new QTableWidgetItem(text);
      if (!editable) it->setFlags(it->flags() & ~Qt::ItemIsEditable);
      return it;
    };
    table_->setItem(i, 0, item(QString::fromStdString(p.label), true));
    table_->setItem(i, 1, item(QString::fromStdString(p.description), false));
    table_->setItem(i, 2, item(QString::fromStdString(toString(s)), false));
    const bool positioned = s == LandmarkState::Placed || s == LandmarkState::Proposed;
    table_->setItem(i, 3, item(positioned ? QString("%1, %2, %3").arg(p.position[0], 0, 'f', 1)
                                                .arg(p.position[1], 0, 'f', 1).arg(p.position[2], 0, 'f', 1)
                                          : QString(), false));
  }
  if (selected >= 0 && selected < table_->rowCount()) table_->selectRow(selected);
  filling_ = false;
  if (node) {
    int placed = 0;
    for (int i = 0; i < node->pointCount(); ++i) placed += landmarkState(*node, i) == LandmarkState::Placed;
    const int next = nextUnplaced(*node);
    status_->setText(tr("%1 of %2 placed.").arg(placed).arg(node->pointCount()) +
                     (next >= 0 ? tr(" Next: %1 %2").arg(QString::fromStdString(node->point(next).label),
                                                         QString::fromStdString(node->point(next).description))
                                : QString()));
  }
}

void LandmarksPanel::onCellChanged(int row, int column) {
  MarkupsNode* node = currentLandmarks();
  if (filling_ || column != 0 || !node || row >= node->pointCount()) return;
  const std::string label = table_->item(row, 0)->text().trimmed().toStdString();
  if (!logic_->rename(node, row, label)) {
    status_->setText(tr("Label '%1' refused (empty, used by another landmark, or locked).").arg(QString::fromStdString(label)));
    refreshTable();
  }
}

void LandmarksPanel::withSelected(bool (LandmarksLogic::*edit)(MarkupsNode*, int)) {
  const int row = selectedRow();
  if (row >= 0) (logic_->*edit)(currentLandmarks(), row);
}

void LandmarksPanel::createLandmarks() {
  ModelNode* model = model_->currentNode();
  const LandmarkTemplate* t = logic_->findTemplate(template_->currentData().toString().toStdString());
  if (!model || !t) {
    context_->showError(tr("Landmarks"), tr("Choose a model and a template first."));
    return;
  }
  if (!logic_->surfaceOf(model)) {
    context_->showError(tr("Landmarks"), tr("Model '%1' has no triangle surface to place landmarks on.")
                                             .arg(QString::fromStdString(model->name())));
    return;
  }
  MarkupsNode* node = logic_->createLandmarks(model, *t);
  landmarks_->setCurrentNode(node);
  refreshTable();
}

void LandmarksPanel::loadTemplate() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Load landmark template"), {}, tr("Templates (*.json)"));
  if (path.isEmpty()) return;
  try {
    const LandmarkTemplate& t = logic_->loadTemplate(path.toStdString());
    refreshTemplates();
    template_->setCurrentIndex(template_->findData(QString::fromStdString(t.id)));
  } catch (const std::exception& e) {
    context_->showError(tr("Load template"), QString::fromStdString(e.what()));
  }
}

void LandmarksPanel::propose() {
  MarkupsNode* node = currentLandmarks();
  if (!node) return;
  try {
    const FrameChoice frame = logic_->proposalFrame(node, ProposalFrame(frame_->currentData().toInt()),
                                                    pair_->isChecked() ? pairWith_->currentNode() : nullptr);
    ProposalOptions options;
    options.frame = frame.frame;
    const int n = logic_->propose(node, options);
    QString message = tr("Proposed %1 landmarks: accept them or move them with Re-place.").arg(n);
    if (!frame.reason.empty()) message += " " + tr("Frame: %1.").arg(QString::fromStdString(frame.reason));
    status_->setText(message);
    context_->showStatus(message);
  } catch (const std::exception& e) {
    context_->showError(tr("Propose landmarks"), QString::fromStdString(e.what()));
  }
}

void LandmarksPanel::placeOnPaths() {
  MarkupsNode* node = currentLandmarks();
  if (!node) return;
  const std::vector<MarkupsNode*> curves = logic_->pathCurvesFor(node);
  if (curves.empty()) {
    status_->setText(tr("No resection paths (LHV ... RPV) for this model: compute them in the Resection module first."));
    return;
  }
  try {
    // The sides of the path rules (superior, anterior, ...) are read in the proposals' frame.
    PathLandmarkOptions options;
    options.frame = logic_->proposalFrame(node, ProposalFrame(frame_->currentData().toInt()),
                                          pair_->isChecked() ? pairWith_->currentNode() : nullptr)
                        .frame;
    const int n = logic_->placeOnPaths(node, curves, options);
    QStringList names;
    for (const MarkupsNode* c : curves) names << QString::fromStdString(c->name());
    const QString message = tr("Placed %1 landmarks on the resection paths (%2): accept them or move them with Re-place.")
                                .arg(n)
                                .arg(names.join(", "));
    status_->setText(message);
    context_->showStatus(message);
  } catch (const std::exception& e) {
    context_->showError(tr("Landmarks on the resection paths"), QString::fromStdString(e.what()));
  }
}

void LandmarksPanel::save() {
  MarkupsNode* node = currentLandmarks();
  if (!node) return;
  const QString path = QFileDialog::getSaveFileName(this, tr("Save landmarks"), QString::fromStdString(node->name()) + ".mrk.json",
                                                    tr("Markups (*.mrk.json)"));
  if (path.isEmpty()) return;
  try {
    LandmarksLogic::save(node, path.toStdString());
  } catch (const std::exception& e) {
    context_->showError(tr("Save landmarks"), QString::fromStdString(e.what()));
  }
}

void LandmarksPanel::load() {
  ModelNode* model = model_->currentNode();
  if (!model) {
    context_->showError(tr("Load landmarks"), tr("Choose the model the landmarks belong to first."));
    return;
  }
  const QString path = QFileDialog::getOpenFileName(this, tr("Load landmarks"), {}, tr("Markups (*.mrk.json *.json *.csv)"));
  if (path.isEmpty()) return;
  try {
    landmarks_->setCurrentNode(logic_->load(path.toStdString(), model));
  } catch (const std::exception& e) {
    context_->showError(tr("Load landmarks"), QString::fromStdString(e.what()));
  }
}

} // namespace hepatica
