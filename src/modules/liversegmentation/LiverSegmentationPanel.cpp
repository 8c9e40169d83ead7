#include "LiverSegmentationPanel.h"

#include <cmath>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QToolBox>
#include <QVBoxLayout>

#include "SeedsLogic.h"
#include "common/NodeComboBox.h"
#include "common/SceneObserver.h"
#include "scene/MarkupsNode.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"
#include "shell/ModuleContext.h"
#include "shell/TaskRunner.h"

namespace hepatica {

namespace {
const QString kTaskTitle = QObject::tr("Liver segmentation");
constexpr const char* kKeepMaps = "keepIntermediateMaps"; // shown in the run box

// Fewest decimals (at least 3) that show `v` exactly, so the form never rounds a parameter.
int decimalsFor(double v) {
  for (int d = 3; d < 10; ++d) {
    const double scale = std::pow(10.0, d);
    if (std::abs(std::round(v * scale) / scale - v) <= 1e-12 * std::max(1.0, std::abs(v))) return d;
  }
  return 10;
}

QString jsonText(const nlohmann::json& v) {
  return v.is_string() ? QString::fromStdString(v.get<std::string>()) : QString::fromStdString(v.dump());
}

const std::vector<std::pair<QString, std::string>>& overlayChoices() {
  static const std::vector<std::pair<QString, std::string>> c{
      {QObject::tr("None"), ""},
      {QObject::tr("Seed probability"), LiverSegmentationLogic::kProbability},
      {QObject::tr("MRL (liver membership)"), LiverSegmentationLogic::kMRL},
      {QObject::tr("Anisotropy g"), LiverSegmentationLogic::kAnisotropy},
      {QObject::tr("Graph-cut result"), LiverSegmentationLogic::kGraphCut}};
  return c;
}
} // namespace

LiverSegmentationPanel::LiverSegmentationPanel(LiverSegmentationLogic* logic, ModuleContext* context, QWidget* parent)
    : QWidget(parent), logic_(logic), context_(context) {
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildInputBox());
  layout->addWidget(buildParameterBox(), 1);
  layout->addWidget(buildRunBox());
  applyPreset(QStringLiteral("best"));
  observer_ = std::make_unique<SceneObserver>(logic_->scene(), [this](unsigned long e, Node* n) { onSceneEvent(e, n); });
  if (TaskRunner* tasks = context_->tasks()) {
    connect(tasks, &TaskRunner::progressChanged, this, [this](double f, const QString& message) {
      if (!running_) return;
      progress_->setValue(int(f * 1000));
      if (!message.isEmpty()) stage_->setText(message);
    });
    connect(tasks, &TaskRunner::finished, this,
            [this](bool ok, const QString&, const QString& message) { if (running_) onFinished(ok, message); });
  }
}

LiverSegmentationPanel::~LiverSegmentationPanel() = default;

QWidget* LiverSegmentationPanel::buildInputBox() {
  auto* box = new QGroupBox(tr("Inputs"), this);
  volume_ = new NodeComboBox<VolumeNode>(logic_->scene(), box);
  volume_->setObjectName(QStringLiteral("ctCombo"));
  volume_->setFilter([](const VolumeNode* v) { return !v->hasAttribute(LiverSegmentationLogic::kResultAttribute); });
  seeds_ = new NodeComboBox<MarkupsNode>(logic_->scene(), box);
  seeds_->setObjectName(QStringLiteral("seedsCombo"));
  seeds_->setFilter([](const MarkupsNode* m) { return m->type() == MarkupsNode::Type::PointList; });
  auto* toSeeds = new QPushButton(tr("Edit…"), box);
  toSeeds->setToolTip(tr("Place, move and delete seeds in the Seeds module"));
  auto* seedRow = new QHBoxLayout;
  seedRow->addWidget(seeds_, 1);
  seedRow->addWidget(toSeeds);
  auto* form = new QFormLayout(box);
  form->addRow(tr("CT:"), volume_);
  form->addRow(tr("Seeds:"), seedRow);
  connect(toSeeds, &QPushButton::clicked, this, [this] { context_->selectModule(QStringLiteral("Seeds")); });
  return box;
}

