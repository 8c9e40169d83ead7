#include "io/DataLoader.h"

#include <filesystem>

#include "io/IOCommon.h"
#include "io/MarkupsIO.h"
#include "io/ModelIO.h"
#include "io/SegmentationIO.h"
#include "io/VolumeIO.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/VolumeNode.h"

namespace hepatica::io {

namespace {
std::string baseName(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (const char* ext : {".seg.nrrd", ".mrk.json", ".nii.gz", ".nii", ".nrrd", ".nhdr", ".mha", ".mhd", ".vtk",
                          ".vtp", ".stl", ".obj", ".ply", ".csv", ".json"}) {
    if (detail::endsWith(detail::lower(name), ext)) return name.substr(0, name.size() - std::string(ext).size());
  }
  return name.empty() ? std::string("data") : name;
}

bool looksLikeLabelmapName(const std::string& name) {
  const std::string n = detail::lower(name);
  for (const char* word : {"seg", "label", "mask"})
    if (n.find(word) != std::string::npos) return true;
  return false;
}

// A volume whose values are all small non-negative integers is most likely a labelmap.
bool looksLikeCT(const VolumeNode& v) {
  double range[2];
  v.imageData()->GetScalarRange(range);
  return range[0] < -200;
}

VolumeNode* volumeOnGrid(Scene& scene, const SegmentationNode& seg) {
  int sd[3];
  seg.dimensions(sd);
  for (VolumeNode* v : scene.nodesOfType<VolumeNode>()) {
    int vd[3];
    v->imageData()->GetDimensions(vd);
    if (vd[0] == sd[0] && vd[1] == sd[1] && vd[2] == sd[2] && v->geometry().approxEquals(seg.geometry(), 1e-3))
      return v;
  }
  return nullptr;
}
} // namespace

std::vector<vtkSmartPointer<Node>> loadDataFile(const std::string& path, Progress& progress) {
  progress.report(0.0, "reading " + path);
  std::vector<vtkSmartPointer<Node>> nodes;
  const std::string name = baseName(path);
  switch (detectFileKind(path)) {
  case FileKind::Volume:
    // Plain labelmaps look like any volume; their names usually say what they are.
    if (looksLikeLabelmapName(name)) nodes.push_back(readSegmentation(path));
    else nodes.push_back(readVolume(path));
    break;
  case FileKind::DicomDirectory: nodes.push_back(readVolume(path)); break;
  case FileKind::Segmentation: nodes.push_back(readSegmentation(path)); break;
  case FileKind::Model: nodes.push_back(readModel(path)); break;
  case FileKind::Markups:
    for (auto& m : readMarkups(path)) nodes.push_back(m);
    break;
  case FileKind::SceneBundle: throw IOError(path, "is a scene: open it with File > Open scene");
  case FileKind::Unknown:
    throw IOError(path, "unsupported file type (volumes .nii .nii.gz .nrrd .nhdr .mha .mhd or a DICOM folder, "
                        "segmentations .seg.nrrd, meshes .vtk .vtp .stl .obj .ply, markups .mrk.json .csv)");
  }
  for (auto& n : nodes)
    if (n->name().empty() || n->name() == n->kind()) n->setName(name);
  progress.report(1.0);
  return nodes;
}

void addLoadedNodes(Scene& scene, const std::vector<vtkSmartPointer<Node>>& nodes) {
  scene.startBatch();
  for (const auto& node : nodes) {
    node->setName(scene.uniqueName(node->name()));
    scene.addNode(node);
    if (auto* v = VolumeNode::SafeDownCast(node)) {
      auto* d = VolumeDisplayNode::SafeDownCast(v->ensureDisplayNode());
      if (!looksLikeCT(*v)) {
        double range[2];
        v->imageData()->GetScalarRange(range);
        d->setWindowLevel(std::max(range[1] - range[0], 1.0), 0.5 * (range[0] + range[1]));
      }
    } else if (auto* s = SegmentationNode::SafeDownCast(node)) {
      s->ensureDisplayNode();
      if (VolumeNode* v = volumeOnGrid(scene, *s)) s->setReference(role::SegmentationOf, v->id());
    } else if (auto* m = MarkupsNode::SafeDownCast(node)) {
      if (auto* d = MarkupsDisplayNode::SafeDownCast(m->ensureDisplayNode())) applyStoredDisplay(*m, *d);
    } else if (auto* d = DisplayableNode::SafeDownCast(node)) {
      d->ensureDisplayNode();
    }
  }
  scene.endBatch();
}

} // namespace hepatica::io
