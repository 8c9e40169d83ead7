#pragma once
// Putting the generated demo case into a scene the way a user would see it.
#include <vtkSmartPointer.h>

namespace hepatica {

class MarkupsNode;
class Scene;
struct Phantom;

/// The phantom's two liver seeds as a point list named "Seeds".
vtkSmartPointer<MarkupsNode> phantomSeedsNode(const Phantom& phantom);

/// Adds the CT (abdomen window), the ground-truth liver segmentation
/// (referencing the CT) and the seeds, each with its display node.
void addPhantomToScene(Scene& scene, const Phantom& phantom);

} // namespace hepatica
