#include "phantom/PhantomScene.h"

#include "phantom/AbdominalPhantom.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace hepatica {

vtkSmartPointer<MarkupsNode> phantomSeedsNode(const Phantom& phantom) {
  auto seeds = vtkSmartPointer<MarkupsNode>::New();
  seeds->setName("Seeds");
  seeds->setLabelFormat("seed-%d");
  for (const Vec3& p : phantom.seeds) seeds->addPoint(p);
  return seeds;
}

void addPhantomToScene(Scene& scene, const Phantom& phantom) {
  scene.startBatch();
  phantom.ct->setName(scene.uniqueName("Demo CT"));
  scene.addNode(phantom.ct);
  VolumeDisplayNode::SafeDownCast(phantom.ct->ensureDisplayNode())->setWindowLevel(400, 40);

  phantom.liverLabel->setName(scene.uniqueName("Liver (ground truth)"));
  scene.addNode(phantom.liverLabel);
  phantom.liverLabel->ensureDisplayNode();
  phantom.liverLabel->setReference(role::SegmentationOf, phantom.ct->id());

  vtkSmartPointer<MarkupsNode> seeds = phantomSeedsNode(phantom);
  seeds->setName(scene.uniqueName("Seeds"));
  scene.addNode(seeds);
  seeds->ensureDisplayNode();
  seeds->setReference(role::ReferenceVolume, phantom.ct->id());
  scene.endBatch();
}

} // namespace hepatica
