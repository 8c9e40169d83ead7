#include "ModelsPanel.h"

#include <cmath>

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

#include "ModelsLogic.h"
#include "common/NodeListWidget.h"
#include "common/SceneObserver.h"
#include "scene/DisplayNode.h"
#include "scene/ModelNode.h"
#include "shell/ModuleContext.h"

namespace hepatica {

namespace {

QColor toQColor(const Color& c) { return QColor::fromRgbF(c[0], c[1], c[2]); }
Color fromQColor(const QColor& c) { return {c.redF(), c.greenF(), c.blueF()}; }

void setSwatch(QPushButton* b, const QColor& c) {
  b->setStyleSheet(QStringLiteral("QPushButton { background-color: %1; min-width: 48px; }").arg(c.name()));
}

QDoubleSpinBox* rangeBox(QWidget* parent) {
  auto* s = new QDoubleSpinBox(parent);
  s->setRange(-1e9, 1e9);
  s->setDecimals(3);
  s->setKeyboardTracking(false);
  return s;
}

} // namespace

ModelsPanel::ModelsPanel(ModelsLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  list_ = new NodeListWidget<ModelNode>(logic->scene(), this);
  list_->setObjectName(QStringLiteral("modelList"));
  list_->setMaximumHeight(160);
  info_ = new QLabel(this);
  info_->setObjectName(QStringLiteral("modelInfo"));
  info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* infoBox = new QGroupBox(tr("Information"), this);
  (new QVBoxLayout(infoBox))->addWidget(info_);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(list_);
  layout->addWidget(displayBox_ = buildDisplayBox());
  layout->addWidget(scalarsBox_ = buildScalarsBox());
  layout->addWidget(infoBox);
  layout->addStretch();

  connect(list_, &QListWidget::currentRowChanged, this, &ModelsPanel::refresh);
  observer_ = std::make_unique<SceneObserver>(logic->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
  refresh();
}

ModelsPanel::~ModelsPanel() = default;

ModelNode* ModelsPanel::currentModel() const { return list_->currentNode(); }
void ModelsPanel::setCurrentModel(ModelNode* model) { list_->setCurrentNode(model); }

QWidget* ModelsPanel::buildDisplayBox() {
  auto* box = new QGroupBox(tr("Display"), this);
  auto* form = new QFormLayout(box);
  visible_ = new QCheckBox(tr("Visible"), box);
  color_ = new QPushButton(box);
  color_->setObjectName(QStringLiteral("modelColor"));
  color_->setToolTip(tr("Choose the model's colour"));
  opacity_ = new QSlider(Qt::Horizontal, box);
  opacity_->setObjectName(QStringLiteral("modelOpacity"));
  opacity_->setRange(0, 100);
  edges_ = new QCheckBox(tr("Show edges"), box);
  sliceIntersection_ = new QCheckBox(tr("Show intersection in slice views"), box);
  form->addRow(visible_);
  form->addRow(tr("Colour:"), color_);
  form->addRow(tr("Opacity:"), opacity_);
  form->addRow(edges_);
  form->addRow(sliceIntersection_);

  connect(visible_, &QCheckBox::toggled, this, [this](bool on) { if (!updating_) logic_->setVisible(currentModel(), on); });
  connect(edges_, &QCheckBox::toggled, this, [this](bool on) { if (!updating_) logic_->setEdgesVisible(currentModel(), on); });
  connect(sliceIntersection_, &QCheckBox::toggled, this,
          [this](bool on) { if (!updating_) logic_->setSliceIntersectionVisible(currentModel(), on); });
  connect(color_, &QPushButton::clicked, this, &ModelsPanel::pickColor);
  // One undo step per drag.
  connect(opacity_, &QSlider::sliderPressed, this, [this] { logic_->beginInteraction(currentModel(), "Model opacity"); });
  connect(opacity_, &QSlider::sliderReleased, this, [this] { logic_->endInteraction(); });
  connect(opacity_, &QSlider::valueChanged, this,
          [this](int v) { if (!updating_) logic_->setOpacity(currentModel(), v / 100.0); });
  return box;
}

QWidget* ModelsPanel::buildScalarsBox() {
  auto* box = new QGroupBox(tr("Scalars"), this);
  auto* form = new QFormLayout(box);
  arrays_ = new QComboBox(box);
  arrays_->setObjectName(QStringLiteral("modelArrays"));
  colorMap_ = new QComboBox(box);
  for (const auto& m : ModelsLogic::colorMaps()) colorMap_->addItem(QString::fromStdString(m));
  rangeMin_ = rangeBox(box);
  rangeMax_ = rangeBox(box);
  auto* dataRange = new QPushButton(tr("Data range"), box);
  auto* range = new QHBoxLayout;
  range->addWidget(rangeMin_);
  range->addWidget(rangeMax_);
  range->addWidget(dataRange);
  form->addRow(tr("Colour by:"), arrays_);
  form->addRow(tr("Colour map:"), colorMap_);
  form->addRow(tr("Range:"), range);

  connect(arrays_, &QComboBox::currentIndexChanged, this, [this] {
    if (!updating_) resetRangeToData(); // a new array starts with its own range
  });
  connect(colorMap_, &QComboBox::currentIndexChanged, this, &ModelsPanel::applyScalars);
  connect(rangeMin_, &QDoubleSpinBox::valueChanged, this, &ModelsPanel::applyScalars);
  connect(rangeMax_, &QDoubleSpinBox::valueChanged, this, &ModelsPanel::applyScalars);
  connect(dataRange, &QPushButton::clicked, this, &ModelsPanel::resetRangeToData);
  return box;
}

void ModelsPanel::onSceneEvent(unsigned long event, Node* node) {
  if (event == Scene::EndBatchProcessEvent) return refresh();
  if (event != Scene::NodeModifiedEvent || logic_->scene()->isBatchProcessing()) return;
  ModelNode* m = currentModel();
  if (!m || !node) return;
  if (node == m) refresh();
  else if (node == m->displayNode()) refreshDisplay();
}

void ModelsPanel::refresh() {
  refreshArrays();
  refreshDisplay();
  refreshInfo();
}

void ModelsPanel::refreshInfo() {
  ModelInfo i = ModelsLogic::info(currentModel());
  if (!i.valid) {
    info_->setText(tr("<i>No model selected.</i>"));
    return;
  }
  const auto& b = i.bounds;
  QString volume = i.closed ? tr("%1 ml").arg(i.volume / 1000.0, 0, 'f', 2) : tr("— (open surface)");
  info_->setText(tr("<table>"
                    "<tr><td>Points:</td><td>%1</td></tr><tr><td>Cells:</td><td>%2</td></tr>"
                    "<tr><td>Bounds (LPS):</td><td>[%3, %4] × [%5, %6] × [%7, %8] mm</td></tr>"
                    "<tr><td>Surface area:</td><td>%9 cm²</td></tr>"
                    "<tr><td>Volume:</td><td>%10</td></tr></table>")
                     .arg(i.points).arg(i.cells)
                     .arg(b[0], 0, 'f', 1).arg(b[1], 0, 'f', 1).arg(b[2], 0, 'f', 1)
                     .arg(b[3], 0, 'f', 1).arg(b[4], 0, 'f', 1).arg(b[5], 0, 'f', 1)
                     .arg(i.surfaceArea / 100.0, 0, 'f', 2).arg(volume));
}

void ModelsPanel::refreshArrays() {
  updating_ = true;
  QString current = arrays_->currentData().toString();
  arrays_->clear();
  arrays_->addItem(tr("Solid colour"), QString());
  for (const ScalarArray& a : ModelsLogic::scalarArrays(currentModel())) {
    QString name = QString::fromStdString(a.name);
    arrays_->addItem(a.pointData ? tr("%1 (point)").arg(name) : tr("%1 (cell)").arg(name), name);
  }
  ModelNode* m = currentModel();
  if (m && m->modelDisplay()) current = QString::fromStdString(m->modelDisplay()->activeScalars());
  int i = arrays_->findData(current);
  arrays_->setCurrentIndex(i >= 0 ? i : 0);
  updating_ = false;
}

void ModelsPanel::refreshDisplay() {
  ModelNode* m = currentModel();
  displayBox_->setEnabled(m != nullptr);
  scalarsBox_->setEnabled(m != nullptr);
  if (!m) return;
  updating_ = true;
  ModelDisplayNode* d = m->modelDisplay();
  visible_->setChecked(!d || d->visible());
  setSwatch(color_, toQColor(d ? d->color() : Color{0.9, 0.6, 0.4}));
  opacity_->setValue(static_cast<int>(std::lround((d ? d->opacity() : 1.0) * 100)));
  edges_->setChecked(d && d->edgesVisible());
  sliceIntersection_->setChecked(!d || d->sliceIntersectionVisible());
  if (d) {
    int i = arrays_->findData(QString::fromStdString(d->activeScalars()));
    arrays_->setCurrentIndex(i >= 0 ? i : 0);
    colorMap_->setCurrentText(QString::fromStdString(d->colorMap()));
    rangeMin_->setValue(d->scalarRange()[0]);
    rangeMax_->setValue(d->scalarRange()[1]);
  }
  updating_ = false;
}

void ModelsPanel::pickColor() {
  ModelNode* m = currentModel();
  if (!m) return;
  QColor initial = toQColor(m->modelDisplay() ? m->modelDisplay()->color() : Color{0.9, 0.6, 0.4});
  QColor c = QColorDialog::getColor(initial, this, tr("Model colour"));
  if (c.isValid()) logic_->setColor(m, fromQColor(c));
}

void ModelsPanel::applyScalars() {
  if (updating_) return;
  logic_->setScalarColoring(currentModel(), arrays_->currentData().toString().toStdString(),
                            colorMap_->currentText().toStdString(), rangeMin_->value(), rangeMax_->value());
}

void ModelsPanel::resetRangeToData() {
  std::string name = arrays_->currentData().toString().toStdString();
  double lo = 1, hi = 0; // lo > hi: the display uses the data range
  for (const ScalarArray& a : ModelsLogic::scalarArrays(currentModel()))
    if (a.name == name) lo = a.range[0], hi = a.range[1];
  logic_->setScalarColoring(currentModel(), name, colorMap_->currentText().toStdString(), lo, hi);
}

} // namespace hepatica
