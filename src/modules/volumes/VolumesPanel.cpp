#include "VolumesPanel.h"

#include <algorithm>
#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPointer>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>

#include "VolumesLogic.h"
#include "common/NodeComboBox.h"
#include "common/SceneObserver.h"
#include "scene/DisplayNode.h"
#include "scene/VolumeNode.h"
#include "shell/ModuleContext.h"
#include "shell/TaskRunner.h"

namespace hepatica {

namespace {

QString vec(const Vec3& v, int decimals = 3) {
  return QStringLiteral("%1, %2, %3").arg(v[0], 0, 'f', decimals).arg(v[1], 0, 'f', decimals).arg(v[2], 0, 'f', decimals);
}

QString matrixHtml(const Mat3& m) {
  QString rows;
  for (const auto& r : m)
    rows += QStringLiteral("%1&nbsp;&nbsp;%2&nbsp;&nbsp;%3<br>")
                .arg(r[0], 7, 'f', 4).arg(r[1], 7, 'f', 4).arg(r[2], 7, 'f', 4);
  return QStringLiteral("<tt>%1</tt>").arg(rows);
}

QDoubleSpinBox* spinBox(double lo, double hi, int decimals, QWidget* parent) {
  auto* s = new QDoubleSpinBox(parent);
  s->setRange(lo, hi);
  s->setDecimals(decimals);
  s->setKeyboardTracking(false); // one edit per Enter/arrow, not per keystroke
  return s;
}

} // namespace

VolumesPanel::VolumesPanel(VolumesLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  volumeCombo_ = new NodeComboBox<VolumeNode>(logic->scene(), this);
  volumeCombo_->setObjectName(QStringLiteral("volumeCombo"));
  auto* top = new QFormLayout;
  top->addRow(tr("Volume:"), volumeCombo_);

  auto* layout = new QVBoxLayout(this);
  layout->addLayout(top);
  layout->addWidget(buildInfoBox());
  layout->addWidget(displayBox_ = buildDisplayBox());
  layout->addWidget(buildResampleBox());
  layout->addStretch();

  connect(volumeCombo_, &QComboBox::currentIndexChanged, this, &VolumesPanel::refresh);
  observer_ = std::make_unique<SceneObserver>(logic->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
  refresh();
}

VolumesPanel::~VolumesPanel() = default;

VolumeNode* VolumesPanel::currentVolume() const { return volumeCombo_->currentNode(); }
void VolumesPanel::setCurrentVolume(VolumeNode* volume) { volumeCombo_->setCurrentNode(volume); }

QWidget* VolumesPanel::buildInfoBox() {
  auto* box = new QGroupBox(tr("Information"), this);
  info_ = new QLabel(box);
  info_->setObjectName(QStringLiteral("volumeInfo"));
  info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  info_->setWordWrap(true);
  (new QVBoxLayout(box))->addWidget(info_);
  return box;
}

QWidget* VolumesPanel::buildDisplayBox() {
  auto* box = new QGroupBox(tr("Display"), this);
  auto* grid = new QGridLayout(box);
  windowSlider_ = new QSlider(Qt::Horizontal, box);
  levelSlider_ = new QSlider(Qt::Horizontal, box);
  windowSpin_ = spinBox(1, 1e6, 1, box);
  levelSpin_ = spinBox(-1e6, 1e6, 1, box);
  windowSpin_->setObjectName(QStringLiteral("windowSpin"));
  levelSpin_->setObjectName(QStringLiteral("levelSpin"));
  grid->addWidget(new QLabel(tr("Window:"), box), 0, 0);
  grid->addWidget(windowSlider_, 0, 1);
  grid->addWidget(windowSpin_, 0, 2);
  grid->addWidget(new QLabel(tr("Level:"), box), 1, 0);
  grid->addWidget(levelSlider_, 1, 1);
  grid->addWidget(levelSpin_, 1, 2);

  auto* presets = new QHBoxLayout;
  for (const auto& p : VolumesLogic::presets()) {
    auto* b = new QPushButton(QString::fromStdString(p.name), box);
    b->setToolTip(tr("W %1 / L %2").arg(p.window).arg(p.level));
    b->setObjectName(QStringLiteral("preset") + QString::fromStdString(p.name));
    std::string name = p.name;
    connect(b, &QPushButton::clicked, this, [this, name] { logic_->applyPreset(currentVolume(), name); });
    presets->addWidget(b);
  }
  grid->addLayout(presets, 2, 0, 1, 3);

  colorMap_ = new QComboBox(box);
  for (const auto& m : VolumesLogic::colorMaps()) colorMap_->addItem(QString::fromStdString(m));
  interpolate_ = new QCheckBox(tr("Interpolate"), box);
  grid->addWidget(new QLabel(tr("Colour map:"), box), 3, 0);
  grid->addWidget(colorMap_, 3, 1);
  grid->addWidget(interpolate_, 3, 2);

  // A slider drag is one undo step: the interaction brackets its edits.
  for (QSlider* s : {windowSlider_, levelSlider_}) {
    connect(s, &QSlider::sliderPressed, this, [this] { logic_->beginInteraction(currentVolume(), "Window/level"); });
    connect(s, &QSlider::sliderReleased, this, [this] { logic_->endInteraction(); });
  }
  connect(windowSlider_, &QSlider::valueChanged, this, [this](int w) { applyWindowLevel(w, levelSpin_->value()); });
  connect(levelSlider_, &QSlider::valueChanged, this, [this](int l) { applyWindowLevel(windowSpin_->value(), l); });
  connect(windowSpin_, &QDoubleSpinBox::valueChanged, this, [this](double w) { applyWindowLevel(w, levelSpin_->value()); });
  connect(levelSpin_, &QDoubleSpinBox::valueChanged, this, [this](double l) { applyWindowLevel(windowSpin_->value(), l); });
  connect(colorMap_, &QComboBox::currentTextChanged, this, [this](const QString& m) {
    if (!updating_) logic_->setColorMap(currentVolume(), m.toStdString());
  });
  connect(interpolate_, &QCheckBox::toggled, this, [this](bool on) {
    if (!updating_) logic_->setInterpolate(currentVolume(), on);
  });
  return box;
}

QWidget* VolumesPanel::buildResampleBox() {
  auto* box = new QGroupBox(tr("Resample"), this);
  auto* form = new QFormLayout(box);
  auto* row = new QHBoxLayout;
  for (auto*& s : spacing_) {
    s = spinBox(0.01, 100.0, 3, box);
    s->setSuffix(QStringLiteral(" mm"));
    s->setValue(1.0);
    row->addWidget(s);
  }
  form->addRow(tr("New spacing:"), row);
  interpolation_ = new QComboBox(box);
  interpolation_->addItem(tr("Linear"), static_cast<int>(Interpolation::Linear));
  interpolation_->addItem(tr("Nearest neighbour"), static_cast<int>(Interpolation::Nearest));
  interpolation_->addItem(tr("Cubic"), static_cast<int>(Interpolation::Cubic));
  form->addRow(tr("Interpolation:"), interpolation_);
  resampleButton_ = new QPushButton(tr("Resample"), box);
  resampleButton_->setToolTip(tr("Creates a new volume \"<name>_resampled\" covering the same region"));
  form->addRow(resampleButton_);
  connect(resampleButton_, &QPushButton::clicked, this, &VolumesPanel::startResample);
  return box;
}

void VolumesPanel::onSceneEvent(unsigned long event, Node* node) {
  if (event == Scene::EndBatchProcessEvent) return refresh();
  if (event != Scene::NodeModifiedEvent || !node || logic_->scene()->isBatchProcessing()) return;
  VolumeNode* v = currentVolume();
  if (!v) return;
  if (node == v) refresh();
  else if (node == v->displayNode()) refreshDisplay();
}

void VolumesPanel::refresh() {
  refreshInfo();
  refreshDisplay();
  VolumeNode* v = currentVolume();
  resampleButton_->setEnabled(v && v->imageData());
  if (v)
    for (int a = 0; a < 3; ++a) spacing_[a]->setValue(v->geometry().spacing[a]);
}

void VolumesPanel::refreshInfo() {
  VolumeInfo i = VolumesLogic::info(currentVolume());
  if (!i.valid) {
    info_->setText(tr("<i>No volume selected.</i>"));
    return;
  }
  info_->setText(tr("<table>"
                    "<tr><td>Dimensions:</td><td>%1 × %2 × %3</td></tr>"
                    "<tr><td>Spacing:</td><td>%4 mm</td></tr>"
                    "<tr><td>Origin:</td><td>%5 mm (LPS)</td></tr>"
                    "<tr><td>Direction:</td><td>%6</td></tr>"
                    "<tr><td>Scalar type:</td><td>%7 × %8</td></tr>"
                    "<tr><td>Value range:</td><td>%9 … %10</td></tr>"
                    "<tr><td>Size:</td><td>%11 MB</td></tr></table>")
                     .arg(i.dimensions[0]).arg(i.dimensions[1]).arg(i.dimensions[2])
                     .arg(vec(i.spacing, 4), vec(i.origin, 2), matrixHtml(i.direction),
                          QString::fromStdString(i.scalarType))
                     .arg(i.components).arg(i.range[0]).arg(i.range[1]).arg(i.sizeMB, 0, 'f', 1));
}

void VolumesPanel::refreshDisplay() {
  VolumeNode* v = currentVolume();
  displayBox_->setEnabled(v != nullptr);
  if (!v) return;
  updating_ = true;
  VolumeInfo i = VolumesLogic::info(v);
  double lo = i.valid ? i.range[0] : -1024, hi = i.valid ? i.range[1] : 3071;
  int span = std::max(1, static_cast<int>(std::ceil(hi - lo)));
  windowSlider_->setRange(1, std::max(2 * span, 4000));
  levelSlider_->setRange(static_cast<int>(std::floor(std::min(lo, -1024.0))), static_cast<int>(std::ceil(std::max(hi, 3071.0))));
  VolumeDisplayNode* d = v->volumeDisplay();
  double w = d ? d->window() : 400, l = d ? d->level() : 40;
  for (QObject* o : std::initializer_list<QObject*>{windowSlider_, levelSlider_, windowSpin_, levelSpin_, colorMap_, interpolate_})
    o->blockSignals(true);
  windowSlider_->setValue(static_cast<int>(std::lround(w)));
  levelSlider_->setValue(static_cast<int>(std::lround(l)));
  windowSpin_->setValue(w);
  levelSpin_->setValue(l);
  colorMap_->setCurrentText(QString::fromStdString(d ? d->colorMap() : "grey"));
  interpolate_->setChecked(d ? d->interpolate() : true);
  for (QObject* o : std::initializer_list<QObject*>{windowSlider_, levelSlider_, windowSpin_, levelSpin_, colorMap_, interpolate_})
    o->blockSignals(false);
  updating_ = false;
}

void VolumesPanel::applyWindowLevel(double window, double level) {
  if (!updating_) logic_->setWindowLevel(currentVolume(), window, level);
}

bool VolumesPanel::startResample() {
  VolumeNode* v = currentVolume();
  TaskRunner* tasks = context_->tasks();
  if (!v || !tasks) return false;
  ResampleRequest request;
  try {
    Vec3 spacing{spacing_[0]->value(), spacing_[1]->value(), spacing_[2]->value()};
    auto interp = static_cast<Interpolation>(interpolation_->currentData().toInt());
    request = VolumesLogic::prepareResample(v, spacing, interp);
  } catch (const std::exception& e) {
    context_->showError(tr("Resample"), QString::fromUtf8(e.what()));
    return false;
  }
  VolumesLogic* logic = logic_;
  QPointer<VolumesPanel> self(this);
  // The work only computes; the returned closure adds the node on the GUI
  // thread, so cancel or failure leave the scene unchanged.
  bool started = tasks->run(tr("Resample %1").arg(QString::fromStdString(v->name())),
                            [logic, request, self](Progress& progress) -> TaskRunner::Apply {
                              ResampledImage result = VolumesLogic::computeResample(request, progress);
                              return [logic, request, result, self] {
                                VolumeNode* added = logic->addResampled(request, result);
                                if (self) self->setCurrentVolume(added);
                              };
                            });
  if (!started) context_->showStatus(tr("Another operation is running."));
  return started;
}

} // namespace hepatica
