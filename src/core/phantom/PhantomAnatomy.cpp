#include "phantom/PhantomAnatomy.h"

#include <algorithm>
#include <cmath>

#include "phantom/PhantomLayout.h"

namespace hepatica::phantom {

const char* organName(Organ o) {
  static const char* names[] = {"Background", "Liver", "Liver vessels", "Tumour", "Inferior vena cava", "Aorta",
                                "Portal vein", "Hepatic veins", "Gallbladder", "Stomach", "Spleen", "Kidneys",
                                "Pancreas", "Bowel", "Heart", "Lungs", "Bone", "Muscle", "Fat", "Skin"};
  const int i = int(o);
  return i >= 0 && i < int(Organ::Count) ? names[i] : "Unknown";
}

namespace {

constexpr double kInf = 1e5;

Box zColumn(double x0, double x1, double y0, double y1, double z0 = -kInf, double z1 = kInf) {
  return {{x0, y0, z0}, {x1, y1, z1}};
}

Box ellipsoidBox(const Vec3& c, const Vec3& r) { return Box::around(c, std::max({r[0], r[1], r[2]})); }

/// Builds the list; tissues are appended from the highest priority down.
class Builder {
public:
  explicit Builder(Anatomy& a) : a_(a) {}
  void add(const std::string& name, Organ organ, double hu, ImplicitPtr shape, const Box& box,
           LabelMode label = LabelMode::Outside, Organ outside = Organ::Background) {
    a_.tissues.push_back({name, organ, outside, hu, label, std::move(shape), box, nullptr});
  }
  Anatomy& anatomy() { return a_; }

private:
  Anatomy& a_;
};

// ---- body wall -------------------------------------------------------------

ImplicitPtr outlineShape(layout::Outline (*outline)(double)) {
  return makeFunction([outline](const Vec3& p) { return layout::outlineDistance(p[0], p[1], outline(p[2])); });
}

layout::Outline skinInner(double z) { return layout::bodyOutline(z).inset(2, 2, 2); }

void addBodyWall(Builder& b) {
  const Box all = zColumn(-160, 160, -120, 120);
  b.add("visceral fat", Organ::Fat, -95, outlineShape(&layout::muscleInner), all);
  b.add("abdominal wall muscle", Organ::Muscle, 50, outlineShape(&layout::fatInner), all);
  b.add("subcutaneous fat", Organ::Fat, -105, outlineShape(&skinInner), all);
  b.add("skin", Organ::Skin, 30, outlineShape(&layout::bodyOutline), all);
}

// ---- skeleton --------------------------------------------------------------

constexpr double kVertebraPeriod = 32.0, kVertebraHalfHeight = 12.0;

/// Distance to the vertebral slab nearest in z (bodies separated by discs).
double vertebralSlab(double z, double shrink) {
  const double zl = z - kVertebraPeriod * std::round(z / kVertebraPeriod);
  return std::abs(zl) - (kVertebraHalfHeight - shrink);
}

ImplicitPtr vertebralBody(double shrink) {
  return makeFunction([shrink](const Vec3& p) {
    return std::max(ellipseDistance(p[0], p[1] - 50, 23 - shrink, 17 - shrink), vertebralSlab(p[2], shrink));
  });
}

ImplicitPtr posteriorElements() {
  return makeFunction([](const Vec3& p) {
    const double arch = ellipseDistance(p[0], p[1] - 77, 18, 12);
    const double spinous = ellipseDistance(p[0], p[1] - 88, 4.5, 8);
    const double transverse = ellipseDistance(std::abs(p[0]) - 29, p[1] - 72, 14, 5);
    return std::max(std::min({arch, spinous, transverse}), vertebralSlab(p[2], 2.0));
  });
}

void addSpine(Builder& b) {
  b.add("spinal canal", Organ::Bone, 15,
        makeFunction([](const Vec3& p) { return ellipseDistance(p[0], p[1] - 76, 9, 8); }), zColumn(-10, 10, 67, 85));
  b.add("vertebral marrow", Organ::Bone, 220, vertebralBody(2.0), zColumn(-24, 24, 32, 68));
  b.add("vertebral cortex", Organ::Bone, 700, vertebralBody(0.0), zColumn(-24, 24, 32, 68));
  b.add("posterior elements", Organ::Bone, 450, posteriorElements(), zColumn(-44, 44, 64, 97));
  b.add("intervertebral disc", Organ::Bone, 90,
        makeFunction([](const Vec3& p) { return ellipseDistance(p[0], p[1] - 50, 22, 16); }), zColumn(-24, 24, 32, 68));
}

// Ribs run in the wall, sloping down from the back to the front.
constexpr double kRibPeriod = 30.0, kRibDrop = 100.0, kRibLowest = -130.0, kRibHighest = 260.0;

double ribDistance(const Vec3& p, double radial, double height) {
  const layout::Outline o = layout::bodyOutline(p[2]).inset(26, 28, 24);
  const double r = std::hypot(p[0], p[1]);
  if (r < 1e-6) return 1e3;
  const double c = p[0] / r, s = p[1] / r, b = p[1] < 0 ? o.bAnt : o.bPost;
  const double dr = r - 1.0 / std::sqrt(c * c / (o.a * o.a) + s * s / (b * b));
  if (std::abs(dr) > radial + 8.0) return std::abs(dr) - radial; // cheap exit far from the cage
  const double zr = p[2] + kRibDrop * 0.5 * (1 - s);             // z of the rib's posterior end
  const double idx = std::clamp(std::round((zr - kRibLowest) / kRibPeriod), 0.0,
                                std::floor((kRibHighest - kRibLowest) / kRibPeriod));
  const double dz = zr - (kRibLowest + idx * kRibPeriod);
  // Gaps: the spine at the back, the costal cartilages in front (wider for the low, floating ribs).
  const double frontGap = idx < 3 ? 85.0 : 48.0;
  const double gap = p[1] < 0 ? frontGap - std::abs(p[0]) : 30.0 - std::abs(p[0]);
  return std::max(ellipseDistance(dr, dz, radial, height), gap);
}

void addRibs(Builder& b) {
  const Box cage = zColumn(-160, 160, -120, 120, kRibLowest - kRibDrop - 10, kRibHighest + 10);
  b.add("rib marrow", Organ::Bone, 220, makeFunction([](const Vec3& p) { return ribDistance(p, 2.5, 5.5); }), cage);
  b.add("rib cortex", Organ::Bone, 700, makeFunction([](const Vec3& p) { return ribDistance(p, 4.0, 7.0); }), cage);
}

// ---- thorax ----------------------------------------------------------------

ImplicitPtr aboveDome(double offset) {
  return makeFunction([offset](const Vec3& p) { return -layout::belowDome(p, offset); });
}

ImplicitPtr heartShape() {
  return makeIntersection({makeEllipsoid({14, -18, 92}, {56, 44, 50}, rotationZYX(-30, 0, 0)), aboveDome(0.0)});
}

void addHeart(Builder& b) {
  const Box box = ellipsoidBox({14, -18, 92}, {60, 60, 60});
  b.add("blood pool", Organ::Heart, 55, makeOffset(heartShape(), -9.0), box);
  b.add("myocardium", Organ::Heart, 45, heartShape(), box);
  b.add("epicardial fat", Organ::Fat, -90, makeOffset(heartShape(), 3.0), box.inflated(4));
}

void addThoraxCavity(Builder& b) {
  const ImplicitPtr cavity = makeFunction(&layout::cavityDistance);
  const Box box = zColumn(-160, 160, -120, 120, -40, kInf);
  b.add("lungs", Organ::Lung, -850, makeIntersection({cavity, aboveDome(0.0)}), box);
  b.add("diaphragm", Organ::Muscle, 55, makeIntersection({cavity, aboveDome(layout::kDiaphragmThickness)}), box);
}

// ---- abdomen ---------------------------------------------------------------

void addVessels(Builder& b, double ivcX, double ivcY, double ivcTop) {
  b.add("inferior vena cava", Organ::VenaCava, 165, makeFunction([=](const Vec3& p) {
          return std::max(ellipseDistance(p[0] - ivcX, p[1] - ivcY, 13, 10), p[2] - ivcTop);
        }), zColumn(ivcX - 14, ivcX + 14, ivcY - 11, ivcY + 11, -kInf, ivcTop + 1));
  b.add("aorta", Organ::Aorta, 160,
        makeFunction([](const Vec3& p) { return std::hypot(p[0] - 14, p[1] - 24) - 11; }), zColumn(2, 26, 12, 36));
}

/// The organ grown across the fat gap to the liver where they are less than
/// `reach` mm apart (the neck {d_organ + d_liver < reach}): neighbours
/// pressed against the liver without a separating fat plane, as in patients.
ImplicitPtr pressedAgainstLiver(ImplicitPtr organ, std::shared_ptr<const LiverModel> liver, double reach) {
  return makeFunction([organ, liver, reach](const Vec3& p) {
    const double d = organ->eval(p);
    if (d > reach) return d - reach; // the neck lies within `reach` of the organ
    // A sum of two distances changes up to twice as fast: halve it.
    const double grown = std::min(d, std::max(0.5 * (d + liver->eval(p) - reach), d - reach));
    return std::max({grown, layout::cavityDistance(p) + 1.0, layout::belowDome(p, layout::kDiaphragmThickness)});
  });
}

/// Abdominal organs stay under the diaphragm muscle.
ImplicitPtr belowDiaphragm() {
  return makeFunction([](const Vec3& p) { return layout::belowDome(p, layout::kDiaphragmThickness); });
}

void addStomach(Builder& b) {
  const ImplicitPtr stomach = makeIntersection(
      {makeSmoothUnion({makeEllipsoid({58, 14, 24}, {30, 30, 28}),
                        makeEllipsoid({46, -20, -4}, {30, 28, 40}, rotationZYX(0, -20, 15)),
                        makeEllipsoid({14, -44, -38}, {32, 20, 20}, rotationZYX(20, 0, 0))},
                       20.0),
       belowDiaphragm()});
  const Box box = zColumn(-25, 100, -75, 50, -65, 75);
  // The wall stays between the lumen and the liver where the liver dents the stomach.
  auto liver = b.anatomy().liver;
  const ImplicitPtr inner = makeOffset(stomach, -4.0);
  const ImplicitPtr lumen = makeFunction([inner, liver](const Vec3& p) {
    return std::max(inner->eval(p), 5.0 - liver->eval(p));
  });
  // Supine patient: gas rises to the anterior (negative y) part of the lumen.
  b.add("stomach gas", Organ::Stomach, -1000, makeIntersection({lumen, makeHalfSpace({0, 1, 0}, -32)}), box);
  b.add("stomach content", Organ::Stomach, 25, lumen, box);
  b.add("stomach wall", Organ::Stomach, 72, pressedAgainstLiver(stomach, b.anatomy().liver, 12.0), box.inflated(12));
}

void addColon(Builder& b) {
  const std::vector<Vec3> path{{-96, 4, -320}, {-94, 0, -105}, {-74, -42, -88}, {58, -54, -100},
                               {94, 2, -62}, {96, 10, -320}};
  std::vector<ImplicitPtr> tubes;
  for (size_t i = 0; i + 1 < path.size(); ++i) tubes.push_back(makeCone(path[i], path[i + 1], 17, 17));
  const ImplicitPtr colon = makeSmoothUnion(tubes, 8.0);
  const Box box = zColumn(-120, 120, -80, 35, -kInf, -40);
  const ImplicitPtr lumen = makeOffset(colon, -3.5);
  // Gas in the anterior half of the transverse colon (supine); stool elsewhere.
  b.add("colon gas", Organ::Colon, -950, makeIntersection({lumen, makeHalfSpace({0, 1, 0}, -46)}), box);
  b.add("colon content", Organ::Colon, -20, lumen, box);
  b.add("colon wall", Organ::Colon, 40, colon, box);
}

/// Small-bowel loops filling the lower anterior abdomen: random walks of
/// tubes with an enhancing wall and fluid, some with a gas bubble.
void addSmallBowel(Builder& b, uint64_t seed) {
  std::mt19937_64 rng(mixSeed(seed, 501));
  auto u = [](std::mt19937_64& r) { return uniform(r, -1.0, 1.0); };
  for (int loop = 0; loop < 9; ++loop) {
    Vec3 p{55 * u(rng), -40 + 25 * u(rng), -115 + 55 * u(rng)};
    Vec3 dir = normalized({u(rng), 0.3 * u(rng), u(rng)});
    const double r = 11.0 + 2.0 * u(rng);
    std::vector<ImplicitPtr> tubes;
    Box box{p, p};
    for (int seg = 0; seg < 6; ++seg) {
      dir = normalized(add(dir, {0.9 * u(rng), 0.4 * u(rng), 0.9 * u(rng)}));
      Vec3 q = add(p, mul(dir, 24.0));
      // Stay in the lower abdomen, in front of the retroperitoneum.
      q = {std::clamp(q[0], -80.0, 80.0), std::clamp(q[1], -75.0, 5.0), std::clamp(q[2], -170.0, -50.0)};
      tubes.push_back(makeCone(p, q, r, r));
      box = box.merged({q, q});
      p = q;
    }
    const ImplicitPtr bowel =
        makeIntersection({makeSmoothUnion(tubes, 6.0), makeOffset(makeFunction(&layout::cavityDistance), -3.0)});
    box = box.inflated(r + 1);
    const ImplicitPtr lumen = makeOffset(bowel, -2.5);
    if (loop % 3 == 0) // gas rises to the anterior side
      b.add("bowel gas", Organ::Colon, -950, makeIntersection({lumen, makeHalfSpace({0, 1, 0}, box.lo[1] + r)}), box);
    b.add("bowel content", Organ::Colon, 15, lumen, box);
    b.add("bowel wall", Organ::Colon, 45, bowel, box);
  }
}

void addRetroperitoneum(Builder& b) {
  const Vec3 rk{-68, 42, -92}, lk{68, 40, -72}, kr{26, 20, 52};
  const ImplicitPtr right = makeEllipsoid(rk, kr, rotationZYX(-20, 10, 0));
  const ImplicitPtr left = makeEllipsoid(lk, kr, rotationZYX(20, -10, 0));
  const Box kBox = ellipsoidBox(rk, kr).merged(ellipsoidBox(lk, kr));
  b.add("renal medulla", Organ::Kidney, 120, makeOffset(makeUnion({right, left}), -7.0), kBox);
  b.add("renal cortex", Organ::Kidney, 155, makeUnion({right, left}), kBox);
  b.add("pancreas", Organ::Pancreas, 95,
        makeTaperedEllipsoid({28, 10, -42}, {50, 13, 16}, 0.35, rotationZYX(-22, 10, 0)),
        ellipsoidBox({28, 10, -42}, {52, 52, 52}));
  const ImplicitPtr psoas = makeUnion({makeEllipsoid({-36, 46, -230}, {15, 15, 180}),
                                       makeEllipsoid({36, 46, -230}, {15, 15, 180})});
  b.add("psoas", Organ::Muscle, 50, psoas, zColumn(-52, 52, 30, 62, -411, -49));
  const ImplicitPtr paraspinal = makeFunction([](const Vec3& p) {
    return ellipseDistance(std::abs(p[0]) - 34, p[1] - 80, 24, 14);
  });
  b.add("paraspinal muscles", Organ::Muscle, 50, paraspinal, zColumn(-60, 60, 64, 96));
}

/// The lateral tip of the left lobe: the liver node farthest to the patient's
/// left with some thickness, in the upper abdomen.
Vec3 leftLobeTip(const LiverModel& liver) {
  const Lattice& l = liver.sdf;
  const auto& n = l.dims();
  Vec3 best{0, -20, 30};
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = n[0] - 1; i >= 0; --i) {
        const Vec3 p = l.position(i, j, k);
        if (p[0] <= best[0]) break;
        if (p[1] < 15 && p[2] > -10 && l.values()[(size_t(k) * n[1] + j) * n[0] + i] < -4.0f) best = p;
      }
  return best;
}

void addSpleen(Builder& b) {
  // Posterolateral under the left dome; placed so that its anterior pole
  // meets the left lobe's tip (they touch in the image, a hard case).
  const Vec3 tip = leftLobeTip(*b.anatomy().liver);
  const double angle = -25.0, s = std::sin(-angle * M_PI / 180), co = std::cos(-angle * M_PI / 180);
  const Vec3 r{22, 50, 44};
  const Vec3 c{std::min(tip[0] + s * (r[1] - 10), 88.0), tip[1] + co * (r[1] - 10), tip[2] - 12};
  const ImplicitPtr spleen = makeIntersection({makeEllipsoid(c, r, rotationZYX(angle, 0, 0)),
                                               makeOffset(makeFunction(&layout::cavityDistance), -1.0),
                                               belowDiaphragm()});
  b.add("spleen", Organ::Spleen, 108, pressedAgainstLiver(spleen, b.anatomy().liver, 20.0),
        ellipsoidBox(c, r).inflated(20));
}

// ---- liver -----------------------------------------------------------------

/// The IVC runs along the liver's posterior surface, a third embedded in it.
Vec3 placeVenaCava(const LiverModel& liver) {
  const double x = -22;
  double yBack = -1e9;
  for (double z : {-20.0, 0.0, 20.0, 40.0})
    for (double y = 70; y > -40; y -= 0.5)
      if (liver.eval({x, y, z}) < 0) {
        yBack = std::max(yBack, y);
        break;
      }
  const double y = yBack > -1e8 ? std::min(yBack + 3.0, 34.0) : 30.0;
  return {x, y, layout::domeHeight(x, y) + 18.0};
}

std::shared_ptr<Lattice> inhomogeneity(const LiverModel& liver, uint64_t seed, double amplitude) {
  std::mt19937_64 rng(mixSeed(seed, 301));
  // Peak ~ 2x RMS, so RMS = amplitude / 2 gives the documented +-amplitude.
  const FourierNoise noise(rng, 7, 45.0, 130.0, amplitude / 2.0);
  auto field = std::make_shared<Lattice>(liver.box.inflated(6.0), 4.0);
  field->outsideValue = 0.0;
  field->fill([&](const Vec3& p) { return noise(p); });
  return field;
}

std::vector<Tumour> placeTumours(const LiverModel& liver, const AnatomyOptions& o) {
  std::mt19937_64 rng(mixSeed(o.seed, 401));
  auto u = [](std::mt19937_64& r) { return uniform(r); };
  std::vector<Tumour> out;
  for (int attempt = 0; attempt < 4000 && int(out.size()) < o.tumourCount; ++attempt) {
    const double r = 8.0 + 12.0 * u(rng);
    Vec3 c;
    for (int a = 0; a < 3; ++a) c[a] = liver.box.lo[a] + (liver.box.hi[a] - liver.box.lo[a]) * u(rng);
    if (liver.eval(c) > -(r + 10.0)) continue;
    bool apart = true;
    for (auto& t : out) apart = apart && norm(sub(t.centre, c)) > t.radius + r + 12.0;
    if (apart) out.push_back({c, r, o.tumourHU + 16.0 * (u(rng) - 0.5)});
  }
  return out;
}

void addTumours(Builder& b, const std::vector<Tumour>& tumours, uint64_t seed) {
  std::mt19937_64 rng(mixSeed(seed, 402));
  for (const Tumour& t : tumours) {
    // Lobulated outline: a sphere displaced by small-scale noise.
    auto lobes = std::make_shared<FourierNoise>(rng, 6, 10.0, 25.0, 0.08 * t.radius);
    const Vec3 c = t.centre;
    const double r = t.radius;
    if (r > 14.0)
      b.add("tumour necrosis", Organ::Tumour, t.hu - 25.0, makeFunction([=](const Vec3& p) {
              return norm(sub(p, c)) - 0.4 * r + (*lobes)(p);
            }), Box::around(c, r), LabelMode::InheritLiver, Organ::Tumour);
    b.add("tumour", Organ::Tumour, t.hu, makeFunction([=](const Vec3& p) { return norm(sub(p, c)) - r + (*lobes)(p); }),
          Box::around(c, 1.3 * r + 2.0), LabelMode::InheritLiver, Organ::Tumour);
  }
}

void addLiverVessels(Builder& b) {
  const auto& vessels = b.anatomy().vessels;
  const double cap = 4.0;
  auto portal = std::make_shared<VesselField>(vessels, VesselKind::Portal, cap);
  auto hepatic = std::make_shared<VesselField>(vessels, VesselKind::Hepatic, cap);
  if (!hepatic->empty())
    b.add("hepatic veins", Organ::LiverVessel, 185, hepatic, hepatic->box(), LabelMode::InheritLiver,
          Organ::HepaticVein);
  if (!portal->empty())
    b.add("portal veins", Organ::LiverVessel, 195, portal, portal->box(), LabelMode::InheritLiver, Organ::PortalVein);
}

void addGallbladder(Builder& b) {
  const Vec3 c{-40, -44, -48}, r{15, 15, 34};
  b.add("gallbladder", Organ::Gallbladder, 12, makeEllipsoid(c, r, rotationZYX(0, 25, -20)), ellipsoidBox(c, r));
}

void addLiver(Builder& b, const AnatomyOptions& o) {
  Anatomy& a = b.anatomy();
  auto liver = a.liver;
  b.add("liver", Organ::Liver, o.liverHU, makeFunction([liver](const Vec3& p) { return liver->eval(p); }),
        liver->box, LabelMode::Liver);
  a.liverIndex = int(a.tissues.size()) - 1;
  a.tissues.back().field = inhomogeneity(*liver, o.seed, o.liverInhomogeneityHU);
}

} // namespace

