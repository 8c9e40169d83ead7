#pragma once
// Scenes for the Resection module tests: the synthetic liver of
// tests/core/resection (ellipsoid 100 x 70 x 60 mm with an IVC, three
// hepatic veins and a portal tree) as segmentation nodes, and a sphere model.
#include <string>

#include <vtkImageData.h>
#include <vtkSphereSource.h>
#include <vtkTriangleFilter.h>

#include "../../core/resection/SyntheticLiver.h"
#include "SegmentationTestNodes.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"

namespace hepatica::test {

/// One segment named after the node.
inline SegmentationNode* addMaskNode(Scene* scene, const std::string& name, const Mask& mask, const ImageGeometry& g,
                                     const Color& colour) {
  return addLabelSegmentation(scene, name, PlacedMask{mask, g}, {name}, {colour});
}

struct LiverScene {
  SyntheticLiver liver;
  SegmentationNode *liverNode, *portalNode, *hepaticNode;
};

inline LiverScene addSyntheticLiver(Scene* scene, double spacing = 2.0) {
  LiverScene s{makeSyntheticLiver(spacing), nullptr, nullptr, nullptr};
  const ImageGeometry& g = s.liver.liver.geometry;
  s.liverNode = addMaskNode(scene, "Liver", s.liver.liver.mask, g, {0.8, 0.5, 0.4});
  s.portalNode = addMaskNode(scene, "Portal veins", s.liver.portal, g, {0.8, 0.2, 0.8});
  s.hepaticNode = addMaskNode(scene, "Hepatic veins", s.liver.hepatic, g, {0.2, 0.3, 0.9});
  return s;
}

/// Volume (ml) of the cap x >= h of the synthetic ellipsoid (semi-axes 100, 70, 60 mm).
inline double ellipsoidCapML(double h) {
  const double a = 100, b = 70, c = 60;
  return M_PI * b * c * (a - h) * (a - h) * (2 * a + h) / (3 * a * a) / 1000.0;
}

inline ModelNode* addSphereModel(Scene* scene, const std::string& name, double radius, int resolution = 80) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(resolution);
  sphere->SetPhiResolution(resolution);
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(sphere->GetOutputPort());
  tri->Update();
  auto* m = scene->addNew<ModelNode>(name);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->DeepCopy(tri->GetOutput());
  m->setPolyData(poly);
  m->ensureDisplayNode();
  return m;
}

} // namespace hepatica::test