QWidget* LiverSegmentationPanel::buildParameterBox() {
  auto* box = new QGroupBox(tr("Parameters"), this);
  preset_ = new QComboBox(box);
  preset_->setObjectName(QStringLiteral("presetCombo"));
  for (const std::string& p : LiverSegmentationLogic::presetNames()) preset_->addItem(QString::fromStdString(p));
  preset_->setToolTip(tr("best: the most accurate pipeline measured (default); paper: every stage as published"));
  auto* load = new QPushButton(tr("Load…"), box);
  auto* save = new QPushButton(tr("Save…"), box);
  load->setToolTip(tr("Parameter JSON as for hepatica-cli segment --params; its keys override the form"));
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Preset:"), box));
  top->addWidget(preset_, 1);
  top->addWidget(load);
  top->addWidget(save);

  stages_ = new QToolBox(box);
  stages_->setObjectName(QStringLiteral("stageBox"));
  const LiverSegmentationParameters paper = LiverSegmentationParameters::paper();
  const LiverSegmentationParameters best = LiverSegmentationParameters::best();
  fields_ = LiverSegmentationLogic::parameterFields(best);
  const nlohmann::json paperJson = paper, bestJson = best;
  std::map<std::string, QFormLayout*> forms;
  for (const ParameterField& f : fields_) {
    if (f.path() == kKeepMaps) continue;
    QFormLayout*& form = forms[f.group];
    if (!form) {
      auto* page = new QWidget(stages_);
      form = new QFormLayout(page);
      stages_->addItem(page, QString::fromStdString(LiverSegmentationLogic::groupTitle(f.group)));
    }
    QWidget* editor = fieldWidget(f, stages_);
    const auto at = [&](const nlohmann::json& j) {
      return f.section.empty() ? j.at(f.key) : j.at(f.section).at(f.key);
    };
    editor->setToolTip(tr("%1\npaper: %2   best: %3")
                           .arg(QString::fromStdString(f.path()), jsonText(at(paperJson)), jsonText(at(bestJson))));
    auto* label = new QLabel(QString::fromStdString(f.key), stages_);
    form->addRow(label, editor);
    editors_[f.path()] = editor;
    labels_[f.path()] = label;
  }
  auto* layout = new QVBoxLayout(box);
  layout->addLayout(top);
  layout->addWidget(stages_, 1);

  connect(preset_, &QComboBox::currentTextChanged, this, &LiverSegmentationPanel::applyPreset);
  connect(load, &QPushButton::clicked, this, &LiverSegmentationPanel::loadParameters);
  connect(save, &QPushButton::clicked, this, &LiverSegmentationPanel::saveParameters);
  return box;
}

QWidget* LiverSegmentationPanel::fieldWidget(const ParameterField& f, QWidget* parent) {
  QWidget* w = nullptr;
  switch (f.kind) {
    case ParameterField::Kind::Bool: {
      auto* c = new QCheckBox(parent);
      connect(c, &QCheckBox::toggled, this, &LiverSegmentationPanel::markChanged);
      w = c;
      break;
    }
    case ParameterField::Kind::Int: {
      auto* s = new QSpinBox(parent);
      s->setRange(-1000000000, 1000000000);
      connect(s, &QSpinBox::valueChanged, this, &LiverSegmentationPanel::markChanged);
      w = s;
      break;
    }
    case ParameterField::Kind::Double: {
      auto* s = new QDoubleSpinBox(parent);
      s->setRange(-1e9, 1e9);
      connect(s, &QDoubleSpinBox::valueChanged, this, &LiverSegmentationPanel::markChanged);
      w = s;
      break;
    }
    case ParameterField::Kind::Choice: {
      auto* c = new QComboBox(parent);
      for (const std::string& choice : f.choices) c->addItem(QString::fromStdString(choice));
      connect(c, &QComboBox::currentTextChanged, this, &LiverSegmentationPanel::markChanged);
      w = c;
      break;
    }
    case ParameterField::Kind::Text: {
      auto* e = new QLineEdit(parent);
      connect(e, &QLineEdit::textChanged, this, &LiverSegmentationPanel::markChanged);
      w = e;
      break;
    }
  }
  w->setObjectName(QStringLiteral("param:") + QString::fromStdString(f.path()));
  return w;
}

