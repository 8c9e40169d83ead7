#include "MarkupsModule.h"

#include "MarkupsLogic.h"
#include "MarkupsPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

MarkupsModule::MarkupsModule() = default;
MarkupsModule::~MarkupsModule() = default;

QIcon MarkupsModule::icon() const {
  return moduleIcon(QStringLiteral(":/hepatica/icons/markups.svg"), 'K', QColor(190, 150, 0));
}

QString MarkupsModule::helpText() const {
  return tr("<p>The <b>Markups</b> module creates point lists, open and closed curves and planes "
            "made of named control points (LPS mm; tick <i>Show RAS</i> for Slicer's convention).</p>"
            "<p>Press <i>Place</i> and click in a view to add points to the selected markups. Edit "
            "labels and coordinates in the table, lock points or the whole node against changes, "
            "click a row to move the slice views to it and save as .mrk.json. Every edit can be undone.</p>");
}

void MarkupsModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<MarkupsLogic>(context->scene());
}

QWidget* MarkupsModule::createPanel(QWidget* parent) {
  auto* panel = new MarkupsPanel(logic_.get(), context_, parent);
  panel_ = panel;
  return panel;
}

void MarkupsModule::exit() {
  if (panel_) panel_->setPlacing(false);
}

} // namespace hepatica
