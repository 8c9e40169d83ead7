#pragma once
// Naming the main branches of the portal and hepatic venous trees from their
// skeletons, by position in LPS (x = patient's left, y = posterior,
// z = superior); the rules are in docs/resection.md. A root hint (a point
// near the portal trunk's end or the hepatic veins' confluence) overrides
// the automatic choice of the root.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "resection/VesselSkeleton.h"

namespace hepatica {

/// Vessel volume and its centre downstream of each node (the node's own
/// segment to its parent included).
struct SubtreeSummary {
  double mass = 0;     ///< mm^3 (sum of pi r^2 ds)
  double length = 0;   ///< mm of centre line
  Vec3 centroid{};     ///< mass-weighted
};
/// With `weight`, only nodes with a nonzero weight count (e.g. intrahepatic ones).
std::vector<SubtreeSummary> subtreeSummaries(const VesselSkeleton& s, const std::vector<uint8_t>* weight = nullptr);

struct VesselRules {
  /// A leaf is a candidate root when its radius is at least this share of the tree's largest.
  double thickLeafFraction = 0.5;
  /// A child subtree is a main branch when it holds this share of the tree's vessel volume.
  double mainBranchFraction = 0.08;
  /// Hepatic veins are the subtrees leaving a ball of this radius around the confluence (mm);
  /// tried at 1, 1.5 and 2.25 times until three veins are found.
  double confluenceRadiusMM = 20.0;
  /// Subtrees with less of the hepatic tree's volume are not veins of their own.
  double minVeinFraction = 0.03;
  /// The hepatic tree contains the IVC when its thickest part is a chain at
  /// least this many times its radius long, within this angle of vertical.
  double ivcMinLengthRadii = 3.0;
  double ivcMaxTiltDegrees = 35.0;
  std::optional<Vec3> portalRoot;  ///< overrides: nearest skeleton node becomes the root
  std::optional<Vec3> hepaticRoot;
};

/// Per skeleton node: 1 when it lies inside the (liver) mask.
std::vector<uint8_t> insideFlags(const VesselSkeleton& s, const PlacedMask& mask);

enum class PortalPart : int8_t { Other = 0, Trunk = 1, Left = 2, Right = 3 };

struct PortalBranches {
  VesselSkeleton skeleton;        ///< rooted at the trunk's free end
  int bifurcation = -1;           ///< node where the trunk divides into LPV and RPV
  std::vector<PortalPart> part;   ///< per node
  Vec3 bifurcationPoint() const { return skeleton.points[bifurcation]; }
};

enum HepaticVein : int8_t { NoVein = -1, RHV = 0, MHV = 1, LHV = 2 };

struct HepaticVeins {
  VesselSkeleton skeleton;        ///< rooted at the confluence with the IVC
  std::vector<int8_t> vein;       ///< per node: HepaticVein
  Vec3 confluencePoint{};         ///< on the IVC axis where the veins drain
  Vec3 ivcDirection{0, 0, 1};     ///< unit, superior; the IVC axis runs through the confluence
  bool ivcInTree = false;         ///< the tree's thickest part was taken as the IVC
  double radiusUsedMM = 0;        ///< confluence ball radius that separated the three veins
  Vec3 confluence() const { return confluencePoint; }
  /// The IVC axis point at height z.
  Vec3 axisAt(double z) const;
};

/// `inside` (per node, from insideFlags with the liver) restricts the main
/// branch test to intrahepatic vessel volume; empty = every node counts.
/// Throws std::invalid_argument naming what is missing (no bifurcation into two main branches).
PortalBranches identifyPortalBranches(VesselSkeleton skeleton, const std::vector<uint8_t>& inside,
                                      const VesselRules& rules = {});
/// Throws std::invalid_argument when fewer than three veins leave the confluence.
HepaticVeins identifyHepaticVeins(VesselSkeleton skeleton, const VesselRules& rules = {});

/// Angle of `p` around the vertical (z) axis through `axis`, measured from
/// posterior through the patient's right, anterior and left: [0, 2 pi).
/// The right, middle and left hepatic veins have increasing angles.
double angleAroundAxis(const Vec3& p, const Vec3& axis);

} // namespace hepatica