void LiverSegmentationPanel::setFieldValue(QWidget* w, const ParameterField& f) {
  if (auto* c = qobject_cast<QCheckBox*>(w)) c->setChecked(f.value.get<bool>());
  else if (auto* s = qobject_cast<QSpinBox*>(w)) s->setValue(f.value.get<int>());
  else if (auto* d = qobject_cast<QDoubleSpinBox*>(w)) {
    const double v = f.value.get<double>();
    d->setDecimals(decimalsFor(v));
    d->setSingleStep(std::abs(v) > 0 && std::abs(v) < 1 ? 0.05 : 1.0);
    d->setValue(v);
  } else if (auto* c = qobject_cast<QComboBox*>(w)) c->setCurrentText(jsonText(f.value));
  else if (auto* e = qobject_cast<QLineEdit*>(w)) e->setText(jsonText(f.value));
}

nlohmann::json LiverSegmentationPanel::fieldValue(const ParameterField& f) const {
  if (f.path() == kKeepMaps) return keepMaps_->isChecked();
  QWidget* w = editors_.at(f.path());
  if (auto* c = qobject_cast<QCheckBox*>(w)) return c->isChecked();
  if (auto* s = qobject_cast<QSpinBox*>(w)) return s->value();
  if (auto* d = qobject_cast<QDoubleSpinBox*>(w)) return d->value();
  if (auto* c = qobject_cast<QComboBox*>(w)) return c->currentText().toStdString();
  return qobject_cast<QLineEdit*>(w)->text().toStdString();
}

LiverSegmentationParameters LiverSegmentationPanel::parameters() const {
  std::vector<ParameterField> now = fields_;
  for (ParameterField& f : now) f.value = fieldValue(f);
  return LiverSegmentationLogic::parametersFromFields(now);
}

void LiverSegmentationPanel::setParameters(const LiverSegmentationParameters& params) {
  updating_ = true;
  for (const ParameterField& f : LiverSegmentationLogic::parameterFields(params)) {
    if (f.path() == kKeepMaps) keepMaps_->setChecked(f.value.get<bool>());
    else if (auto it = editors_.find(f.path()); it != editors_.end()) setFieldValue(it->second, f);
  }
  updating_ = false;
  markChanged();
}

void LiverSegmentationPanel::applyPreset(const QString& name) {
  const bool keep = keepMaps_->isChecked(); // a display choice, not part of a preset
  LiverSegmentationParameters p = LiverSegmentationLogic::preset(name.toStdString());
  p.keepIntermediateMaps = keep;
  if (preset_->currentText() != name) preset_->setCurrentText(name);
  setParameters(p);
}

// Bold labels mark the parameters that differ from the selected preset.
void LiverSegmentationPanel::markChanged() {
  if (updating_) return;
  const nlohmann::json preset = LiverSegmentationLogic::preset(preset_->currentText().toStdString());
  for (const ParameterField& f : fields_) {
    auto label = labels_.find(f.path());
    if (label == labels_.end()) continue;
    const nlohmann::json& def = f.section.empty() ? preset.at(f.key) : preset.at(f.section).at(f.key);
    const nlohmann::json now = fieldValue(f);
    const bool same = def.is_number() && now.is_number() ? std::abs(def.get<double>() - now.get<double>()) < 1e-12
                                                          : def == now;
    QFont font = label->second->font();
    font.setBold(!same);
    label->second->setFont(font);
  }
}

