#pragma once
// Generated closed meshes with known answers for the mapping tests and the
// benchmark: geodesic icospheres of any frequency (10 n^2 + 2 vertices),
// ellipsoids, a liver-like star-shaped blob, a torus and an open sphere.
#include <cmath>
#include <map>
#include <tuple>
#include <vector>

#include "mapping/TriMesh.h"

namespace hepatica::test {

/// Icosahedron with every edge split into `n` segments, projected to the unit sphere.
inline TriMesh icosphere(int n) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double base[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int tri[20][3] = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                          {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                          {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  std::vector<Eigen::Vector3d> pts;
  std::vector<std::array<int, 3>> faces;
  // Points shared by neighbouring base faces are identified by their rounded position.
  std::map<std::tuple<long long, long long, long long>, int> index;
  auto point = [&](const int c[3], int i, int j) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    const int w[3] = {n - i - j, i, j};
    for (int k = 0; k < 3; ++k) p += double(w[k]) / n * Eigen::Vector3d(base[c[k]][0], base[c[k]][1], base[c[k]][2]);
    p.normalize();
    const auto key = std::make_tuple(std::llround(p.x() * 1e9), std::llround(p.y() * 1e9), std::llround(p.z() * 1e9));
    auto [it, inserted] = index.try_emplace(key, int(pts.size()));
    if (inserted) pts.push_back(p);
    return it->second;
  };
  for (const auto& c : tri)
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        const int a = point(c, i, j), b = point(c, i + 1, j), d = point(c, i, j + 1);
        faces.push_back({a, b, d});
        if (i + j + 1 < n) faces.push_back({b, point(c, i + 1, j + 1), d});
      }
  TriMesh m;
  m.V.resize(Eigen::Index(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) m.V.row(Eigen::Index(i)) = pts[i].transpose();
  m.F.resize(Eigen::Index(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) m.F.row(Eigen::Index(f)) << faces[f][0], faces[f][1], faces[f][2];
  // Orient outward (the base table mixes orientations per face only if misordered).
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(m.F(f, 1), m.F(f, 2));
  }
  return m;
}

/// Frequency giving about `vertices` vertices.
inline int icosphereFrequency(int vertices) { return std::max(1, int(std::lround(std::sqrt((vertices - 2) / 10.0)))); }

inline TriMesh ellipsoid(int n, double a, double b, double c) {
  TriMesh m = icosphere(n);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) m.V.row(i) = m.V.row(i).cwiseProduct(Eigen::RowVector3d(a, b, c));
  return m;
}

/// A star-shaped, liver-like blob (a wedge with a thick right lobe), in mm.
inline TriMesh liverLike(int n) {
  TriMesh m = icosphere(n);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const Eigen::Vector3d p = m.V.row(i);
    const double r = 1.0 + 0.30 * p.x() * p.y() - 0.18 * p.z() * p.z() + 0.12 * std::sin(3.0 * p.x()) + 0.1 * p.x();
    m.V.row(i) = (r * p).cwiseProduct(Eigen::Vector3d(90, 60, 45)).transpose();
  }
  return m;
}

inline TriMesh torus(int nu, int nv, double R = 2.0, double r = 0.7) {
  TriMesh m;
  m.V.resize(nu * nv, 3);
  m.F.resize(2 * nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      m.V.row(i * nv + j) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v);
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
      m.F.row(2 * (i * nv + j)) << a, b, c;
      m.F.row(2 * (i * nv + j) + 1) << a, c, d;
    }
  return m;
}

/// An icosphere with the faces around one vertex removed (one hole).
inline TriMesh openSphere(int n) {
  TriMesh m = icosphere(n);
  std::vector<int> keep;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (m.F(f, 0) != 0 && m.F(f, 1) != 0 && m.F(f, 2) != 0) keep.push_back(int(f));
  Faces F(Eigen::Index(keep.size()), 3);
  for (size_t k = 0; k < keep.size(); ++k) F.row(Eigen::Index(k)) = m.F.row(keep[k]);
  m.F = F;
  // vertex 0 is now unused: move the last vertex into its place
  const Eigen::Index last = m.V.rows() - 1;
  m.V.row(0) = m.V.row(last);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) == last) m.F(f, k) = 0;
  m.V.conservativeResize(last, 3);
  return m;
}

/// The six extreme vertices along the axes, lowest then highest per axis
/// (the same ids on rigid copies that keep the axes' order).
inline std::vector<int> axisExtremes(const TriMesh& m) {
  std::vector<int> lm;
  for (int a = 0; a < 3; ++a) {
    Eigen::Index lo, hi;
    m.V.col(a).minCoeff(&lo);
    m.V.col(a).maxCoeff(&hi);
    lm.push_back(int(lo));
    lm.push_back(int(hi));
  }
  return lm;
}

/// The liver-like blob twisted about its long axis (and stretched 1.1x along
/// it), so that its extreme points are other vertices than the original's:
/// the FLASH tests' target.
inline TriMesh twistedBlob(const TriMesh& m, double radiansPerMm) {
  TriMesh t = m;
  for (Eigen::Index i = 0; i < t.V.rows(); ++i) {
    const double x = t.V(i, 0), y = t.V(i, 1), z = t.V(i, 2), a = radiansPerMm * x;
    t.V.row(i) << 1.1 * x, std::cos(a) * y - std::sin(a) * z, std::sin(a) * y + std::cos(a) * z;
  }
  return t;
}

/// Vertices extreme along six fixed directions (the FLASH tests' "anatomical" landmarks).
inline std::vector<int> sixExtremes(const TriMesh& m) {
  const double dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0.5, 0.5, 0.7}, {-0.3, 0.4, -0.8}};
  std::vector<int> out;
  for (const auto& d : dirs) {
    Eigen::Index best;
    (m.V * Eigen::Vector3d(d[0], d[1], d[2]).normalized()).maxCoeff(&best);
    out.push_back(int(best));
  }
  return out;
}

/// A sphere whose easternmost vertex is pushed sideways past its neighbours:
/// the faces round it fold over each other (a pleat, as rebuilt liver
/// surfaces have them at sharp creases), their angles opposite the shared
/// edges sum beyond pi and the cotangent weights there turn negative, so the
/// conformal map needs its positive-weight retry.
inline TriMesh sphereWithPleat() {
  TriMesh m = icosphere(12);
  int v = 0;
  for (int i = 0; i < m.vertexCount(); ++i)
    if (m.V(i, 0) > m.V(v, 0)) v = i;
  m.V(v, 1) += 0.3;
  return m;
}

/// The rows `ids` of S, in that order (e.g. landmark targets on a sphere).
inline Matrix3Xr landmarkRows(const Matrix3Xr& S, const std::vector<int>& ids) {
  Matrix3Xr out(Eigen::Index(ids.size()), 3);
  for (size_t i = 0; i < ids.size(); ++i) out.row(Eigen::Index(i)) = S.row(ids[i]);
  return out;
}

} // namespace hepatica::test
