#pragma once
// A synthetic liver with known answers for the resection tests: an
// ellipsoid (semi-axes 100 x 70 x 60 mm, LPS, centred at the origin), a
// vertical IVC posterior of the centre, three straight hepatic veins at
// known angles around it, and a portal tree whose feeding branches lie in
// the middle of their sectors.
#include <cmath>
#include <vector>

#include "resection/LiverGrid.h"
#include "resection/VesselAnatomy.h"

namespace hepatica::test {

struct Tube {
  Vec3 a, b;
  double radius;
};

struct SyntheticLiver {
  PlacedMask liver;
  Mask portal, hepatic;
  Vec3 ivcAxis{0, 20, 0};      ///< the IVC runs vertically through (x, y)
  double veinAngle[3];         ///< RHV, MHV, LHV (angleAroundAxis)
  double portalZ = -10;        ///< LPV and RPV run horizontally at this height
  std::vector<Tube> portalTubes, hepaticTubes;
  /// The feeding branches of segments VI and VII (for the nearest-branch checks).
  Tube vi, vii;
};

inline double segmentDistance(const Vec3& p, const Tube& t) {
  const Vec3 d{t.b[0] - t.a[0], t.b[1] - t.a[1], t.b[2] - t.a[2]};
  const double len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  double u = ((p[0] - t.a[0]) * d[0] + (p[1] - t.a[1]) * d[1] + (p[2] - t.a[2]) * d[2]) / len2;
  u = std::clamp(u, 0.0, 1.0);
  const Vec3 q{t.a[0] + u * d[0] - p[0], t.a[1] + u * d[1] - p[1], t.a[2] + u * d[2] - p[2]};
  return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
}

inline void rasterise(const std::vector<Tube>& tubes, const PlacedMask& grid, Mask& out) {
  out = Mask(grid.mask.nx, grid.mask.ny, grid.mask.nz, grid.mask.spacing, 0);
  for (int k = 0; k < out.nz; ++k)
    for (int j = 0; j < out.ny; ++j)
      for (int i = 0; i < out.nx; ++i) {
        const Vec3 p = grid.position(i, j, k);
        for (const Tube& t : tubes)
          if (segmentDistance(p, t) <= t.radius) {
            out.at(i, j, k) = 1;
            break;
          }
      }
}

/// A point at horizontal distance r from the IVC axis at angle phi (angleAroundAxis), height z.
inline Vec3 atAngle(const Vec3& axis, double phi, double r, double z) {
  return {axis[0] - std::sin(phi) * r, axis[1] + std::cos(phi) * r, z};
}

/// The synthetic liver on any grid covering x in [-100, 100], y in [-70, 70], z in [-90, 70] mm.
inline SyntheticLiver makeSyntheticLiverOn(const PlacedMask& grid) {
  SyntheticLiver s;
  s.liver = grid;
  for (int k = 0; k < s.liver.mask.nz; ++k)
    for (int j = 0; j < s.liver.mask.ny; ++j)
      for (int i = 0; i < s.liver.mask.nx; ++i) {
        const Vec3 p = s.liver.position(i, j, k);
        s.liver.mask.at(i, j, k) = (p[0] / 100) * (p[0] / 100) + (p[1] / 70) * (p[1] / 70) + (p[2] / 60) * (p[2] / 60) <= 1;
      }
  const Vec3 c = s.ivcAxis;
  const double top = 40;
  s.veinAngle[RHV] = M_PI / 2, s.veinAngle[MHV] = M_PI, s.veinAngle[LHV] = 4.0;
  s.hepaticTubes.push_back({{c[0], c[1], 68}, {c[0], c[1], -40}, 9.0}); // the IVC, reaching out of the liver's top
  for (double phi : s.veinAngle) s.hepaticTubes.push_back({{c[0], c[1], top}, atAngle(c, phi, 60, top - 35), 3.5});
  rasterise(s.hepaticTubes, s.liver, s.hepatic);
  // Portal trunk from below the liver to the bifurcation in front of the IVC; LPV and RPV horizontal.
  const Vec3 bif{0, -10, s.portalZ};
  const Vec3 right = atAngle(c, 1.9, 16, s.portalZ), left = atAngle(c, 3.9, 30, s.portalZ);
  s.portalTubes = {{{0, -10, -85}, bif, 5.0}, {bif, right, 4.0}, {bif, left, 3.5}};
  // Feeding branches in the middle of each sector (VII ends higher than VI is deep: territories are asymmetric).
  s.vii = {right, atAngle(c, M_PI / 4, 40, 0), 2.5};
  s.vi = {right, atAngle(c, M_PI / 4, 40, -35), 2.5};
  s.portalTubes.push_back(s.vii);
  s.portalTubes.push_back(s.vi);
  s.portalTubes.push_back({right, atAngle(c, 3 * M_PI / 4, 50, 25), 2.5});  // VIII
  s.portalTubes.push_back({right, atAngle(c, 3 * M_PI / 4, 50, -40), 2.5}); // V
  s.portalTubes.push_back({left, atAngle(c, 3.5, 45, 5), 2.5});             // IV
  s.portalTubes.push_back({left, atAngle(c, 5.0, 55, 20), 2.5});            // II
  s.portalTubes.push_back({left, atAngle(c, 5.0, 55, -35), 2.5});           // III
  rasterise(s.portalTubes, s.liver, s.portal);
  return s;
}

inline SyntheticLiver makeSyntheticLiver(double spacing = 2.0) {
  return makeSyntheticLiverOn(gridCovering({-100, 100, -70, 70, -90, 70}, spacing, 2 * spacing));
}

} // namespace hepatica::test