QWidget* LiverSegmentationPanel::buildRunBox() {
  auto* box = new QGroupBox(tr("Run"), this);
  keepMaps_ = new QCheckBox(tr("Keep the intermediate maps as overlays"), box);
  keepMaps_->setObjectName(QStringLiteral("keepMapsCheck"));
  keepMaps_->setToolTip(tr("keepIntermediateMaps: seed probability, MRL, anisotropy g and the graph cut, "
                           "on the volume of interest"));
  overlay_ = new QComboBox(box);
  overlay_->setObjectName(QStringLiteral("overlayCombo"));
  for (const auto& [label, kind] : overlayChoices()) overlay_->addItem(label, QString::fromStdString(kind));
  overlay_->setCurrentIndex(2); // the MRL map: what the graph cut thresholds
  run_ = new QPushButton(tr("Run"), box);
  run_->setObjectName(QStringLiteral("runButton"));
  cancel_ = new QPushButton(tr("Cancel"), box);
  cancel_->setObjectName(QStringLiteral("cancelButton"));
  cancel_->setEnabled(false);
  progress_ = new QProgressBar(box);
  progress_->setRange(0, 1000);
  progress_->setTextVisible(false);
  stage_ = new QLabel(box);
  stage_->setObjectName(QStringLiteral("stageLabel"));
  summary_ = new QLabel(box);
  summary_->setObjectName(QStringLiteral("resultSummary"));
  summary_->setWordWrap(true);
  timings_ = new QTableWidget(0, 2, box);
  timings_->setObjectName(QStringLiteral("timingTable"));
  timings_->setHorizontalHeaderLabels({tr("Stage"), tr("Seconds")});
  timings_->verticalHeader()->setVisible(false);
  timings_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  timings_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  timings_->setMaximumHeight(230);

  auto* overlayRow = new QHBoxLayout;
  overlayRow->addWidget(new QLabel(tr("Overlay:"), box));
  overlayRow->addWidget(overlay_, 1);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(run_, 1);
  buttons->addWidget(cancel_);
  auto* layout = new QVBoxLayout(box);
  layout->addWidget(keepMaps_);
  layout->addLayout(overlayRow);
  layout->addLayout(buttons);
  layout->addWidget(progress_);
  layout->addWidget(stage_);
  layout->addWidget(summary_);
  layout->addWidget(timings_);

  connect(run_, &QPushButton::clicked, this, &LiverSegmentationPanel::startRun);
  connect(cancel_, &QPushButton::clicked, this, &LiverSegmentationPanel::cancelRun);
  connect(overlay_, &QComboBox::currentIndexChanged, this, [this] {
    if (VolumeNode* ct = currentVolume()) logic_->showMap(ct->id(), overlayKind());
  });
  return box;
}

std::string LiverSegmentationPanel::overlayKind() const { return overlay_->currentData().toString().toStdString(); }

VolumeNode* LiverSegmentationPanel::currentVolume() const { return volume_->currentNode(); }
MarkupsNode* LiverSegmentationPanel::currentSeeds() const { return seeds_->currentNode(); }

bool LiverSegmentationPanel::startRun() {
  TaskRunner* tasks = context_->tasks();
  if (running_ || !tasks || tasks->busy()) {
    context_->showStatus(tr("Another task is running."));
    return false;
  }
  runStart_ = std::chrono::steady_clock::now();
  std::shared_ptr<SegmentationInputs> in;
  try {
    in = std::make_shared<SegmentationInputs>(logic_->prepare(currentVolume(), currentSeeds(), parameters()));
  } catch (const std::exception& e) {
    context_->showError(kTaskTitle, QString::fromStdString(e.what()));
    return false;
  }
  QPointer<LiverSegmentationPanel> self(this);
  LiverSegmentationLogic* logic = logic_;
  const std::string overlay = overlayKind();
  running_ = tasks->run(kTaskTitle, [in, self, logic, overlay](Progress& progress) {
    auto r = std::make_shared<LiverSegmentationResult>(LiverSegmentationLogic::compute(*in, progress));
    return TaskRunner::Apply([in, r, self, logic, overlay] {
      const auto t0 = std::chrono::steady_clock::now();
      logic->apply(*in, *r, overlay);
      if (!self) return;
      const auto t1 = std::chrono::steady_clock::now();
      self->showResult(*r, std::chrono::duration<double>(t1 - self->runStart_).count(),
                       std::chrono::duration<double>(t1 - t0).count());
    });
  });
  if (!running_) return false;
  run_->setEnabled(false);
  cancel_->setEnabled(true);
  progress_->setValue(0);
  stage_->setText(tr("starting"));
  return true;
}

