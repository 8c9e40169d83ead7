#include "SurfaceModule.h"

#include "SurfaceLogic.h"
#include "SurfacePanel.h"
#include "common/ModuleIcon.h"
#include "shell/ModuleContext.h"

namespace hepatica {

SurfaceModule::SurfaceModule() = default;
SurfaceModule::~SurfaceModule() = default;

QIcon SurfaceModule::icon() const { return moduleIcon(QString(), 'P', QColor(90, 150, 90)); }

QString SurfaceModule::helpText() const {
  return tr("<p>The <b>Surface</b> module prepares a liver surface for spherical mapping: one closed, "
            "outward-oriented genus-0 triangle mesh, resampled to about 12,000 vertices (as the paper: MeshFix, "
            "then resampling). The same pipeline as <tt>hepatica-cli surface</tt>.</p>"
            "<p>Pick a model (e.g. a loaded .obj/.ply/.vtk) or a segmentation and its segment (the surface is "
            "made from the voxels first). <i>Check</i> lists the defects without changing anything. <i>Run</i> "
            "repairs (duplicate and degenerate faces, small pieces, self-intersections, holes, orientation), "
            "optionally smooths (volume kept) and remeshes isotropically, and adds the result as "
            "<i>&lt;input&gt; prepared</i>; the input is hidden, not changed. A surface with a handle (genus &gt; 0) "
            "is refused with the reason.</p>"
            "<p>Prepare the surfaces <b>before</b> placing landmarks (Landmarks module): landmarks belong to the mesh "
            "they were placed on.</p>");
}

void SurfaceModule::setup(ModuleContext* context) {
  context_ = context;
  logic_ = std::make_unique<SurfaceLogic>(context->scene());
}

QWidget* SurfaceModule::createPanel(QWidget* parent) { return new SurfacePanel(logic_.get(), context_, parent); }

} // namespace hepatica
