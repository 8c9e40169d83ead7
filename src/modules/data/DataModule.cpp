#include "DataModule.h"

#include "DataLogic.h"
#include "DataPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

DataModule::DataModule() = default;
DataModule::~DataModule() = default;

QIcon DataModule::icon() const {
  return moduleIcon(QStringLiteral(":/hepatica/icons/data.svg"), 'D', QColor(70, 110, 170));
}

QString DataModule::helpText() const {
  return tr("<p>The <b>Data</b> module lists every volume, segmentation, model and markups node "
            "of the scene, grouped by kind.</p>"
            "<p>Double-click a name to rename it, click the eye to show or hide the node, press "
            "<i>Delete</i> to remove it (undo brings it back) and use <i>Save node…</i> to write "
            "it to a file. Drop files onto the tree to load them.</p>");
}

void DataModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<DataLogic>(context->scene());
}

QWidget* DataModule::createPanel(QWidget* parent) { return new DataPanel(logic_.get(), context_, parent); }

} // namespace hepatica
