#include "phantom/Implicit.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hepatica::phantom {

Box Box::merged(const Box& o) const {
  Box b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::min(lo[a], o.lo[a]);
    b.hi[a] = std::max(hi[a], o.hi[a]);
  }
  return b;
}

double Box::distance(const Vec3& p) const {
  double s = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({lo[a] - p[a], 0.0, p[a] - hi[a]});
    s += d * d;
  }
  return std::sqrt(s);
}

double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return n > 0 ? mul(a, 1.0 / n) : Vec3{1, 0, 0};
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec3 matVec(const Mat3& m, const Vec3& v) {
  return {dot(m[0], v), dot(m[1], v), dot(m[2], v)};
}

Mat3 rotationZYX(double zDeg, double yDeg, double xDeg) {
  const double d = M_PI / 180.0;
  const double cz = std::cos(zDeg * d), sz = std::sin(zDeg * d);
  const double cy = std::cos(yDeg * d), sy = std::sin(yDeg * d);
  const double cx = std::cos(xDeg * d), sx = std::sin(xDeg * d);
  const Mat3 rz{{{cz, -sz, 0}, {sz, cz, 0}, {0, 0, 1}}};
  const Mat3 ry{{{cy, 0, sy}, {0, 1, 0}, {-sy, 0, cy}}};
  const Mat3 rx{{{1, 0, 0}, {0, cx, -sx}, {0, sx, cx}}};
  auto mm = [](const Mat3& a, const Mat3& b) {
    Mat3 r{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
    return r;
  };
  // World->local is the transpose of the local->world rotation Rz*Ry*Rx.
  const Mat3 r = mm(mm(rz, ry), rx);
  Mat3 t{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = r[j][i];
  return t;
}

double smoothMin(double a, double b, double k) {
  if (k <= 0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

double ellipsoidDistance(const Vec3& q, const Vec3& r) {
  const double k0 = std::sqrt(q[0] * q[0] / (r[0] * r[0]) + q[1] * q[1] / (r[1] * r[1]) + q[2] * q[2] / (r[2] * r[2]));
  const double k1 = std::sqrt(q[0] * q[0] / (r[0] * r[0] * r[0] * r[0]) + q[1] * q[1] / (r[1] * r[1] * r[1] * r[1]) +
                              q[2] * q[2] / (r[2] * r[2] * r[2] * r[2]));
  const double rmin = std::min({r[0], r[1], r[2]});
  if (k1 < 1e-12) return -rmin;
  // The bound collapses towards the centre; never report less than the
  // inscribed sphere's depth there.
  return std::max(k0 * (k0 - 1.0) / k1, (k0 - 1.0) * rmin);
}

double ellipseDistance(double x, double y, double rx, double ry) {
  const double k0 = std::sqrt(x * x / (rx * rx) + y * y / (ry * ry));
  const double k1 = std::sqrt(x * x / (rx * rx * rx * rx) + y * y / (ry * ry * ry * ry));
  const double rmin = std::min(rx, ry);
  if (k1 < 1e-12) return -rmin;
  return std::max(k0 * (k0 - 1.0) / k1, (k0 - 1.0) * rmin);
}

double tubeDistance(const Vec3& p, const Vec3& a, const Vec3& b, double ra, double rb) {
  const Vec3 ab = sub(b, a), ap = sub(p, a);
  const double l2 = dot(ab, ab);
  const double t = l2 > 0 ? std::clamp(dot(ap, ab) / l2, 0.0, 1.0) : 0.0;
  const Vec3 c = add(a, mul(ab, t));
  return norm(sub(p, c)) - (ra + t * (rb - ra));
}

namespace {

struct Ellipsoid final : Implicit {
  Vec3 c, r;
  Mat3 rot;
  double eval(const Vec3& p) const override { return ellipsoidDistance(matVec(rot, sub(p, c)), r); }
};

struct TaperedEllipsoid final : Implicit {
  Vec3 c, r;
  double taper;
  Mat3 rot;
  double eval(const Vec3& p) const override {
    const Vec3 q = matVec(rot, sub(p, c));
    const double u = std::clamp(q[0] / r[0], -1.0, 1.0);
    const double f = 1.0 - taper * 0.5 * (u + 1.0);
    return ellipsoidDistance(q, {r[0], r[1] * f, r[2] * f});
  }
};

struct Cone final : Implicit {
  Vec3 a, b;
  double ra, rb;
  double eval(const Vec3& p) const override { return tubeDistance(p, a, b, ra, rb); }
};

struct SmoothUnion final : Implicit {
  std::vector<ImplicitPtr> parts;
  double k;
  double eval(const Vec3& p) const override {
    double d = parts[0]->eval(p);
    for (size_t i = 1; i < parts.size(); ++i) d = smoothMin(d, parts[i]->eval(p), k);
    return d;
  }
};

struct Intersection final : Implicit {
  std::vector<ImplicitPtr> parts;
  double eval(const Vec3& p) const override {
    double d = -std::numeric_limits<double>::max();
    for (auto& s : parts) d = std::max(d, s->eval(p));
    return d;
  }
};

struct Difference final : Implicit {
  ImplicitPtr a, b;
  double eval(const Vec3& p) const override { return std::max(a->eval(p), -b->eval(p)); }
};

struct Offset final : Implicit {
  ImplicitPtr a;
  double delta;
  double eval(const Vec3& p) const override { return a->eval(p) - delta; }
};

struct HalfSpace final : Implicit {
  Vec3 n;
  double d;
  double eval(const Vec3& p) const override { return dot(n, p) - d; }
};

struct Function final : Implicit {
  std::function<double(const Vec3&)> f;
  double eval(const Vec3& p) const override { return f(p); }
};

} // namespace

ImplicitPtr makeEllipsoid(const Vec3& centre, const Vec3& radii, const Mat3& rotation) {
  auto e = std::make_shared<Ellipsoid>();
  e->c = centre, e->r = radii, e->rot = rotation;
  return e;
}

ImplicitPtr makeTaperedEllipsoid(const Vec3& centre, const Vec3& radii, double taper, const Mat3& rotation) {
  auto e = std::make_shared<TaperedEllipsoid>();
  e->c = centre, e->r = radii, e->taper = taper, e->rot = rotation;
  return e;
}

ImplicitPtr makeCone(const Vec3& a, const Vec3& b, double ra, double rb) {
  auto c = std::make_shared<Cone>();
  c->a = a, c->b = b, c->ra = ra, c->rb = rb;
  return c;
}

ImplicitPtr makeSmoothUnion(std::vector<ImplicitPtr> parts, double k) {
  auto u = std::make_shared<SmoothUnion>();
  u->parts = std::move(parts), u->k = k;
  return u;
}

ImplicitPtr makeUnion(std::vector<ImplicitPtr> parts) { return makeSmoothUnion(std::move(parts), 0.0); }

ImplicitPtr makeIntersection(std::vector<ImplicitPtr> parts) {
  auto i = std::make_shared<Intersection>();
  i->parts = std::move(parts);
  return i;
}

ImplicitPtr makeDifference(ImplicitPtr a, ImplicitPtr b) {
  auto d = std::make_shared<Difference>();
  d->a = std::move(a), d->b = std::move(b);
  return d;
}

ImplicitPtr makeOffset(ImplicitPtr a, double delta) {
  auto o = std::make_shared<Offset>();
  o->a = std::move(a), o->delta = delta;
  return o;
}

ImplicitPtr makeHalfSpace(const Vec3& n, double d) {
  auto h = std::make_shared<HalfSpace>();
  const double l = norm(n);
  h->n = mul(n, 1.0 / l), h->d = d / l;
  return h;
}

ImplicitPtr makeFunction(std::function<double(const Vec3&)> f) {
  auto g = std::make_shared<Function>();
  g->f = std::move(f);
  return g;
}

FourierNoise::FourierNoise(std::mt19937_64& rng, int count, double minWavelength, double maxWavelength, double rms) {
  auto u = [](std::mt19937_64& r) { return uniform(r); };
  // Each wave has RMS amp/sqrt(2); equal amplitudes give the requested total RMS.
  const double amp = count > 0 ? rms * std::sqrt(2.0 / count) : 0.0;
  for (int i = 0; i < count; ++i) {
    const double z = 2 * u(rng) - 1, phi = 2 * M_PI * u(rng);
    const double s = std::sqrt(1 - z * z);
    const double lambda = minWavelength + (maxWavelength - minWavelength) * u(rng);
    const double kmag = 2 * M_PI / lambda;
    waves_.push_back({{kmag * s * std::cos(phi), kmag * s * std::sin(phi), kmag * z}, 2 * M_PI * u(rng), amp});
  }
}

double FourierNoise::operator()(const Vec3& p) const {
  double s = 0;
  for (auto& w : waves_) s += w.amp * std::sin(dot(w.k, p) + w.phase);
  return s;
}

Lattice::Lattice(const Box& box, double spacing) : box_(box), h_(spacing) {
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(2, int(std::ceil((box.hi[a] - box.lo[a]) / spacing)) + 1);
    box_.hi[a] = box_.lo[a] + (dims_[a] - 1) * spacing;
  }
  v_.assign(size_t(dims_[0]) * dims_[1] * dims_[2], 0.0f);
}

void Lattice::fill(const std::function<double(const Vec3&)>& f) {
  const int nx = dims_[0], ny = dims_[1], nz = dims_[2];
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) v_[(size_t(k) * ny + j) * nx + i] = float(f(position(i, j, k)));
}

double Lattice::sample(const Vec3& p) const {
  if (!box_.contains(p)) return outsideValue + box_.distance(p);
  double f[3];
  int i[3];
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - box_.lo[a]) / h_;
    i[a] = std::min(int(u), dims_[a] - 2);
    f[a] = u - i[a];
  }
  const size_t sx = 1, sy = size_t(dims_[0]), sz = sy * dims_[1];
  const float* c = v_.data() + i[2] * sz + i[1] * sy + i[0];
  const double c00 = c[0] + f[0] * (c[sx] - c[0]);
  const double c10 = c[sy] + f[0] * (c[sy + sx] - c[sy]);
  const double c01 = c[sz] + f[0] * (c[sz + sx] - c[sz]);
  const double c11 = c[sz + sy] + f[0] * (c[sz + sy + sx] - c[sz + sy]);
  const double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
  return c0 + f[2] * (c1 - c0);
}

