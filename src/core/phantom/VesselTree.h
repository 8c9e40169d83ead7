#pragma once
// Branching vessel trees inside the liver (portal and hepatic veins) and a
// fast distance field over their segments.
#include <cstdint>
#include <vector>

#include "phantom/Implicit.h"
#include "phantom/LiverShape.h"

namespace hepatica::phantom {

enum class VesselKind { Portal = 0, Hepatic = 1 };

/// One tapered tube of a tree (centre line a->b, radii ra at a, rb at b).
struct VesselSegment {
  Vec3 a, b;
  double ra, rb;
  VesselKind kind;
  int depth;        ///< branching generation (0 = root)
  bool intrahepatic; ///< grown inside the liver (roots may lie outside)
};

struct VesselRoots {
  Vec3 portalStart;           ///< start of the extrahepatic portal trunk
  Vec3 hepaticConfluence;     ///< where the hepatic veins drain into the IVC
};

/// Grows the portal tree from the hilum and three hepatic veins from the
/// IVC; radii taper from ~6 mm by Murray's law to 1.5 mm, every grown
/// segment stays >= radius + 2 mm inside the liver. Deterministic in seed.
std::vector<VesselSegment> growVesselTrees(const LiverModel& liver, const VesselRoots& roots, uint64_t seed);

/// Distance to the nearest of many segments, clamped to `cap` (mm): segments
/// are bucketed on a grid so one query looks at a handful of them.
class VesselField final : public Implicit {
public:
  VesselField(const std::vector<VesselSegment>& segments, VesselKind kind, double cap);
  double eval(const Vec3& p) const override;
  const Box& box() const { return box_; }
  bool empty() const { return segs_.empty(); }

private:
  struct Seg { Vec3 a, b; double ra, rb; };
  std::vector<Seg> segs_;
  std::vector<uint32_t> cellStart_, cellItems_;
  Box box_;
  double cell_ = 6.0, cap_;
  int n_[3] = {1, 1, 1};
};

} // namespace hepatica::phantom