Anatomy buildAnatomy(const AnatomyOptions& o) {
  Anatomy a;
  a.liver = std::make_shared<const LiverModel>(o.liverMesh ? makeMeshLiver(o.liverMesh) : makeProceduralLiver(o.seed));
  const Vec3 ivc = placeVenaCava(*a.liver);
  const Vec3 confluence{ivc[0], ivc[1] - 4, layout::domeHeight(ivc[0], ivc[1]) - 14};
  const Vec3& h = a.liver->hilum;
  a.vessels = growVesselTrees(*a.liver, {{h[0] + 22, h[1] + 14, h[2] - 48}, confluence}, o.seed);
  a.tumours = placeTumours(*a.liver, o);

  Builder b(a);
  addTumours(b, a.tumours, o.seed);
  addVessels(b, ivc[0], ivc[1], ivc[2]);
  addSpine(b); // above the liver: a fitted mesh liver must not cover the vertebrae
  addLiverVessels(b);
  if (!o.liverMesh) addGallbladder(b);
  addLiver(b, o);
  addSpleen(b); // dents the stomach's fundus rather than the reverse
  addStomach(b);
  addColon(b);
  addRetroperitoneum(b);
  addSmallBowel(b, o.seed);
  addHeart(b);
  addRibs(b);
  addThoraxCavity(b);
  addBodyWall(b);
  return a;
}

