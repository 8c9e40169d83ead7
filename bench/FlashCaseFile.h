#pragma once
// One FLASH input (source mesh, its conformal sphere, landmark vertices and
// their targets on the unit sphere) as a text file, so that the inputs of a
// slow pipeline (the tsmcn bench's liver preparation) can be replayed by
// bench/flash_robustness_bench.cpp many times. Full double precision.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mapping/TriMesh.h"

namespace hepatica::bench {

struct FlashCase {
  std::string name;
  TriMesh mesh;
  Matrix3Xr sphere;
  std::vector<int> landmarks;
  Matrix3Xr targets;
};

inline void writeFlashCase(const std::string& path, const TriMesh& mesh, const Matrix3Xr& sphere,
                           const std::vector<int>& landmarks, const Matrix3Xr& targets) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write");
  f.precision(17);
  f << "hepatica-flash-case 1\nvertices " << mesh.V.rows() << "\n";
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    f << mesh.V(v, 0) << ' ' << mesh.V(v, 1) << ' ' << mesh.V(v, 2) << ' ' << sphere(v, 0) << ' ' << sphere(v, 1) << ' '
      << sphere(v, 2) << '\n';
  f << "faces " << mesh.F.rows() << "\n";
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) f << mesh.F(t, 0) << ' ' << mesh.F(t, 1) << ' ' << mesh.F(t, 2) << '\n';
  f << "landmarks " << landmarks.size() << "\n";
  for (size_t i = 0; i < landmarks.size(); ++i)
    f << landmarks[i] << ' ' << targets(Eigen::Index(i), 0) << ' ' << targets(Eigen::Index(i), 1) << ' '
      << targets(Eigen::Index(i), 2) << '\n';
  if (!f) throw std::runtime_error(path + ": write failed");
}

inline FlashCase readFlashCase(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot read");
  auto expect = [&](const char* word) {
    std::string w;
    long n = -1;
    if (!(f >> w >> n) || w != word || n < 0) throw std::runtime_error(path + ": expected '" + word + " N'");
    return Eigen::Index(n);
  };
  FlashCase c;
  c.name = path;
  expect("hepatica-flash-case");
  const Eigen::Index n = expect("vertices");
  c.mesh.V.resize(n, 3);
  c.sphere.resize(n, 3);
  for (Eigen::Index v = 0; v < n; ++v)
    f >> c.mesh.V(v, 0) >> c.mesh.V(v, 1) >> c.mesh.V(v, 2) >> c.sphere(v, 0) >> c.sphere(v, 1) >> c.sphere(v, 2);
  const Eigen::Index m = expect("faces");
  c.mesh.F.resize(m, 3);
  for (Eigen::Index t = 0; t < m; ++t) f >> c.mesh.F(t, 0) >> c.mesh.F(t, 1) >> c.mesh.F(t, 2);
  const Eigen::Index k = expect("landmarks");
  c.landmarks.resize(size_t(k));
  c.targets.resize(k, 3);
  for (Eigen::Index i = 0; i < k; ++i) f >> c.landmarks[size_t(i)] >> c.targets(i, 0) >> c.targets(i, 1) >> c.targets(i, 2);
  if (!f) throw std::runtime_error(path + ": truncated or malformed");
  return c;
}

} // namespace hepatica::bench
