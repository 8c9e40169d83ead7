#pragma once
// The phantom's venous trees as labels on its CT grid, for planning on the
// built-in demo case (`hepatica-cli resection` needs the portal and hepatic
// trees apart; the organ map labels both "liver vessel" inside the liver).
#include <vtkSmartPointer.h>

#include "phantom/AbdominalPhantom.h"

namespace hepatica {

/// One segment ("Portal veins" or "Hepatic veins", label 1) holding every
/// voxel whose centre lies inside a tube of that tree, the extrahepatic
/// roots included. Throws std::invalid_argument when the phantom has no
/// such tree.
vtkSmartPointer<SegmentationNode> phantomVesselLabel(const Phantom& p, phantom::VesselKind kind);

} // namespace hepatica