namespace {

// Felzenszwalb & Huttenlocher's 1D squared distance transform of f (in
// place). "Infinity" is a large finite value so that lines without any
// feature simply stay large.
void edt1D(float* f, int n, size_t stride, std::vector<float>& d, std::vector<int>& v, std::vector<float>& z,
           std::vector<float>& g) {
  for (int q = 0; q < n; ++q) g[q] = f[q * stride];
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<float>::max();
  z[1] = std::numeric_limits<float>::max();
  for (int q = 1; q < n; ++q) {
    float s;
    while (true) {
      const int p = v[k];
      s = ((g[q] + float(q) * q) - (g[p] + float(p) * p)) / (2.0f * (q - p));
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) { // k == 0 and the new parabola dominates everywhere
      v[0] = q;
      z[1] = std::numeric_limits<float>::max();
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<float>::max();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const float dq = float(q - v[k]);
    d[q] = dq * dq + g[v[k]];
  }
  for (int q = 0; q < n; ++q) f[q * stride] = d[q];
}

void squaredEDT(std::vector<float>& f, const std::array<int, 3>& n) {
  const size_t strides[3] = {1, size_t(n[0]), size_t(n[0]) * n[1]};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
#pragma omp parallel
    {
      const int len = n[axis];
      std::vector<float> d(len), z(len + 1), g(len);
      std::vector<int> v(len);
#pragma omp for schedule(static)
      for (int j2 = 0; j2 < n[a2]; ++j2)
        for (int j1 = 0; j1 < n[a1]; ++j1)
          edt1D(f.data() + j1 * strides[a1] + j2 * strides[a2], len, strides[axis], d, v, z, g);
    }
  }
}

} // namespace

void signedDistanceFromMask(const std::vector<uint8_t>& inside, Lattice& out) {
  const auto n = out.dims();
  const size_t total = size_t(n[0]) * n[1] * n[2];
  std::vector<float> toIn(total), toOut(total);
  for (size_t i = 0; i < total; ++i) {
    toIn[i] = inside[i] ? 0.0f : 1e20f;
    toOut[i] = inside[i] ? 1e20f : 0.0f;
  }
  squaredEDT(toIn, n);
  squaredEDT(toOut, n);
  const double h = out.spacing();
  auto& v = out.values();
  for (size_t i = 0; i < total; ++i) {
    if (inside[i]) v[i] = float(-(std::sqrt(std::min(toOut[i], 1e12f)) - 0.5) * h);
    else v[i] = float((std::sqrt(std::min(toIn[i], 1e12f)) - 0.5) * h);
  }
}

uint64_t mixSeed(uint64_t seed, uint64_t stream) {
  // splitmix64 finaliser over a combination of both words.
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

} // namespace hepatica::phantom
