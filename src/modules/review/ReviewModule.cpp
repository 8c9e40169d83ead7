#include "ReviewModule.h"

#include "ReviewLogic.h"
#include "ReviewPanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

ReviewModule::ReviewModule() = default;
ReviewModule::~ReviewModule() = default;

QIcon ReviewModule::icon() const {
  return moduleIcon(QStringLiteral(":/hepatica/icons/review.svg"), 'R', QColor(60, 150, 70));
}

QString ReviewModule::helpText() const {
  return tr("<p>The <b>Review</b> module compares a segmentation with a reference (a segmentation or a label "
            "map; pick the label of a multi-label map).</p>"
            "<ul><li>Slice views: the reference contour in <span style='color:#26d940'>green</span>, the "
            "segmentation's in <span style='color:#ff8c00'>orange</span> (the paper's Figure 4).</li>"
            "<li>The SLIVER07 metrics: volumetric overlap error VOE, relative volume difference RVD, average, "
            "RMS and maximum symmetric surface distance ASD, RMSD, MSD, each with its score (75 = the human "
            "rater's error) and the total score.</li>"
            "<li>3D view: the segmentation's surface coloured by its signed distance to the reference surface "
            "(red: outside the reference, too much; blue: inside it, too little).</li></ul>"
            "<p><i>Jump to largest error</i> moves the slice views to the point of largest distance. "
            "<i>Clear</i> removes the review display and shows the inputs again.</p>");
}

void ReviewModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<ReviewLogic>(context->scene());
}

QWidget* ReviewModule::createPanel(QWidget* parent) {
  auto* panel = new ReviewPanel(logic_.get(), context_, parent);
  panel_ = panel;
  return panel;
}

} // namespace hepatica
