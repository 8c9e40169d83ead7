#pragma once
// Virtual resection: the liver split into the resected part and the
// remnant by a segment selection ("remove II and III"), a plane, or a
// smooth surface through drawn resection curves; volumes in ml and the
// future liver remnant volume (FLRV), with tumour voxels excluded from the
// functional volumes.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "mapping/TriMesh.h"
#include "resection/FunctionalSegments.h"
#include "resection/LiverGrid.h"

namespace hepatica {

struct ResectionVolumes {
  double liverML = 0;       ///< the whole liver mask
  double tumourML = 0;      ///< tumour voxels inside the liver
  double resectedML = 0;    ///< liver voxels removed (tumour included)
  double remnantML = 0;     ///< liver voxels kept (tumour included)
  double flrvML = 0;        ///< remnant without tumour
  double flrvPercent = 0;   ///< FLRV / (liver - tumour) * 100
};

struct VirtualResection {
  PlacedMask parts;         ///< 0 outside the liver, 1 remnant, 2 resected
  ResectionVolumes volumes;
};

/// A smooth resection surface: a thin-plate spline height field over the
/// best-fit plane of the curve points (interpolating them, up to
/// `smoothing`), or the plane itself for three points or fewer than six.
class ResectionSurface {
public:
  static ResectionSurface fromPlane(const Plane& plane);
  /// Throws std::invalid_argument for fewer than three points or points on a line.
  static ResectionSurface fromPoints(const std::vector<Vec3>& points, double smoothing = 1.0, int maxPoints = 400);
  /// Through every point exactly (the handles of a bendable surface), with
  /// the fitted plane's normal turned to the side of `orientation`, so
  /// "the side the normal points to" stays that side while the surface bends.
  /// Also throws when two points lie on one normal line (the surface would fold).
  static ResectionSurface throughPoints(const std::vector<Vec3>& points, const Vec3& orientation);
  /// Signed height above the surface along the fitted plane's normal (mm).
  double height(const Vec3& p) const;
  const Plane& plane() const { return plane_; }
  /// In-plane axes of the fitted plane (u × v = normal).
  const Vec3& u() const { return u_; }
  const Vec3& v() const { return v_; }
  /// The surface point over plane coordinates (a, b) along u and v from plane().point.
  Vec3 pointAt(double a, double b) const;

private:
  static ResectionSurface fit(const std::vector<Vec3>& points, double smoothing, const Vec3* orientation);
  void setAxes();
  double offset(double a, double b) const; ///< the spline's height over the plane at (a, b)

  Plane plane_;
  Vec3 u_{}, v_{};
  Eigen::MatrixX2d centres_;
  Eigen::VectorXd weights_;
  Eigen::Vector3d affine_ = Eigen::Vector3d::Zero();
};

enum class ResectedSide { Smaller, Positive, Negative };

/// Segment numbers (1-8) from Roman or Arabic names: "II,III" or "2,3".
std::vector<int> parseSegmentList(const std::string& text);

/// `tumour` may be null or an empty mask; it must be on the liver's grid.
/// Throws std::invalid_argument when the resection does not split the
/// liver (one part empty) or the selection names no segment present.
VirtualResection resectSegments(const PlacedMask& liver, const PlacedMask& segments, const std::vector<int>& removed,
                                const Mask* tumour = nullptr);
VirtualResection resectBySurface(const PlacedMask& liver, const ResectionSurface& surface, ResectedSide side,
                                 const Mask* tumour = nullptr);

/// Each functional segment's share of the resected part and of the remnant (ml; [s] for s = 1..8).
struct SegmentSplit {
  std::array<double, 9> resectedML{}, remnantML{};
};
/// `segments` on the liver's grid (labels 1-8, as FunctionalSegments::labels).
SegmentSplit splitBySegment(const VirtualResection& r, const PlacedMask& segments);

/// The liver surface cut into the remnant's and the resected part's pieces:
/// every triangle goes to the part most of its vertices lie in (nearest
/// labelled voxel within 3 voxels). [0] remnant, [1] resected; a part
/// without triangles is an empty polydata.
std::array<vtkSmartPointer<vtkPolyData>, 2> partSurfaces(const TriMesh& surface, const VirtualResection& r);

} // namespace hepatica
