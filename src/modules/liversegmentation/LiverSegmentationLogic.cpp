#include "LiverSegmentationLogic.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <stdexcept>

#include <vtkImageData.h>

#include "SeedsLogic.h"
#include "scene/DisplayNode.h"
#include "scene/MarkupsNode.h"
#include "scene/ModelNode.h"
#include "scene/Scene.h"
#include "scene/SegmentationNode.h"
#include "scene/UndoStack.h"
#include "scene/VolumeNode.h"
#include "segmentation/SeedCheck.h"

namespace hepatica {

namespace {
using nlohmann::json;

// Display groups in pipeline order; a section the pipeline gains later is
// shown after these under its own name.
const std::vector<std::pair<std::string, std::string>>& groups() {
  static const std::vector<std::pair<std::string, std::string>> g{
      {"seedModel", "1. Seed probability model (§2.1)"},
      {"voi", "Volume of interest"},
      {"mrl", "2. Multi-slice relaxation labeling (§2.2–2.3)"},
      {"anisotropy", "3. Orientation and anisotropy (§2.4)"},
      {"graphCut", "4. Graph cut (§2.5)"},
      {"separation", "Touching-organ separation"},
      {"postProcessing", "5. Anatomical post-processing (§2.6)"},
      {"refinement", "Boundary refinement"},
      {"surface", "6. Surface"},
      {"seedCheck", "Seed check (input)"},
      {"general", "General"}};
  return g;
}

// Top-level keys that belong to a stage.
std::string groupOfTopLevel(const std::string& key) {
  if (key == "compensateWindow") return "seedModel";
  if (key == "computeSurface") return "surface";
  return "general";
}

const std::map<std::string, std::vector<std::string>>& choiceValues() {
  static const std::map<std::string, std::vector<std::string>> c{{"graphCut.mode", {"slice2d", "volume3d"}}};
  return c;
}

ParameterField field(const std::string& section, const std::string& key, const json& value) {
  ParameterField f;
  f.section = section;
  f.key = key;
  f.group = section.empty() ? groupOfTopLevel(key) : section;
  f.value = value;
  if (value.is_boolean()) f.kind = ParameterField::Kind::Bool;
  else if (value.is_number_integer()) f.kind = ParameterField::Kind::Int;
  else if (value.is_number()) f.kind = ParameterField::Kind::Double;
  else if (auto c = choiceValues().find(f.path()); c != choiceValues().end()) {
    f.kind = ParameterField::Kind::Choice;
    f.choices = c->second;
  } else {
    f.kind = ParameterField::Kind::Text;
  }
  return f;
}

int groupRank(const std::string& group) {
  const auto& g = groups();
  for (size_t i = 0; i < g.size(); ++i)
    if (g[i].first == group) return int(i);
  return int(g.size()) - 1; // unknown sections just before "General"
}

// Replaces the content of `target` by one segment holding `mask` on a grid placed by `g`.
void setMaskContent(SegmentationNode& target, const Mask& mask, const ImageGeometry& g, const std::string& name,
                    const Color& color) {
  auto fresh = vtkSmartPointer<SegmentationNode>::New();
  const int dims[3] = {mask.nx, mask.ny, mask.nz};
  fresh->setGrid(dims, g);
  fresh->setSegmentMask(fresh->addSegment(name, color), imageFromMask(mask));
  target.setContent({fresh->layer(0)}, fresh->segments(), g);
}

ImageGeometry voiGeometry(const VolumeNode& ct, const Box& voi) {
  ImageGeometry g = ct.geometry();
  g.origin = g.indexToPhysical({double(voi.lo[0]), double(voi.lo[1]), double(voi.lo[2])});
  return g;
}

void setDisplayVisible(Node* node, bool visible) {
  if (auto* d = node ? DisplayableNode::SafeDownCast(node) : nullptr)
    if (DisplayNode* dn = d->displayNode()) dn->setVisible(visible);
}
} // namespace

const std::vector<std::string>& LiverSegmentationLogic::mapKinds() {
  static const std::vector<std::string> k{kProbability, kMRL, kAnisotropy, kGraphCut};
  return k;
}

// --------------------------------------------------------------- parameters

LiverSegmentationParameters LiverSegmentationLogic::preset(const std::string& name) {
  if (name == "best") return LiverSegmentationParameters::best();
  if (name == "paper") return LiverSegmentationParameters::paper();
  throw std::invalid_argument("unknown preset '" + name + "' (best or paper)");
}

LiverSegmentationParameters LiverSegmentationLogic::withPatch(const LiverSegmentationParameters& base,
                                                              const json& patch) {
  return withParameterPatch(base, patch);
}

LiverSegmentationParameters LiverSegmentationLogic::readParameterFile(const std::string& path,
                                                                      const LiverSegmentationParameters& base) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the parameter file");
  json patch;
  try {
    patch = json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
  try {
    return withPatch(base, patch);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

void LiverSegmentationLogic::writeParameterFile(const LiverSegmentationParameters& params, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the parameter file");
  out << json(params).dump(2) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed");
}

std::vector<ParameterField> LiverSegmentationLogic::parameterFields(const LiverSegmentationParameters& params) {
  std::vector<ParameterField> out;
  const json j = params;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it->is_object()) {
      out.push_back(field("", it.key(), *it));
      continue;
    }
    for (auto k = it->begin(); k != it->end(); ++k) out.push_back(field(it.key(), k.key(), *k));
  }
  std::stable_sort(out.begin(), out.end(), [](const ParameterField& a, const ParameterField& b) {
    const int ra = groupRank(a.group), rb = groupRank(b.group);
    return ra != rb ? ra < rb : a.group < b.group;
  });
  return out;
}

LiverSegmentationParameters LiverSegmentationLogic::parametersFromFields(const std::vector<ParameterField>& fields) {
  json j = json::object();
  for (const ParameterField& f : fields) {
    if (f.section.empty()) j[f.key] = f.value;
    else j[f.section][f.key] = f.value;
  }
  return j.get<LiverSegmentationParameters>();
}

std::string LiverSegmentationLogic::groupTitle(const std::string& group) {
  for (const auto& [id, title] : groups())
    if (id == group) return title;
  return group;
}

// ------------------------------------------------------------------ running

SegmentationInputs LiverSegmentationLogic::prepare(const VolumeNode* ct, const MarkupsNode* seeds,
                                                   const LiverSegmentationParameters& params) const {
  if (!ct) throw std::invalid_argument("no CT volume: load a CT and choose it");
  if (!seeds) throw std::invalid_argument("no seed list: place seeds in the Seeds module");
  if (!ct->imageData()) throw std::invalid_argument(ct->name() + " has no image data");
  SegmentationInputs in;
  // Seeds are stored in their list's coordinates; the pipeline works in the CT's.
  for (int i = 0; i < seeds->pointCount(); ++i)
    if (seeds->point(i).status == PositionStatus::Defined) in.seeds.push_back(SeedsLogic::positionInVolume(*seeds, i, *ct));
  if (in.seeds.empty())
    throw std::invalid_argument("no seeds in " + seeds->name() + ": place at least one seed inside the liver");
  for (size_t i = 0; i < in.seeds.size(); ++i) {
    const SeedCheck c = checkSeed(*ct, int(i), in.seeds[i], params);
    if (!c.ok()) throw std::invalid_argument(c.message);
  }
  in.ct = VolumeNode::SafeDownCast(ct->clone());
  in.ctID = ct->id();
  in.seedsID = seeds->id();
  in.params = params;
  return in;
}

LiverSegmentationResult LiverSegmentationLogic::compute(const SegmentationInputs& in, Progress& progress) {
  return segmentLiver(*in.ct, in.seeds, in.params, progress);
}

Node* LiverSegmentationLogic::resultNode(const std::string& ctID, const std::string& kind) const {
  if (!scene_) return nullptr;
  for (Node* n : scene_->nodes())
    if (n->attribute(kResultAttribute) == kind && n->attribute(kSourceAttribute) == ctID) return n;
  return nullptr;
}

template <class T>
T* LiverSegmentationLogic::reuseOrAdd(const std::string& ctID, const std::string& kind, const std::string& name,
                                      UndoStep& step, bool& created) {
  if (T* existing = T::SafeDownCast(resultNode(ctID, kind))) {
    step.save(existing);
    created = false;
    return existing;
  }
  auto node = vtkSmartPointer<T>::New();
  node->setName(scene_->uniqueName(name));
  node->setAttribute(kResultAttribute, kind);
  node->setAttribute(kSourceAttribute, ctID);
  scene_->addNode(node);
  node->ensureDisplayNode();
  created = true;
  return node;
}

void LiverSegmentationLogic::removeResult(const std::string& ctID, const std::string& kind) {
  if (Node* n = resultNode(ctID, kind)) scene_->removeNodeAndDisplays(n);
}

VolumeNode* LiverSegmentationLogic::putMap(const VolumeNode& ct, const Volume<float>& map, const Box& voi,
                                           const std::string& kind, const std::string& name,
                                           const std::string& colorMap, UndoStep& step) {
  if (map.size() == 0) {
    removeResult(ct.id(), kind);
    return nullptr;
  }
  bool created = false;
  auto* node = reuseOrAdd<VolumeNode>(ct.id(), kind, name, step, created);
  if (created)
    if (auto* d = node->volumeDisplay()) {
      ModifyScope batch(d);
      d->setColorMap(colorMap);
      d->setWindowLevel(1.0, 0.5); // all maps lie in [0, 1]
      d->setOpacity(0.8);
      d->setVisible(false);
    }
  node->setImageData(imageFromFloat(map), voiGeometry(ct, voi));
  node->setReference(role::ReferenceVolume, ct.id());
  return node;
}

SegmentationOutputs LiverSegmentationLogic::apply(const SegmentationInputs& in, const LiverSegmentationResult& r,
                                                  const std::string& visibleMap) {
  auto* ct = scene_ ? VolumeNode::SafeDownCast(scene_->nodeByID(in.ctID)) : nullptr;
  if (!ct) throw std::runtime_error("the CT was removed while the segmentation ran; nothing was added");
  UndoStack& undo = scene_->undoStack();
  const size_t steps = undo.size();
  try {
    return applyStep(ct, in, r, visibleMap);
  } catch (...) {
    // Whatever part was applied goes: a failed run leaves the scene as it was.
    if (undo.size() > steps || (undo.canUndo() && undo.undoLabel() == kStepLabel)) undo.undo();
    throw;
  }
}

SegmentationOutputs LiverSegmentationLogic::applyStep(VolumeNode* ct, const SegmentationInputs& in,
                                                      const LiverSegmentationResult& r, const std::string& visibleMap) {
  SegmentationOutputs out;
  UndoStep step(scene_, kStepLabel);
  // Maps first: slice views draw translucent layers in the order the nodes
  // were added, and a map added after the segmentation would hide under its fill.
  putMaps(*ct, in.params.keepIntermediateMaps, r, out, step);
  putSegmentation(*ct, in, r, out, step);
  putSurface(*ct, r, out, step);
  showMap(in.ctID, visibleMap);
  return out;
}

void LiverSegmentationLogic::putSegmentation(const VolumeNode& ct, const SegmentationInputs& in,
                                             const LiverSegmentationResult& r, SegmentationOutputs& out,
                                             UndoStep& step) {
  bool created = false;
  out.segmentation = reuseOrAdd<SegmentationNode>(ct.id(), kSegmentation, "Liver segmentation", step, created);
  // The surface model stands for the segment in 3D (set before the content
  // so that the 3D view does not extract a surface of its own first).
  auto* d = SegmentationDisplayNode::SafeDownCast(out.segmentation->displayNode());
  if (d && d->visible3D() != !r.surface) {
    step.save(d);
    d->setVisible3D(!r.surface);
  }
  vtkSmartPointer<SegmentationNode> fresh = liverSegmentationNode(ct, r.mask, "Liver");
  ModifyScope batch(out.segmentation);
  out.segmentation->setContent({fresh->layer(0)}, fresh->segments(), ct.geometry());
  out.segmentation->setReference(role::SegmentationOf, ct.id());
  out.segmentation->setAttribute("LiverSegmentation.Seeds", in.seedsID);
}

void LiverSegmentationLogic::putSurface(const VolumeNode& ct, const LiverSegmentationResult& r,
                                        SegmentationOutputs& out, UndoStep& step) {
  if (!r.surface) return removeResult(ct.id(), kSurface);
  bool created = false;
  out.surface = reuseOrAdd<ModelNode>(ct.id(), kSurface, "Liver surface", step, created);
  if (created)
    if (auto* d = out.surface->modelDisplay()) {
      ModifyScope batch(d);
      d->setColor(Color{0.86, 0.46, 0.2});
      d->setSliceIntersectionVisible(false); // the segmentation outlines it already
    }
  out.surface->setPolyData(r.surface);
  out.surface->setReference(role::ReferenceVolume, ct.id());
}

void LiverSegmentationLogic::putMaps(const VolumeNode& ct, bool keep, const LiverSegmentationResult& r,
                                     SegmentationOutputs& out, UndoStep& step) {
  static const Volume<float> none;
  out.probability = putMap(ct, keep ? r.probability : none, r.voi, kProbability, "Liver seed probability", "hot", step);
  out.mrl = putMap(ct, keep ? r.mrl : none, r.voi, kMRL, "Liver MRL", "viridis", step);
  out.anisotropy = putMap(ct, keep ? r.anisotropy : none, r.voi, kAnisotropy, "Liver anisotropy g", "rainbow", step);
  if (!keep || r.graphCut.size() == 0) return removeResult(ct.id(), kGraphCut);
  bool created = false;
  out.graphCut = reuseOrAdd<SegmentationNode>(ct.id(), kGraphCut, "Liver graph cut", step, created);
  if (created)
    if (auto* d = SegmentationDisplayNode::SafeDownCast(out.graphCut->displayNode())) {
      ModifyScope batch(d);
      d->setFill2D(false); // outlines over the final result's fill
      d->setVisible3D(false);
      d->setVisible(false);
    }
  ModifyScope batch(out.graphCut);
  setMaskContent(*out.graphCut, r.graphCut, voiGeometry(ct, r.voi), "Graph cut", Color{0.1, 0.8, 0.9});
  out.graphCut->setReference(role::SegmentationOf, ct.id());
}

bool LiverSegmentationLogic::showMap(const std::string& ctID, const std::string& kind) {
  bool found = kind.empty();
  for (const std::string& k : mapKinds()) {
    Node* n = resultNode(ctID, k);
    setDisplayVisible(n, k == kind);
    found = found || (n && k == kind);
  }
  return found;
}

SegmentationOutputs LiverSegmentationLogic::run(const VolumeNode* ct, const MarkupsNode* seeds,
                                                const LiverSegmentationParameters& params, Progress& progress,
                                                LiverSegmentationResult* resultOut) {
  const SegmentationInputs in = prepare(ct, seeds, params);
  LiverSegmentationResult r = compute(in, progress);
  SegmentationOutputs out = apply(in, r);
  if (resultOut) *resultOut = std::move(r);
  return out;
}

} // namespace hepatica
