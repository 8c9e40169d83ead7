#pragma once
// Approximate signed distance functions (mm, negative inside) for the
// synthetic phantom, and sampled fields on regular lattices.
//
// The rasteriser only needs "distance-like" values: |grad| close to 1 near
// the surface so that |f| < a voxel's half diagonal reliably flags boundary
// voxels (see PhantomRasterizer). Exact Euclidean distance is not required.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "scene/ImageGeometry.h"

namespace hepatica::phantom {

/// Axis-aligned box in LPS mm.
struct Box {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  static Box around(const Vec3& c, double r) { return {{c[0] - r, c[1] - r, c[2] - r}, {c[0] + r, c[1] + r, c[2] + r}}; }
  Box inflated(double m) const { return {{lo[0] - m, lo[1] - m, lo[2] - m}, {hi[0] + m, hi[1] + m, hi[2] + m}}; }
  Box merged(const Box& o) const;
  bool contains(const Vec3& p) const {
    return p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] && p[2] <= hi[2];
  }
  /// Distance from p to the box (0 inside).
  double distance(const Vec3& p) const;
};

class Implicit {
public:
  virtual ~Implicit() = default;
  virtual double eval(const Vec3& p) const = 0;
};
using ImplicitPtr = std::shared_ptr<const Implicit>;

// Vector helpers (kept tiny and inline: they run per voxel).
inline Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 mul(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a);
Vec3 normalized(const Vec3& a);
Vec3 cross(const Vec3& a, const Vec3& b);
/// Rotation matrix (rows = local axes in world) from Euler angles in degrees about z, then y, then x.
Mat3 rotationZYX(double zDeg, double yDeg, double xDeg);
Vec3 matVec(const Mat3& m, const Vec3& v);

/// Polynomial smooth minimum (blend radius k mm); smin(a,b,0) = min.
double smoothMin(double a, double b, double k);
/// Approximate SDF of an origin-centred ellipsoid (Quilez' k0(k0-1)/k1 bound).
double ellipsoidDistance(const Vec3& q, const Vec3& r);
/// Approximate SDF of an origin-centred 2D ellipse.
double ellipseDistance(double x, double y, double rx, double ry);

// Primitives and combinators.
ImplicitPtr makeEllipsoid(const Vec3& centre, const Vec3& radii, const Mat3& rotation = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
/// Ellipsoid whose y/z radii shrink linearly along local x, to (1 - taper) at +x.
ImplicitPtr makeTaperedEllipsoid(const Vec3& centre, const Vec3& radii, double taper, const Mat3& rotation);
/// Tube along a segment with linearly varying radius.
ImplicitPtr makeCone(const Vec3& a, const Vec3& b, double ra, double rb);
ImplicitPtr makeSmoothUnion(std::vector<ImplicitPtr> parts, double k);
ImplicitPtr makeUnion(std::vector<ImplicitPtr> parts);
ImplicitPtr makeIntersection(std::vector<ImplicitPtr> parts);
/// a minus b.
ImplicitPtr makeDifference(ImplicitPtr a, ImplicitPtr b);
/// Grows (delta > 0) or shrinks the shape.
ImplicitPtr makeOffset(ImplicitPtr a, double delta);
/// Points with n.p < d (n normalised internally).
ImplicitPtr makeHalfSpace(const Vec3& n, double d);
ImplicitPtr makeFunction(std::function<double(const Vec3&)> f);

double tubeDistance(const Vec3& p, const Vec3& a, const Vec3& b, double ra, double rb);

/// Sum of random plane waves: smooth, band-limited, deterministic noise.
class FourierNoise {
public:
  FourierNoise() = default;
  /// `count` waves with wavelengths in [minWavelength, maxWavelength] mm and
  /// total RMS amplitude `rms`.
  FourierNoise(std::mt19937_64& rng, int count, double minWavelength, double maxWavelength, double rms);
  double operator()(const Vec3& p) const;

private:
  struct Wave { Vec3 k; double phase, amp; };
  std::vector<Wave> waves_;
};

/// A scalar field sampled on a regular lattice, read with trilinear
/// interpolation; outside the lattice it returns `outside + distance`.
class Lattice {
public:
  Lattice() = default;
  Lattice(const Box& box, double spacing);
  /// Fills every node with f(position) (OpenMP over slices).
  void fill(const std::function<double(const Vec3&)>& f);
  double sample(const Vec3& p) const;
  const std::array<int, 3>& dims() const { return dims_; }
  const Vec3& origin() const { return box_.lo; }
  double spacing() const { return h_; }
  const Box& box() const { return box_; }
  std::vector<float>& values() { return v_; }
  const std::vector<float>& values() const { return v_; }
  Vec3 position(int i, int j, int k) const { return {box_.lo[0] + i * h_, box_.lo[1] + j * h_, box_.lo[2] + k * h_}; }
  double outsideValue = 1e3;

private:
  Box box_;
  double h_ = 1;
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<float> v_;
};

/// Signed Euclidean distance (mm) of a binary mask on a lattice; the zero
/// level lies half way between inside and outside nodes. `inside` has one
/// byte per node of `out` (x fastest).
void signedDistanceFromMask(const std::vector<uint8_t>& inside, Lattice& out);

/// Uniform double in [lo, hi) from the generator's top 53 bits: unlike
/// std::uniform_real_distribution, identical with every standard library.
inline double uniform(std::mt19937_64& rng, double lo = 0.0, double hi = 1.0) {
  return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53;
}

/// Reproducible sub-stream seed: independent of thread count and call order.
uint64_t mixSeed(uint64_t seed, uint64_t stream);

} // namespace hepatica::phantom
