#pragma once
// Landmarks learned from annotated livers (multi-atlas transfer): points
// annotated on other livers (e.g. along their falciform ligament and ridge)
// are carried onto a new liver through each annotated liver's
// landmark-aligned spherical correspondence, and the transfers are fused
// point by point. The fused points are a data-driven landmark proposal: they
// need no rule about the anatomy, only livers where it was marked.
//
// Why fuse many livers rather than take one reference: a single
// correspondence displaces the whole curve by the shape difference of the two
// livers (docs/resection.md "Validation on real livers"); transfers from
// several livers err in different directions, and the geometric median of
// the transfers is robust to the few that fail badly.
//
//   std::vector<AnnotatedLiver> atlas = {{&t1, lm1, pts1, "T1"}, …};
//   AnnotationTransfer t = transferAnnotations(newLiver, lmNew, atlas);
//   std::vector<FusedPoint> learned = fuseTransfers(newLiver.mesh, t);
//
// The new liver must not be one of the annotated livers when the result is
// evaluated against its own annotation (leave-out): fuseTransfers takes the
// list of atlas entries to use, so one transfer run can serve several
// leave-out choices.
#include <string>
#include <vector>

#include "resection/projection/CurveProjection.h"

namespace hepatica {

/// One annotated liver: its map, the landmarks that align it to a new liver
/// (vertex ids, same anatomical order as the new liver's), and the points to
/// learn (on or near its surface, same count and order on every annotated liver).
struct AnnotatedLiver {
  const MappedLiver* liver = nullptr;
  std::vector<int> alignmentLandmarks;
  std::vector<Vec3> points;
  std::string name;
};

struct AnnotationTransfer {
  /// Per atlas entry: where its points land on the new liver (empty when its alignment failed).
  std::vector<std::vector<Vec3>> perAtlas;
  std::vector<std::string> failures; ///< "<name>: <reason>" for each failed alignment
};

/// Aligns every annotated liver to `liver` (the annotated liver is the
/// target of the leg: its points are carried onto `liver`). An alignment that
/// fails (e.g. FLASH cannot unfold) is recorded, not thrown; std::invalid_argument
/// for an atlas entry without a liver, with a landmark count unlike the new
/// liver's, or with a point count unlike the first entry's.
AnnotationTransfer transferAnnotations(const MappedLiver& liver, const std::vector<int>& alignmentLandmarks,
                                       const std::vector<AnnotatedLiver>& atlas, const AlignmentOptions& options = {},
                                       Progress& progress = noProgress());

/// One learned point on the new liver.
struct FusedPoint {
  Vec3 position;      ///< geometric median of the transfers
  int vertex = -1;    ///< closest vertex of the new liver to it
  double spread = 0;  ///< median distance of the transfers from `position` (mm)
  int votes = 0;      ///< transfers fused
};

/// Fuses the transfers of the entries in `use` (indices into the atlas;
/// empty: every entry) that succeeded, point by point. Throws
/// std::invalid_argument when none of them succeeded.
std::vector<FusedPoint> fuseTransfers(const TriMesh& liver, const AnnotationTransfer& transfer,
                                      const std::vector<size_t>& use = {});

/// The point minimising the sum of distances to `points` (Weiszfeld), at least one point.
Vec3 geometricMedian(const std::vector<Vec3>& points);

} // namespace hepatica