namespace hepatica::test {

/// The synthetic liver with an anatomical left portal vein: a transverse
/// part running left from the bifurcation to `umbilicalStart`, then the
/// umbilical portion running anteriorly to `umbilicalEnd`, with segment IV
/// branches on its medial side and II/III branches on its lateral side;
/// the left hepatic vein runs out to the lateral tip (as on the sksurgery
/// patient), so the LHV boundary would leave II/III small.
struct UmbilicalLiver : SyntheticLiver {
  Vec3 umbilicalStart{30, -5, -10}, umbilicalEnd{32, -50, -14};
};

inline UmbilicalLiver makeUmbilicalLiver(double spacing = 2.0) {
  UmbilicalLiver s;
  static_cast<SyntheticLiver&>(s) = makeSyntheticLiver(spacing);
  const Vec3 c = s.ivcAxis;
  s.veinAngle[LHV] = 4.5;
  s.hepaticTubes.back() = {{c[0], c[1], 40}, atAngle(c, 4.5, 75, 0), 3.5};
  rasterise(s.hepaticTubes, s.liver, s.hepatic);
  const Vec3 bif{0, -10, s.portalZ};
  const Vec3 right = atAngle(c, 1.9, 16, s.portalZ);
  const Vec3 &l = s.umbilicalStart, &u = s.umbilicalEnd;
  const Vec3 mid{(l[0] + u[0]) / 2, (l[1] + u[1]) / 2, (l[2] + u[2]) / 2};
  s.portalTubes = {{{0, -10, -85}, bif, 5.0}, {bif, right, 4.0}, {bif, l, 3.5}, {l, u, 3.5}, s.vii, s.vi,
                   {right, atAngle(c, 3 * M_PI / 4, 50, 25), 2.5}, {right, atAngle(c, 3 * M_PI / 4, 50, -40), 2.5},
                   {mid, {8, -45, 8}, 2.5},     // IV, medial of the umbilical portion
                   {u, {10, -55, -30}, 2.5},    // IV
                   {l, {70, 5, 20}, 2.5},       // II, lateral and superior
                   {u, {65, -30, -30}, 2.5}};   // III, lateral and inferior
  rasterise(s.portalTubes, s.liver, s.portal);
  return s;
}

} // namespace hepatica::test
