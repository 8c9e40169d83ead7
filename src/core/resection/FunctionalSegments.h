#pragma once
// Couinaud's functional liver segments I-VIII from the portal and hepatic
// venous trees, by two methods (docs/resection.md has the exact rules):
//  - Planar (Bismuth's simplification): three planes fitted to the right,
//    middle and left hepatic veins together with the IVC axis divide the
//    liver into four sectors; the transverse plane through the portal
//    bifurcation and the left and right portal veins splits them into
//    superior and inferior segments; segment I is the region between the
//    portal bifurcation and the IVC.
//  - Territory: the sectors are bounded by surfaces that follow each
//    hepatic vein (at every height, the half-plane from the IVC axis through
//    the vein); inside a sector every voxel belongs to the segment of the
//    nearest portal branch supplying that sector (shortest path inside the
//    liver and the sector, from the skeleton of the labelled branches); a
//    sector where one of its two segments has no feeding branch keeps the
//    planar split.
#include <array>
#include <vector>

#include "resection/LiverGrid.h"
#include "resection/VesselAnatomy.h"
#include "util/Progress.h"

namespace hepatica {

enum class SegmentMethod { Planar, Territory };
const char* toString(SegmentMethod m);

struct Plane {
  Vec3 point{};
  Vec3 normal{0, 0, 1}; ///< unit
  double signedDistance(const Vec3& p) const {
    return (p[0] - point[0]) * normal[0] + (p[1] - point[1]) * normal[1] + (p[2] - point[2]) * normal[2];
  }
};

/// Least-squares plane through points (normal = direction of least spread).
Plane fitPlane(const std::vector<Vec3>& points);

enum class Sector : uint8_t { RightPosterior = 0, RightAnterior = 1, LeftMedial = 2, LeftLateral = 3, Caudate = 4 };

/// The geometry both methods derive from the vessels.
struct CouinaudFrame {
  Vec3 confluence{};          ///< hepatic veins' confluence, on the IVC axis
  Vec3 ivcDirection{0, 0, 1}; ///< unit, superior
  Vec3 axisAt(double z) const; ///< IVC axis point at height z
  Vec3 bifurcation{};         ///< portal bifurcation
  std::array<Plane, 3> veinPlane; ///< RHV, MHV, LHV; normals point towards the patient's left neighbour
  Plane portalPlane;          ///< transverse; normal points superior
  /// Per vein: boundary angle (angleAroundAxis) at heights z0 + i * dz.
  std::array<std::vector<double>, 3> veinAngle;
  double z0 = 0, dz = 5;
  double caudateWidthFactor = 0.5;
  /// Segment IV | II, III: the umbilical fissure (a vertical plane through the
  /// umbilical portion of the left portal vein; normal towards the lateral
  /// side) when that portion was found, else the left hepatic vein.
  bool umbilicalBoundary = false;
  Plane umbilicalPlane;
  std::vector<Vec3> umbilicalPortion; ///< the left portal vein's points the plane was fitted to

  Sector planarSector(const Vec3& p) const;
  Sector territorySector(const Vec3& p) const;
  bool inCaudateRegion(const Vec3& p) const;
  bool superior(const Vec3& p) const { return portalPlane.signedDistance(p) >= 0; }
  /// Left lateral (II, III) rather than left medial (IV), for a point left of the MHV boundary.
  bool leftLateral(const Vec3& p, bool lateralOfLHV) const {
    return umbilicalBoundary ? umbilicalPlane.signedDistance(p) >= 0 : lateralOfLHV;
  }
  /// Segment 1-8 of a point by the planar rules.
  int planarSegment(const Vec3& p) const;
  double veinAngleAt(int vein, double z) const;
};

struct SegmentOptions {
  SegmentMethod method = SegmentMethod::Territory;
  /// Length (mm along the tree from the bifurcation) of the LPV and RPV parts the transverse plane is fitted to.
  double portalBranchLengthMM = 40;
  /// Height bins (mm) of the vein-following sector surfaces.
  double veinBinMM = 5;
  /// Segment I: half-width of the band between the portal bifurcation and the IVC axis, as a share of their distance.
  double caudateWidthFactor = 0.5;
  /// A portal subtree feeds one segment when this share of its vessel volume lies in that segment.
  double coherentSubtreeFraction = 0.7;
  /// Separate IV from II/III by the umbilical fissure (the umbilical portion
  /// of the left portal vein) instead of the left hepatic vein.
  bool umbilicalFissure = true;
  /// The umbilical portion: the stretch of the left portal vein's main stem
  /// running anteriorly (more along y than x), at least this long (mm).
  double umbilicalMinLengthMM = 10;
};

/// The umbilical portion of the left portal vein: its main stem (heaviest
/// child from the bifurcation, up to `maxLength` mm) from the first point
/// where it runs anteriorly to its end; empty when it never does so for
/// `minLength` mm.
std::vector<Vec3> umbilicalPortion(const PortalBranches& portal, double minLength = 10, double maxLength = 150);

CouinaudFrame couinaudFrame(const PortalBranches& portal, const HepaticVeins& hepatic, const SegmentOptions& options = {});

struct FunctionalSegments {
  PlacedMask labels;                  ///< on the liver's grid: 0 outside, 1-8 = segments I-VIII
  std::array<double, 9> volumeML{};   ///< [s] for s = 1..8 ([0] unused)
  double liverVolumeML = 0;
  CouinaudFrame frame;
  SegmentMethod method = SegmentMethod::Territory;
  /// Territory: voxels no labelled portal branch reached inside their sector (given the planar label).
  size_t unreachedVoxels = 0;
};

/// Labels every voxel of `liver` (nonzero = liver). Throws
/// std::invalid_argument for an empty liver.
FunctionalSegments computeFunctionalSegments(const PlacedMask& liver, const PortalBranches& portal,
                                             const HepaticVeins& hepatic, const SegmentOptions& options = {},
                                             Progress& progress = noProgress());

/// "I" .. "VIII".
const char* segmentName(int segment);

} // namespace hepatica