std::array<std::vector<SeedCandidate>, 2> liverSeedCandidates(const Anatomy& a, const Box& region) {
  const LiverModel& liver = *a.liver;
  // The label boundary is the liver surface plus every non-liver tissue
  // drawn over it; vessels and tumours must be avoided too.
  auto score = [&](const Vec3& p) {
    double c = -liver.eval(p);
    for (int t = 0; t < a.liverIndex && c > 0; ++t) {
      const Tissue& s = a.tissues[t];
      if (!s.box.inflated(30).contains(p)) continue;
      const double d = s.shape->eval(p);
      // Vessel fields saturate at 4 mm: being 4 mm off a vessel wall is enough.
      c = std::min(c, s.organ == Organ::LiverVessel ? (d >= 4.0 ? 1e9 : -1.0) : d);
    }
    return c;
  };
  const Box& lb = liver.box;
  std::array<std::vector<SeedCandidate>, 2> out;
  for (int lobe = 0; lobe < 2; ++lobe) {
    Box r{{std::max(lb.lo[0], region.lo[0]), std::max(lb.lo[1], region.lo[1]), std::max(lb.lo[2], region.lo[2])},
          {std::min(lb.hi[0], region.hi[0]), std::min(lb.hi[1], region.hi[1]), std::min(lb.hi[2], region.hi[2])}};
    if (lobe == 0) r.hi[0] = std::min(r.hi[0], -45.0); // right lobe: patient's right
    else r.lo[0] = std::max(r.lo[0], 15.0);            // left lobe: left of the midline
    auto& list = out[lobe];
    for (double z = r.lo[2]; z <= r.hi[2]; z += 3.0)
      for (double y = r.lo[1]; y <= r.hi[1]; y += 3.0)
        for (double x = r.lo[0]; x <= r.hi[0]; x += 3.0) {
          const Vec3 p{x, y, z};
          if (liver.eval(p) > -10.0) continue;
          const double s = score(p);
          if (s > 10.0) list.push_back({p, s});
        }
    std::stable_sort(list.begin(), list.end(),
                     [](const SeedCandidate& u, const SeedCandidate& v) { return u.clearance > v.clearance; });
    if (list.size() > 64) list.resize(64);
  }
  return out;
}

} // namespace hepatica::phantom
