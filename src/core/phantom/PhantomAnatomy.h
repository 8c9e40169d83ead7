#pragma once
// Organ layout of the abdominal phantom: a priority-ordered list of tissues,
// each an implicit shape with a CT number, an organ id and a rule for the
// SLIVER07-style liver label.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <vtkPolyData.h>

#include "phantom/Implicit.h"
#include "phantom/LiverShape.h"
#include "phantom/VesselTree.h"

namespace hepatica::phantom {

/// Organ ids of the optional multi-label map (values of its segments).
enum class Organ : uint8_t {
  Background = 0, Liver, LiverVessel, Tumour, VenaCava, Aorta, PortalVein, HepaticVein, Gallbladder,
  Stomach, Spleen, Kidney, Pancreas, Colon /*and small bowel*/, Heart, Lung, Bone, Muscle, Fat, Skin, Count
};
const char* organName(Organ o);

/// How a tissue contributes to the liver label.
enum class LabelMode : uint8_t {
  Outside,      ///< never liver (IVC, gallbladder, other organs)
  Liver,        ///< liver parenchyma
  InheritLiver, ///< liver where inside the liver shape (intrahepatic vessels, tumours)
};

struct Tissue {
  std::string name;
  Organ organ;
  Organ organOutsideLiver; ///< InheritLiver tissues outside the liver shape
  double hu;
  LabelMode label;
  ImplicitPtr shape;
  Box box;                      ///< contains the whole shape
  std::shared_ptr<const Lattice> field; ///< additive HU variation, or none
};

struct Tumour {
  Vec3 centre;
  double radius;
  double hu;
};

struct AnatomyOptions {
  uint64_t seed = 1;
  double liverHU = 100;
  double liverInhomogeneityHU = 10; ///< peak amplitude of the smooth variation
  double tumourHU = 50;
  int tumourCount = 2;
  vtkPolyData* liverMesh = nullptr;
};

struct Anatomy {
  std::vector<Tissue> tissues; ///< highest priority first
  int liverIndex = -1;
  std::shared_ptr<const LiverModel> liver; // shared: tissue shapes refer to it
  std::vector<VesselSegment> vessels;
  std::vector<Tumour> tumours;
  double backgroundHU = -1000;
  double liverEval(const Vec3& p) const { return liver->eval(p); }
};

Anatomy buildAnatomy(const AnatomyOptions& options);

struct SeedCandidate {
  Vec3 position;
  double clearance; ///< estimated mm to the label boundary, vessels and tumours
};

/// Candidate seed points of liver parenchyma inside `region`, best first:
/// [0] in the right lobe (x < -45), [1] in the left lobe (x > 15). The
/// clearance is estimated from the implicit shapes; callers check the best
/// ones against the voxelised label.
std::array<std::vector<SeedCandidate>, 2> liverSeedCandidates(const Anatomy& anatomy, const Box& region);

} // namespace hepatica::phantom