void LiverSegmentationPanel::cancelRun() {
  if (running_ && context_->tasks()) context_->tasks()->cancel();
}

void LiverSegmentationPanel::onFinished(bool ok, const QString& message) {
  running_ = false;
  run_->setEnabled(true);
  cancel_->setEnabled(false);
  if (!ok) {
    progress_->setValue(0);
    stage_->setText(message == tr("cancelled") ? tr("Cancelled: the scene is unchanged.")
                                               : tr("Failed: %1").arg(message));
  }
}

void LiverSegmentationPanel::showResult(const LiverSegmentationResult& r, double wallSeconds, double applySeconds) {
  progress_->setValue(1000);
  stage_->setText(tr("done"));
  timings_->setRowCount(int(r.timings.size()) + 1);
  int row = 0;
  for (const StageTiming& t : r.timings) {
    timings_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(t.stage)));
    timings_->setItem(row++, 1, new QTableWidgetItem(QString::number(t.seconds, 'f', 3)));
  }
  timings_->setItem(row, 0, new QTableWidgetItem(tr("total (pipeline)")));
  timings_->setItem(row, 1, new QTableWidgetItem(QString::number(r.totalSeconds(), 'f', 3)));
  const double ml = double(countNonZero(r.mask)) * r.mask.spacing[0] * r.mask.spacing[1] * r.mask.spacing[2] / 1000.0;
  summary_->setText(tr("Liver %1 mL; Run → result %2 s (adding the nodes %3 s); noise δ %4 HU; "
                       "volume of interest %5 × %6 × %7 voxels.")
                        .arg(ml, 0, 'f', 1)
                        .arg(wallSeconds, 0, 'f', 2)
                        .arg(applySeconds, 0, 'f', 2)
                        .arg(r.noiseSigma, 0, 'f', 1)
                        .arg(r.voi.size(0))
                        .arg(r.voi.size(1))
                        .arg(r.voi.size(2)));
  context_->showStatus(tr("Liver segmentation: %1 mL in %2 s").arg(ml, 0, 'f', 1).arg(wallSeconds, 0, 'f', 2), 8000);
}

void LiverSegmentationPanel::onSceneEvent(unsigned long event, Node* node) {
  // A new seed list is what the user segments from next (checked once the
  // Seeds module has marked it and the combo box has listed it).
  auto* m = MarkupsNode::SafeDownCast(node);
  if (event != Scene::NodeAddedEvent || !m || m->type() != MarkupsNode::Type::PointList) return;
  const std::string id = m->id();
  QMetaObject::invokeMethod(this, [this, id] {
    auto* added = MarkupsNode::SafeDownCast(logic_->scene()->nodeByID(id));
    if (SeedsLogic::isSeedList(added)) seeds_->setCurrentNode(added);
  }, Qt::QueuedConnection);
}

void LiverSegmentationPanel::loadParameters() {
  QString path = QFileDialog::getOpenFileName(this, tr("Load segmentation parameters"), QString(),
                                              tr("Parameters (*.json)"));
  if (path.isEmpty()) return;
  try {
    setParameters(LiverSegmentationLogic::readParameterFile(path.toStdString(), parameters()));
    context_->showStatus(tr("Loaded %1").arg(QFileInfo(path).fileName()));
  } catch (const std::exception& e) {
    context_->showError(tr("Load parameters"), QString::fromStdString(e.what()));
  }
}

void LiverSegmentationPanel::saveParameters() {
  QString path = QFileDialog::getSaveFileName(this, tr("Save segmentation parameters"),
                                              QStringLiteral("segment-params.json"), tr("Parameters (*.json)"));
  if (path.isEmpty()) return;
  try {
    LiverSegmentationLogic::writeParameterFile(parameters(), path.toStdString());
    context_->showStatus(tr("Saved %1").arg(QFileInfo(path).fileName()));
  } catch (const std::exception& e) {
    context_->showError(tr("Save parameters"), QString::fromStdString(e.what()));
  }
}

} // namespace hepatica
