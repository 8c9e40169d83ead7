#include <cmath>

#include <gtest/gtest.h>

#include "SegTestUtil.h"
#include "segmentation/LocalAnisotropy.h"

using namespace hepatica;
using namespace segtest;

namespace {
constexpr double kPi = 3.14159265358979323846;
// Angle difference modulo pi.
double angleDiff(double a, double b) {
  double d = std::fmod(std::fabs(a - b), kPi);
  return std::min(d, kPi - d);
}
} // namespace

TEST(Anisotropy, StraightEdgeIsAnisotropicAndOriented) {
  // Edge along the direction phi (the isophote); intensity steps across it.
  for (double phi : {0.0, kPi / 2, kPi / 4, 0.3}) {
    const double nx = -std::sin(phi), ny = std::cos(phi);  // edge normal
    // A smooth (anti-aliased) step so that oblique edges are straight too.
    Volume<float> v(41, 41, 1);
    for (int y = 0; y < 41; ++y)
      for (int x = 0; x < 41; ++x)
        v.at(x, y, 0) = float(200.0 / (1.0 + std::exp(-((x - 20) * nx + (y - 20) * ny) / 1.5)));
    auto m = localAnisotropy(v, AnisotropyParameters{}, true, 1);
    EXPECT_GT(m.g.at(20, 20, 0), 0.95f) << phi;
    EXPECT_LT(angleDiff(m.theta.at(20, 20, 0), phi), 0.05) << phi;
    EXPECT_LT(m.s2.at(20, 20, 0), m.s1.at(20, 20, 0));
  }
}

TEST(Anisotropy, FlatAndNoiseRegionsAreIsotropic) {
  Volume<float> flat(30, 30, 1, {1, 1, 1}, 50.f);
  auto m = localAnisotropy(flat, AnisotropyParameters{}, true, 1);
  EXPECT_EQ(m.g.at(15, 15, 0), 0.f);
  EXPECT_FLOAT_EQ(m.s1.at(15, 15, 0), 3.f);  // r / (1 + 0)
  EXPECT_FLOAT_EQ(m.s2.at(15, 15, 0), 3.f);

  Volume<float> noise(64, 64, 2);
  addNoise(noise, 20.0);
  AnisotropyParameters p;
  p.window = 15;
  auto n = localAnisotropy(noise, p, false, 2);
  double mean = 0;
  for (float g : n.g.data) mean += g;
  mean /= double(n.g.size());
  EXPECT_LT(mean, 0.15);
}

TEST(Anisotropy, GInUnitRange) {
  Volume<float> v(32, 32, 3);
  addNoise(v, 50.0);
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 32; ++y)
      for (int x = 16; x < 32; ++x) v.at(x, y, z) += 300.f;
  auto m = localAnisotropy(v, AnisotropyParameters{}, false, 2);
  for (float g : m.g.data) {
    ASSERT_GE(g, 0.f);
    ASSERT_LE(g, 1.f);
  }
}
