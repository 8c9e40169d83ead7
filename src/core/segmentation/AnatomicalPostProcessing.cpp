#include "segmentation/AnatomicalPostProcessing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "segmentation/MaskBox.h"

namespace hepatica {

namespace {
constexpr double kPi = 3.14159265358979323846;

cv::Mat sliceView(Mask& m, int z) { return cv::Mat(m.ny, m.nx, CV_8U, m.slice(z)); }

// Object-side angle (degrees, 0-360) at vertex i of a polygon with the given orientation.
double objectSideAngle(const std::vector<cv::Point>& poly, size_t i, bool ccw) {
  const size_t n = poly.size();
  const cv::Point2d a = poly[(i + n - 1) % n], b = poly[i], c = poly[(i + 1) % n];
  const cv::Point2d u = a - b, v = c - b;
  double ang = std::atan2(u.x * v.y - u.y * v.x, u.x * v.x + u.y * v.y) * 180.0 / kPi; // from u to v
  if (ang < 0) ang += 360.0;
  // With a positive shoelace area the object lies on the left of the travel
  // direction, i.e. clockwise from (prev - b) to (next - b).
  return ccw ? 360.0 - ang : ang;
}

double shoelace(const std::vector<cv::Point>& poly) {
  double a = 0;
  for (size_t i = 0, n = poly.size(); i < n; ++i) {
    const cv::Point &p = poly[i], &q = poly[(i + 1) % n];
    a += double(p.x) * q.y - double(q.x) * p.y;
  }
  return 0.5 * a;
}
} // namespace

double interSliceThreshold(const PostProcessingParameters& p, double d) {
  return std::clamp(p.overlapBase - p.overlapPerMM * (d - 1.0), 0.05, 0.95);
}

namespace {
struct NeckCandidate {
  double eps;
  int i, j;
};

// Every pair of eq. 12 below T_b that passes the candidate rules, best
// (smallest eps) first; the side cut off may hold at most `maxFraction` of the area.
std::vector<NeckCandidate> neckCandidates(const std::vector<cv::Point>& poly, const PostProcessingParameters& p,
                                          double maxFraction) {
  std::vector<NeckCandidate> out;
  const size_t n = poly.size();
  if (n < 4) return out;
  const bool ccw = shoelace(poly) > 0;
  std::vector<double> arc(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) arc[i + 1] = arc[i] + cv::norm(poly[(i + 1) % n] - poly[i]);
  const double perimeter = arc[n];
  // Prefix sums of the shoelace terms give the area of either side of a chord in O(1).
  std::vector<double> cross(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const cv::Point &a = poly[i], &b = poly[(i + 1) % n];
    cross[i + 1] = cross[i] + double(a.x) * b.y - double(b.x) * a.y;
  }
  const double total = std::fabs(0.5 * cross[n]);
  std::vector<size_t> cand;
  for (size_t i = 0; i < n; ++i) {
    const double a = objectSideAngle(poly, i, ccw);
    if (a < p.outerAngleDeg) continue;
    if (p.concavityMarginDeg >= 0 && a <= 180.0 + p.concavityMarginDeg) continue;
    cand.push_back(i);
  }
  for (size_t a = 0; a < cand.size(); ++a)
    for (size_t b = a + 1; b < cand.size(); ++b) {
      const size_t i = cand[a], j = cand[b];
      const double along = arc[j] - arc[i];
      const double shorter = std::min(along, perimeter - along);
      if (shorter < p.minArcPixels) continue;
      const double eps = cv::norm(poly[i] - poly[j]) / shorter;
      if (eps >= p.bottleneckRatio) continue;
      const double chord = double(poly[j].x) * poly[i].y - double(poly[i].x) * poly[j].y;
      const double sideA = std::fabs(0.5 * (cross[j] - cross[i] + chord));
      if (std::min(sideA, total - sideA) > maxFraction * total) continue;
      // The neck chord must run through the object, not across a bay.
      const cv::Point2f mid((poly[i].x + poly[j].x) * 0.5f, (poly[i].y + poly[j].y) * 0.5f);
      if (cv::pointPolygonTest(poly, mid, false) < 0) continue;
      out.push_back({eps, int(i), int(j)});
    }
  std::stable_sort(out.begin(), out.end(), [](const NeckCandidate& u, const NeckCandidate& v) { return u.eps < v.eps; });
  return out;
}

bool findBottleneckCv(const std::vector<cv::Point>& poly, const PostProcessingParameters& p, int& bi, int& bj,
                      double* bestEps) {
  const auto c = neckCandidates(poly, p, p.maxNoduleFraction);
  if (c.empty()) return false;
  bi = c[0].i;
  bj = c[0].j;
  if (bestEps) *bestEps = c[0].eps;
  return true;
}
} // namespace

bool findBottleneck(const Polygon& poly, const PostProcessingParameters& p, int& i, int& j, double* eps) {
  std::vector<cv::Point> cvPoly;
  for (const auto& q : poly) cvPoly.emplace_back(q[0], q[1]);
  return findBottleneckCv(cvPoly, p, i, j, eps);
}

namespace {
// The two sides of the chord (i, j) of a polygon.
std::array<std::vector<cv::Point>, 2> chordSides(const std::vector<cv::Point>& poly, int i, int j) {
  if (i > j) std::swap(i, j);
  std::vector<cv::Point> a(poly.begin() + i, poly.begin() + j + 1);
  std::vector<cv::Point> b(poly.begin() + j, poly.end());
  b.insert(b.end(), poly.begin(), poly.begin() + i + 1);
  return {a, b};
}

// Fraction of the object pixels inside `side` that the previous slice's result also holds.
double overlapWithPrevious(const cv::Mat& comp, const std::vector<cv::Point>& side, const cv::Mat& previous) {
  cv::Mat m = cv::Mat::zeros(comp.size(), CV_8U);
  cv::fillPoly(m, std::vector<std::vector<cv::Point>>{side}, cv::Scalar(1));
  m &= comp;
  const int area = cv::countNonZero(m);
  if (area == 0) return 1.0;
  m &= previous;
  return double(cv::countNonZero(m)) / area;
}

// Which side of a neck to erase, or -1 for none. Without a previous slice:
// the smaller side (the paper). With one: the side the previous slice does
// not hold (new tissue beyond a neck is a neighbouring organ; a lobe that
// was liver one slice away stays liver, whatever its size).
// Median CT number of the object pixels of `side` within `disc` (NaN when
// fewer than 20 pixels).
double sideMedian(const cv::Mat& comp, const std::vector<cv::Point>& side, const cv::Mat& disc, const cv::Mat& ct) {
  cv::Mat m = cv::Mat::zeros(comp.size(), CV_8U);
  cv::fillPoly(m, std::vector<std::vector<cv::Point>>{side}, cv::Scalar(1));
  m &= comp;
  m &= disc;
  std::vector<float> v;
  for (int y = 0; y < m.rows; ++y) {
    const uint8_t* r = m.ptr<uint8_t>(y);
    const float* c = ct.ptr<float>(y);
    for (int x = 0; x < m.cols; ++x)
      if (r[x]) v.push_back(c[x]);
  }
  if (v.size() < 20) return std::nan("");
  auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Our addition: the two sides of a neck are the same tissue when their
// median CT numbers near the neck (a disc of sameTissueRadiusMM around the
// chord's middle) differ by less than sameTissueHU: a lobe, not a
// neighbouring organ of another CT number (spleen, IVC, stomach wall).
bool sameTissue(const cv::Mat& comp, const std::array<std::vector<cv::Point>, 2>& sides, cv::Point a, cv::Point b,
                const cv::Mat& ct, const PostProcessingParameters& p, double pixelMM) {
  cv::Mat disc = cv::Mat::zeros(comp.size(), CV_8U);
  const int r = std::max(3, int(std::lround(p.sameTissueRadiusMM / pixelMM)));
  cv::circle(disc, (a + b) / 2, r, cv::Scalar(1), cv::FILLED);
  const double m0 = sideMedian(comp, sides[0], disc, ct), m1 = sideMedian(comp, sides[1], disc, ct);
  return std::isfinite(m0) && std::isfinite(m1) && std::fabs(m0 - m1) < p.sameTissueHU;
}

int sideToErase(const cv::Mat& comp, const std::array<std::vector<cv::Point>, 2>& sides, const cv::Mat* previous,
                const cv::Mat* protect, const PostProcessingParameters& p) {
  int s = std::fabs(cv::contourArea(sides[0])) < std::fabs(cv::contourArea(sides[1])) ? 0 : 1;
  if (previous) {
    const double o0 = overlapWithPrevious(comp, sides[0], *previous);
    const double o1 = overlapWithPrevious(comp, sides[1], *previous);
    s = o0 < o1 ? 0 : 1;
    if (std::min(o0, o1) >= p.consistencyOverlap) return -1;
  }
  // A side with a seed is liver: it vetoes the cut (it never flips the side,
  // so a seed in a small lobe cannot make the main part go).
  if (protect) {
    // 1 = a seed: any pixel vetoes; 2 = the seeds' 3D region (organ
    // separation): vetoes when it holds most of the side.
    cv::Mat m = cv::Mat::zeros(comp.size(), CV_8U);
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{sides[size_t(s)]}, cv::Scalar(1));
    m &= comp;
    const int area = cv::countNonZero(m);
    const int seed = cv::countNonZero(m & (*protect == 1));
    const int region = cv::countNonZero(m & (*protect != 0));
    if (seed > 0 || (area > 0 && region > p.regionProtectFraction * area)) return -1;
  }
  return s;
}

// Erase the nodule polygon and the neck line, then keep the main part (the
// largest remaining piece, which also drops slivers the decimation left).
void eraseSide(cv::Mat& comp, const std::vector<cv::Point>& nodule, cv::Point a, cv::Point b, const cv::Mat* previous) {
  cv::fillPoly(comp, std::vector<std::vector<cv::Point>>{nodule}, cv::Scalar(0));
  const cv::Mat beforeLine = comp.clone();
  cv::line(comp, a, b, cv::Scalar(0), 2);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(comp, labels, stats, centroids, 8, CV_32S);
  int keep = 0;
  double best = -1;
  for (int l = 1; l < n; ++l) {
    // With a previous slice the piece it overlaps most is the liver, else the largest.
    double score = stats.at<int>(l, cv::CC_STAT_AREA);
    if (previous) score += 1e9 * cv::countNonZero((labels == l) & (*previous * 255));
    if (score > best) best = score, keep = l;
  }
  if (keep == 0) {
    comp.setTo(0);
    return;
  }
  cv::compare(labels, keep, comp, cv::CMP_EQ);
  // Give back the erased neck-line pixels that touch the kept part.
  cv::dilate(comp, comp, cv::Mat());
  comp &= beforeLine * 255;
  comp /= 255;
}

// One cut on one component's mask (CV_8U 0/1).
bool cutOnce(cv::Mat& comp, const PostProcessingParameters& p, const cv::Mat* previous, const cv::Mat* protect,
             const cv::Mat* ct, double pixelMM) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(comp.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return false;
  auto& c = *std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  std::vector<cv::Point> poly;
  cv::approxPolyDP(c, poly, p.approxEpsilonPixels, true);
  // With a previous slice any neck may be cut (the overlap decides the side),
  // so try the best few candidates instead of only the first.
  const auto cands = neckCandidates(poly, p, previous ? 0.5 : p.maxNoduleFraction);
  const size_t tries = previous ? std::min<size_t>(cands.size(), 12) : std::min<size_t>(cands.size(), 1);
  for (size_t k = 0; k < tries; ++k) {
    const auto sides = chordSides(poly, cands[k].i, cands[k].j);
    const int s = sideToErase(comp, sides, previous, protect, p);
    if (s < 0) continue;
    if (ct && p.sameTissueHU > 0 &&
        sameTissue(comp, sides, poly[size_t(cands[k].i)], poly[size_t(cands[k].j)], *ct, p, pixelMM))
      continue;
    eraseSide(comp, sides[size_t(s)], poly[size_t(cands[k].i)], poly[size_t(cands[k].j)], previous);
    return true;
  }
  return false;
}

int removeBottlenecksImpl(uint8_t* data, int nx, int ny, const PostProcessingParameters& p, const uint8_t* prev,
                          const uint8_t* prot, const float* ctSlice, double pixelMM) {
  cv::Mat slice(ny, nx, CV_8U, data);
  cv::Mat previous, protect, ct;
  if (ctSlice) ct = cv::Mat(ny, nx, CV_32F, const_cast<float*>(ctSlice));
  if (prev) previous = cv::Mat(ny, nx, CV_8U, const_cast<uint8_t*>(prev));
  if (prot) protect = cv::Mat(ny, nx, CV_8U, const_cast<uint8_t*>(prot));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(slice, labels, stats, centroids, 8, CV_32S);
  int cuts = 0;
  cv::Mat result = cv::Mat::zeros(slice.size(), CV_8U);
  for (int l = 1; l < n; ++l) {
    cv::Mat comp;
    cv::compare(labels, l, comp, cv::CMP_EQ);
    comp /= 255;
    // Small components cannot have a 60-pixel neck pair: skip the search.
    const double perimeterBound = 2.0 * (stats.at<int>(l, cv::CC_STAT_WIDTH) + stats.at<int>(l, cv::CC_STAT_HEIGHT));
    for (int k = 0; k < p.maxCutsPerContour && perimeterBound >= 2 * p.minArcPixels; ++k) {
      if (!cutOnce(comp, p, prev ? &previous : nullptr, prot ? &protect : nullptr, ctSlice ? &ct : nullptr, pixelMM))
        break;
      ++cuts;
    }
    result |= comp;
  }
  result.copyTo(slice);
  return cuts;
}
} // namespace

int removeBottlenecks(uint8_t* data, int nx, int ny, const PostProcessingParameters& p, const uint8_t* previous,
                      const uint8_t* protect, const float* ct, double pixelMM) {
  return removeBottlenecksImpl(data, nx, ny, p, previous, protect, ct, pixelMM);
}

void fillHolesSlice(uint8_t* data, int nx, int ny, double maxHolePixels, const float* ct, double openMinPixels,
                    double openAboveHU) {
  cv::Mat slice(ny, nx, CV_8U, data);
  const bool ivcRule = ct && openMinPixels > 0;
  if (maxHolePixels <= 0 && !ivcRule) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(slice.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    cv::drawContours(slice, contours, -1, cv::Scalar(1), cv::FILLED);
    return;
  }
  // Holes are the background components that do not touch the border.
  cv::Mat bg = 1 - slice, labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(bg, labels, stats, centroids, 4, CV_32S);
  std::vector<double> sum(size_t(n), 0.0);
  if (ivcRule)
    for (int y = 0; y < ny; ++y) {
      const int* l = labels.ptr<int>(y);
      for (int x = 0; x < nx; ++x) sum[size_t(l[x])] += ct[size_t(y) * nx + x];
    }
  std::vector<uint8_t> fill(size_t(n), 0);
  for (int l = 1; l < n; ++l) {
    const int x = stats.at<int>(l, cv::CC_STAT_LEFT), y = stats.at<int>(l, cv::CC_STAT_TOP);
    const int w = stats.at<int>(l, cv::CC_STAT_WIDTH), h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    const bool border = x == 0 || y == 0 || x + w == nx || y + h == ny;
    const bool small = maxHolePixels <= 0 || area <= maxHolePixels;
    const bool ivc = ivcRule && area >= openMinPixels && sum[size_t(l)] / area > openAboveHU;
    fill[size_t(l)] = !border && small && !ivc;
  }
  for (int y = 0; y < ny; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < nx; ++x)
      if (fill[size_t(l[x])]) data[size_t(y) * nx + x] = 1;
  }
}

namespace {
struct SliceComponents {
  cv::Mat labels;            // CV_32S, 0 = background
  std::vector<int> area;     // index = label
  std::vector<uint8_t> kept; // index = label
};

SliceComponents components(Mask& m, int z) {
  SliceComponents s;
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(sliceView(m, z), s.labels, stats, centroids, 8, CV_32S);
  s.area.resize(size_t(n));
  for (int l = 0; l < n; ++l) s.area[size_t(l)] = stats.at<int>(l, cv::CC_STAT_AREA);
  s.kept.assign(size_t(n), 0);
  return s;
}

// Marks the components of `cur` that overlap a kept one of `prev` by > ts.
void propagate(const SliceComponents& prev, SliceComponents& cur, double ts) {
  const size_t np = prev.area.size(), nc = cur.area.size();
  std::vector<int> overlap(np * nc, 0);
  const int total = cur.labels.rows * cur.labels.cols;
  const int* a = prev.labels.ptr<int>();
  const int* b = cur.labels.ptr<int>();
  for (int i = 0; i < total; ++i)
    if (a[i] > 0 && b[i] > 0) ++overlap[size_t(a[i]) * nc + size_t(b[i])];
  for (size_t j = 1; j < np; ++j) {
    if (!prev.kept[j]) continue;
    for (size_t k = 1; k < nc; ++k) {
      const int o = overlap[j * nc + k];
      if (o > 0 && o > ts * std::min(prev.area[j], cur.area[k])) cur.kept[k] = 1;
    }
  }
}

// ORs the kept components of slice z into `m` (walks add to each other's result).
void addKept(Mask& m, int z, const SliceComponents& s) {
  uint8_t* d = m.slice(z);
  const int* l = s.labels.ptr<int>();
  for (size_t i = 0; i < m.sliceSize(); ++i) d[i] |= s.kept[size_t(l[i])];
}
} // namespace

namespace {
// One walk of §2.6.2 from slice `start` (whose components `first` marks as
// kept) up and down, writing the kept voxels into `out`.
void interSliceWalk(const Mask& mask, int start, const SliceComponents& first, double ts, Mask& out) {
  addKept(out, start, first);
  for (int dir = -1; dir <= 1; dir += 2) {
    SliceComponents prev = first;
    for (int z = start + dir; z >= 0 && z < mask.nz; z += dir) {
      SliceComponents cur = components(const_cast<Mask&>(mask), z);
      propagate(prev, cur, ts);
      if (std::none_of(cur.kept.begin(), cur.kept.end(), [](uint8_t k) { return k; })) break;
      addKept(out, z, cur);
      prev = std::move(cur);
    }
  }
}
} // namespace

void interSliceConstraint(Mask& mask, const PostProcessingParameters& p, const std::vector<std::array<int, 3>>* seeds) {
  if (mask.nz == 0) return;
  std::vector<size_t> area(size_t(mask.nz), 0);
  for (int z = 0; z < mask.nz; ++z)
    area[size_t(z)] = size_t(std::count_if(mask.slice(z), mask.slice(z) + mask.sliceSize(), [](uint8_t v) { return v; }));
  const int start = int(std::max_element(area.begin(), area.end()) - area.begin());
  if (area[size_t(start)] == 0) return;
  const double ts = interSliceThreshold(p, mask.spacing[2]);
  Mask out(mask.nx, mask.ny, mask.nz, mask.spacing, 0);
  SliceComponents first = components(mask, start);
  std::fill(first.kept.begin() + 1, first.kept.end(), 1);
  interSliceWalk(mask, start, first, ts, out);
  // Our addition: a walk also starts at every seed, from the component that
  // holds it: a slice where the liver shrank below T_s (a cut, a tumour)
  // no longer drops everything beyond it on the seeds' side.
  // A walk's result grows with its start set, so a seed in a component some
  // walk already started from (the largest slice's, another seed's) adds nothing.
  std::vector<std::pair<int, int>> started;  // (slice, component label)
  if (seeds && p.interSliceFromSeeds)
    for (const auto& s : *seeds) {
      if (!mask.contains(s[0], s[1], s[2]) || !mask.at(s[0], s[1], s[2])) continue;
      SliceComponents c = components(mask, s[2]);
      const int label = c.labels.at<int>(s[1], s[0]);
      const std::pair<int, int> key{s[2], label};
      if (s[2] == start || std::find(started.begin(), started.end(), key) != started.end()) continue;
      started.push_back(key);
      c.kept[size_t(label)] = 1;
      interSliceWalk(mask, s[2], c, ts, out);
    }
  mask = std::move(out);
}

size_t keepLargestComponent(Mask& m) {
  m = largestComponentOf(m);
  return countNonZero(m);
}

double medianInMask(const Volume<float>& ct, const Mask& mask) {
  std::vector<float> v;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask.data[i]) v.push_back(ct.data[i]);
  if (v.empty()) return 0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

namespace {
// Discs of 3 pixels around the seeds, on their slices and on the slices
// within seedProtectionMM (where the mask holds the disc's centre).
Mask seedMask(const Mask& mask, const std::vector<std::array<int, 3>>* seeds, double protectMM) {
  Mask m(mask.nx, mask.ny, mask.nz, mask.spacing, 0);
  if (!seeds || protectMM < 0) return m;
  const int rz = std::max(0, int(std::floor(protectMM / mask.spacing[2])));
  for (const auto& s : *seeds)
    for (int z = std::max(0, s[2] - rz); z <= std::min(mask.nz - 1, s[2] + rz); ++z) {
      if (z != s[2] && !mask.at(s[0], s[1], z)) continue;
      for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx)
          if (dx * dx + dy * dy <= 9 && m.contains(s[0] + dx, s[1] + dy, z)) m.at(s[0] + dx, s[1] + dy, z) = 1;
    }
  return m;
}

bool hasAny(const uint8_t* d, size_t n) { return std::any_of(d, d + n, [](uint8_t v) { return v != 0; }); }

// The start of the consistent pass: the seed slice of largest area (its
// seeds decide the sides there), else the slice of largest area.
int consistencyStart(const Mask& mask, const Mask& seeds) {
  int start = -1, startSeed = -1;
  size_t best = 0, bestSeed = 0;
  for (int z = 0; z < mask.nz; ++z) {
    const size_t a = size_t(std::count(mask.slice(z), mask.slice(z) + mask.sliceSize(), uint8_t(1)));
    if (a > best) best = a, start = z;
    if (a > bestSeed && hasAny(seeds.slice(z), seeds.sliceSize())) bestSeed = a, startSeed = z;
  }
  return startSeed >= 0 ? startSeed : start;
}
} // namespace

void removeBottlenecksVolume(Mask& mask, const PostProcessingParameters& p, int threads,
                             const std::vector<std::array<int, 3>>* seeds, const Mask* liverRegion,
                             const Volume<float>* ct, Progress& progress) {
  const bool useCt = ct && ct->sameGrid(mask) && p.sameTissueHU > 0;
  auto cts = [&](int z) { return useCt ? ct->slice(z) : nullptr; };
  const double px = mask.spacing[0];
  Mask protect = seedMask(mask, seeds, p.seedProtectionMM);
  if (liverRegion && liverRegion->sameGrid(mask))
    for (size_t i = 0; i < protect.size(); ++i)
      if (!protect.data[i] && liverRegion->data[i]) protect.data[i] = 2;
  auto prot = [&](int z) { return hasAny(protect.slice(z), protect.sliceSize()) ? protect.slice(z) : nullptr; };
  ProgressCounter slices(progress, size_t(mask.nz), "bottlenecks");
  if (!p.sliceConsistency) {
    parallelFor(0, mask.nz, threads, [&](int z) {
      removeBottlenecks(mask.slice(z), mask.nx, mask.ny, p, nullptr, prot(z), cts(z), px);
      slices.done();
    });
    return;
  }
  const int start = consistencyStart(mask, protect);
  if (start < 0) return;
  removeBottlenecks(mask.slice(start), mask.nx, mask.ny, p, nullptr, prot(start), cts(start), px);
  // The two directions are independent: one thread each.
  parallelFor(0, 2, threads, [&](int dir) {
    const int step = dir == 0 ? -1 : 1;
    for (int z = start + step; z >= 0 && z < mask.nz; z += step) {
      removeBottlenecks(mask.slice(z), mask.nx, mask.ny, p, mask.slice(z - step), prot(z), cts(z), px);
      slices.done();
    }
  });
}

namespace {
// Restores, on slice z, the erased pieces that a neighbouring slice's liver
// covers by more than `t` of their area. Returns whether anything changed.
bool restoreSlice(Mask& mask, const Mask& erased, int z, double t) {
  cv::Mat piece(mask.ny, mask.nx, CV_8U, const_cast<uint8_t*>(erased.slice(z)));
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(piece, labels, stats, centroids, 8, CV_32S);
  if (n <= 1) return false;
  std::vector<int> covered(size_t(n), 0);
  const int* l = labels.ptr<int>();
  uint8_t* m = mask.slice(z);
  for (size_t i = 0; i < mask.sliceSize(); ++i) {
    if (!l[i] || m[i]) continue;
    const bool below = z > 0 && mask.slice(z - 1)[i], above = z + 1 < mask.nz && mask.slice(z + 1)[i];
    covered[size_t(l[i])] += below || above;
  }
  bool changed = false;
  for (size_t i = 0; i < mask.sliceSize(); ++i)
    if (l[i] && !m[i] && covered[size_t(l[i])] > t * stats.at<int>(l[i], cv::CC_STAT_AREA)) m[i] = 1, changed = true;
  return changed;
}
} // namespace

void restoreConsistentPieces(Mask& mask, const Mask& before, double t) {
  Mask erased = before;
  for (size_t i = 0; i < erased.size(); ++i) erased.data[i] = before.data[i] && !mask.data[i];
  // Sweeps up and down until stable: a lobe cut off on many slices comes back
  // slice by slice from the first slice that kept it.
  for (int pass = 0; pass < 2 * mask.nz; ++pass) {
    bool changed = false;
    for (int z = 0; z < mask.nz; ++z) changed |= restoreSlice(mask, erased, z, t);
    for (int z = mask.nz - 1; z >= 0; --z) changed |= restoreSlice(mask, erased, z, t);
    if (!changed) break;
  }
}

namespace {
// CT smoothed within the mask (normalised convolution: a Gaussian of sigmaMM
// in-plane over the mask eroded by one pixel, then over three slices), so
// the partial-volume border and the tissue outside do not pull the level.
// Voxels with too little mask weight around them get NaN. With `core`, the
// eroded mask (erodePx in-plane) is written there. Voxels whose CT number
// lies outside `window` weigh nothing (vessels, gas: not the tissue's level).
struct HUWindow {
  float lo = -std::numeric_limits<float>::infinity(), hi = std::numeric_limits<float>::infinity();
};

// The part of the grid smoothedInMask computes for the voxels of `object`:
// whole rows (OpenCV's filters then see the same rows as on the whole slice,
// so the values are the same to the bit) within the Gaussian's reach (OpenCV's
// float kernel: radius round(4 sigma)) and the erosion's, on the object's
// slices and one more on either side (the three-slice sum).
Box smoothingRows(const Box& object, const Mask& grid, double sigmaPx, int erodePx) {
  if (object.empty()) return Box{};
  const int reach = int(std::ceil(4 * sigmaPx)) + erodePx + 1;
  return Box{{0, std::max(0, object.lo[1] - reach), std::max(0, object.lo[2] - 1)},
             {grid.nx, std::min(grid.ny, object.hi[1] + reach), std::min(grid.nz, object.hi[2] + 1)}};
}

// Beyond those rows no mask weight reaches, so the result there is NaN as on the
// whole grid: only the rows are computed (the mask is small next to the VOI).
// With `around` (a box inside the mask's), only the values in that box are
// exact (NaN beyond its rows; `core` only there): the caller reads no others.
Volume<float> smoothedInMask(const Volume<float>& ct, const Mask& mask, double sigmaMM, int erodePx = 1,
                             Mask* core = nullptr, HUWindow window = {}, const Box* around = nullptr,
                             int threads = 1) {
  const double sigmaPx = std::max(0.5, sigmaMM / ct.spacing[0]);
  const Box rows = smoothingRows(around ? *around : nonzeroBox(mask, 0), mask, sigmaPx, erodePx);
  Volume<float> out(ct.nx, ct.ny, ct.nz, ct.spacing, std::nanf(""));
  if (core) *core = Mask(mask.nx, mask.ny, mask.nz, mask.spacing, 0);
  if (rows.empty()) return out;
  const int ny = rows.size(1), y0 = rows.lo[1], z0 = rows.lo[2];
  const size_t offset = size_t(y0) * ct.nx, n = size_t(ny) * ct.nx;
  Volume<float> num(ct.nx, ny, rows.size(2), ct.spacing, 0.f), den = num;
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * erodePx + 1, 2 * erodePx + 1});
  parallelFor(0, rows.size(2), threads, [&](int k) {
    const int z = z0 + k;
    cv::Mat m(ny, ct.nx, CV_8U, const_cast<uint8_t*>(mask.slice(z)) + offset), w;
    cv::erode(m, w, disc);
    if (core) std::copy(w.data, w.data + n, core->slice(z) + offset);
    w.convertTo(w, CV_32F);
    const cv::Mat c(ny, ct.nx, CV_32F, const_cast<float*>(ct.slice(z)) + offset);
    if (std::isfinite(window.lo) || std::isfinite(window.hi)) w.setTo(0.f, (c < window.lo) | (c > window.hi));
    cv::Mat nm(ny, ct.nx, CV_32F, num.slice(k)), d(ny, ct.nx, CV_32F, den.slice(k));
    cv::GaussianBlur(c.mul(w), nm, {0, 0}, sigmaPx);
    cv::GaussianBlur(w, d, {0, 0}, sigmaPx);
  });
  // The slices next to the rows' slices hold no mask weight there: they add nothing.
  parallelFor(0, rows.size(2), threads, [&](int k) {
    float* o = out.slice(z0 + k) + offset;
    const int q0 = std::max(0, k - 1), q1 = std::min(rows.size(2) - 1, k + 1);
    for (size_t i = 0; i < n; ++i) {
      double s = 0, d = 0;
      for (int q = q0; q <= q1; ++q) s += num.slice(q)[i], d += den.slice(q)[i];
      if (d > 0.1) o[i] = float(s / d);
    }
  });
  return out;
}

constexpr int kStep[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

// 6-connected flood over the voxels `allowed` accepts, from `start`; marks them in `reached`
// and returns them (the start first, then in the order reached).
template <class Allowed>
std::vector<size_t> flood(const Mask& grid, std::vector<size_t> start, Mask& reached, Allowed&& allowed) {
  for (size_t i : start) reached.data[i] = 1;
  std::vector<size_t> all = start;
  while (!start.empty()) {
    const size_t i = start.back();
    start.pop_back();
    const int x = int(i % grid.nx), y = int((i / grid.nx) % grid.ny), z = int(i / grid.sliceSize());
    for (const auto& d : kStep) {
      const int qx = x + d[0], qy = y + d[1], qz = z + d[2];
      if (!grid.contains(qx, qy, qz)) continue;
      const size_t j = grid.index(qx, qy, qz);
      if (!reached.data[j] && allowed(j)) reached.data[j] = 1, start.push_back(j), all.push_back(j);
    }
  }
  return all;
}

// Voxels of `within` (not in `from`) no farther than reachMM (6-connected
// paths inside `within`) from the voxels `from`. `dist` is scratch of the
// grid's size, all infinite; it is left so.
std::vector<size_t> voxelsWithin(const Mask& grid, const std::vector<size_t>& from, const Mask& within, double reachMM,
                                 std::vector<float>& dist) {
  std::vector<size_t> queue = from;
  for (size_t i : from) dist[i] = 0;
  const float step[3] = {float(grid.spacing[0]), float(grid.spacing[1]), float(grid.spacing[2])};
  std::vector<size_t> out;
  for (size_t h = 0; h < queue.size(); ++h) {
    const size_t i = queue[h];
    const int x = int(i % grid.nx), y = int((i / grid.nx) % grid.ny), z = int(i / grid.sliceSize());
    for (int k = 0; k < 6; ++k) {
      const int qx = x + kStep[k][0], qy = y + kStep[k][1], qz = z + kStep[k][2];
      if (!grid.contains(qx, qy, qz)) continue;
      const size_t j = grid.index(qx, qy, qz);
      const float nd = dist[i] + step[k / 2];
      if (!within.data[j] || nd >= dist[j] || nd > reachMM) continue;
      if (std::isinf(dist[j])) out.push_back(j);
      dist[j] = nd;
      queue.push_back(j);
    }
  }
  for (size_t i : from) dist[i] = std::numeric_limits<float>::infinity();
  for (size_t i : out) dist[i] = std::numeric_limits<float>::infinity();
  return out;
}

float medianOf(std::vector<float> v) {
  if (v.empty()) return std::nanf("");
  auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The median of a smoothed level over the voxels of `within` where it is
// defined (NaN where none is): the level of the tissue `within` holds.
float levelMedian(const Volume<float>& level, const Mask& within) {
  std::vector<float> v;
  for (size_t i = 0; i < within.size(); ++i)
    if (within.data[i] && !std::isnan(level.data[i])) v.push_back(level.data[i]);
  return medianOf(std::move(v));
}

// The 3D 6-connected components of `m` with at least minVoxels voxels.
std::vector<std::vector<size_t>> components3D(const Mask& m, size_t minVoxels) {
  Mask seen(m.nx, m.ny, m.nz, m.spacing, 0);
  std::vector<std::vector<size_t>> out;
  for (size_t s = 0; s < m.size(); ++s) {
    if (!m.data[s] || seen.data[s]) continue;
    std::vector<size_t> piece = flood(m, {s}, seen, [&](size_t j) { return m.data[j] != 0; });
    if (piece.size() >= minVoxels) out.push_back(std::move(piece));
  }
  return out;
}

} // namespace

Mask largestComponentOf(const Mask& m) {
  Mask out(m.nx, m.ny, m.nz, m.spacing, 0);
  const auto parts = components3D(m, 1);
  const auto largest =
      std::max_element(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
  if (largest != parts.end())
    for (size_t i : *largest) out.data[i] = 1;
  return out;
}

namespace {
// The class means of Otsu's two-class split of the values (0.25 HU bins).
void otsu(const std::vector<float>& v, double& lo, double& hi) {
  const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
  const int bins = std::max(2, int((*mx - *mn) / 0.25f) + 1);
  std::vector<double> h(size_t(bins), 0);
  for (float x : v) h[size_t(std::min(bins - 1, int((x - *mn) / 0.25f)))] += 1;
  double total = 0, sum = 0;
  for (int b = 0; b < bins; ++b) total += h[size_t(b)], sum += b * h[size_t(b)];
  double w0 = 0, s0 = 0, best = -1;
  for (int b = 0; b + 1 < bins; ++b) {
    w0 += h[size_t(b)], s0 += b * h[size_t(b)];
    if (w0 == 0 || w0 == total) continue;
    const double m0 = s0 / w0, m1 = (sum - s0) / (total - w0);
    const double between = w0 * (total - w0) * (m0 - m1) * (m0 - m1);
    if (between > best) best = between, lo = m0, hi = m1;
  }
  lo = *mn + 0.25 * (lo + 0.5), hi = *mn + 0.25 * (hi + 0.5);
}
} // namespace

namespace {
// A voxel's coordinate along a patient axis (mm, up to a constant); `axis`
// holds that axis' component of each voxel axis (a row of the direction matrix).
double patientCoordinate(const Mask& m, size_t i, const PatientAxis& axis) {
  const double index[3] = {double(i % m.nx), double((i / m.nx) % m.ny), double(i / m.sliceSize())};
  return axis[0] * m.spacing[0] * index[0] + axis[1] * m.spacing[1] * index[1] + axis[2] * m.spacing[2] * index[2];
}

// The kept liver's extent on a patient axis: the 1st to 99th percentile of its
// voxels' coordinates, so a stray rim does not stretch it (lo = hi = 0 with
// fewer than two voxels). Measured once per mask: each percentile is a pass
// over all the kept voxels.
struct Extent {
  double lo = 0, hi = 0;
};
Extent keptExtent(const Mask& mask, const PatientAxis& axis) {
  std::vector<float> kept;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask.data[i]) kept.push_back(float(patientCoordinate(mask, i, axis)));
  if (kept.size() < 2) return {};
  auto at = [&](double q) {
    auto it = kept.begin() + std::ptrdiff_t(q * double(kept.size() - 1));
    std::nth_element(kept.begin(), it, kept.end());
    return double(*it);
  };
  const double lo = at(0.01);
  return {lo, at(0.99)};
}

// Where a piece's centroid lies along the kept liver's extent on a patient
// axis: 0 = the low end (right, anterior), 1 = the high end (left, posterior).
double positionAlong(const Mask& m, const std::vector<size_t>& piece, const Extent& kept, const PatientAxis& axis) {
  if (kept.hi <= kept.lo) return 0;
  double sum = 0;
  for (size_t i : piece) sum += patientCoordinate(m, i, axis);
  return (sum / double(piece.size()) - kept.lo) / (kept.hi - kept.lo);
}

// The 6-connected parts (at least minVoxels) of the kept voxels brighter than
// `above` whose left position (as positionAlong) is at least minPosition: an
// organ the cuts never reached, where no neck was found on any slice.
std::vector<std::vector<size_t>> brightLeftCores(const Mask& mask, const Volume<float>& level, float above,
                                                 const Extent& keptLeft, const LeftAxis& left, double minPosition,
                                                 size_t minVoxels) {
  const double lo = keptLeft.lo, hi = keptLeft.hi;
  if (hi <= lo) return {};
  const double from = lo + minPosition * (hi - lo);
  Mask bright(mask.nx, mask.ny, mask.nz, mask.spacing, 0);
  for (size_t i = 0; i < mask.size(); ++i)
    bright.data[i] = mask.data[i] && level.data[i] > above && patientCoordinate(mask, i, left) >= from;
  return components3D(bright, std::max<size_t>(1, minVoxels));
}
} // namespace

void reassessCutPieces(Mask& mask, const Mask& before, const Volume<float>& ct, const PostProcessingParameters& p,
                       const LeftAxis& left, const PosteriorAxis& posterior, int threads) {
  if (p.pieceContrastHU <= 0 || p.pieceReachMM <= 0 || !ct.sameGrid(mask) || !before.sameGrid(mask)) return;
  Mask erased = before;
  for (size_t i = 0; i < erased.size(); ++i) erased.data[i] = before.data[i] && !mask.data[i];
  const double voxelMM3 = mask.spacing[0] * mask.spacing[1] * mask.spacing[2];
  auto pieces = components3D(erased, size_t(std::max(1.0, std::ceil(p.pieceMinVolumeMM3 / voxelMM3))));
  const bool cores = p.leftCoreMinVolumeMM3 > 0 && p.pieceMinLeftPosition > 0;
  if (pieces.empty() && !cores) return;
  // Each side smoothed on its own: the level of a kept voxel does not see the
  // cut-off organ next to it, nor the reverse.
  HUWindow window;
  if (p.pieceWindowHU > 0) {
    const float raw = float(medianInMask(ct, mask));
    window = {raw - float(p.pieceWindowHU), raw + float(p.pieceWindowHU)};
  }
  Volume<float> level = smoothedInMask(ct, mask, p.pieceSmoothingMM, 1, nullptr, window, nullptr, threads);
  const float liver = levelMedian(level, mask);
  if (std::isnan(liver)) return;
  {
    const Volume<float> cut = smoothedInMask(ct, erased, p.pieceSmoothingMM, 1, nullptr, window, nullptr, threads);
    for (size_t i = 0; i < level.size(); ++i)
      if (erased.data[i]) level.data[i] = cut.data[i];
  }
  Extent keptLeft, keptPosterior;
  if (p.pieceMinLeftPosition > 0) keptLeft = keptExtent(mask, left);
  if (cores && p.leftCoreMinPosteriorPosition > 0) keptPosterior = keptExtent(mask, posterior);
  if (cores) {
    auto more = brightLeftCores(mask, level, liver + float(p.pieceContrastHU), keptLeft, left, p.pieceMinLeftPosition,
                                size_t(std::ceil(p.leftCoreMinVolumeMM3 / voxelMM3)));
    pieces.insert(pieces.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  }
  Mask drop(mask.nx, mask.ny, mask.nz, mask.spacing, 0), zone = drop, reached = drop;
  std::vector<float> dist(mask.size(), std::numeric_limits<float>::infinity());
  for (const auto& piece : pieces) {
    std::vector<float> v;
    for (size_t i : piece)
      if (!std::isnan(level.data[i])) v.push_back(level.data[i]);
    if (v.size() < 2) continue;
    // Both Otsu classes of the piece brighter than the liver by more than t:
    // an organ through and through. A lobe pressed onto an organ gives a class
    // near (or, with its partial-volume border, below) the liver's level;
    // darker organs are left alone, as the liver holds darker parts of its own
    // (tumours, its border) that a darker level would take with it.
    double lo = 0, hi = 0;
    otsu(v, lo, hi);
    if (lo - liver <= p.pieceContrastHU) continue;
    // An organ is homogeneous; liver tissue brightened by its vessels is not.
    if (p.pieceMaxSpreadHU > 0 && hi - lo > p.pieceMaxSpreadHU) continue;
    if (p.pieceMinLeftPosition > 0 && positionAlong(mask, piece, keptLeft, left) < p.pieceMinLeftPosition) continue;
    const bool core = mask.data[piece.front()] != 0;
    // The spleen lies posterior-lateral of the left lobe's tip; a bright part
    // of the anterior left lobe (real CT: its tip) is liver.
    if (core && p.leftCoreMinPosteriorPosition > 0 &&
        positionAlong(mask, piece, keptPosterior, posterior) < p.leftCoreMinPosteriorPosition)
      continue;
    if (core && p.leftCoreEdgeHU > 0) {
      // An organ ends in a step; the liver's own slow brightening does not.
      std::vector<float> ring;
      for (size_t i : voxelsWithin(mask, piece, mask, p.leftCoreRingMM, dist))
        if (!std::isnan(level.data[i])) ring.push_back(level.data[i]);
      if (ring.empty() || medianOf(v) - medianOf(std::move(ring)) < p.leftCoreEdgeHU) continue;
    }
    // The kept voxels within reach that continue it nearer its level than the liver's.
    const float mid = float(0.5 * (hi + liver));
    for (size_t i : piece) zone.data[i] = 1;
    const std::vector<size_t> near = voxelsWithin(mask, piece, mask, p.pieceReachMM, dist);
    for (size_t i : near) zone.data[i] = 1;
    std::vector<size_t> start;
    for (size_t i : piece)
      if (level.data[i] > mid) start.push_back(i);
    flood(mask, start, reached, [&](size_t j) { return zone.data[j] && level.data[j] > mid; });
    for (size_t i : near)
      if (reached.data[i]) drop.data[i] = 1;
    for (size_t i : piece)  // a kept core (leftCoreMinVolumeMM3) goes with what it reached
      if (reached.data[i]) drop.data[i] = 1;
    for (size_t i : piece) zone.data[i] = 0, reached.data[i] = 0;
    for (size_t i : near) zone.data[i] = 0, reached.data[i] = 0;
  }
  for (size_t i = 0; i < mask.size(); ++i)
    if (drop.data[i]) mask.data[i] = 0;
}

namespace {
// The box (voxel indices) around a set of pieces.
Box boxOf(const Mask& grid, const std::vector<std::vector<size_t>>& pieces) {
  Box b{{grid.nx, grid.ny, grid.nz}, {0, 0, 0}};
  for (const auto& piece : pieces)
    for (size_t i : piece) {
      const int v[3] = {int(i % grid.nx), int((i / grid.nx) % grid.ny), int(i / grid.sliceSize())};
      for (int a = 0; a < 3; ++a) b.lo[a] = std::min(b.lo[a], v[a]), b.hi[a] = std::max(b.hi[a], v[a] + 1);
    }
  return b;
}
} // namespace

Mask erasedOrganPieces(const Mask& cut, const Mask& kept, const Volume<float>& ct, const PostProcessingParameters& p,
                       const LeftAxis& left, const PosteriorAxis& posterior, int threads) {
  Mask organ;
  if (p.guardOrganHU <= 0 || !ct.sameGrid(kept) || !cut.sameGrid(kept)) return organ;
  Mask erased = cut;
  for (size_t i = 0; i < erased.size(); ++i) erased.data[i] = cut.data[i] && !kept.data[i];
  const double voxelMM3 = kept.spacing[0] * kept.spacing[1] * kept.spacing[2];
  const auto pieces = components3D(erased, size_t(std::max(1.0, std::ceil(p.pieceMinVolumeMM3 / voxelMM3))));
  if (pieces.empty()) return organ;
  // Each side smoothed on its own, as in reassessCutPieces.
  const Volume<float> keptLevel = smoothedInMask(ct, kept, p.pieceSmoothingMM, 1, nullptr, {}, nullptr, threads);
  const float liver = levelMedian(keptLevel, kept);
  if (std::isnan(liver)) return organ;
  // Only the pieces' levels are read: the erased slivers elsewhere need none.
  const Box around = boxOf(erased, pieces);
  const Volume<float> level = smoothedInMask(ct, erased, p.pieceSmoothingMM, 1, nullptr, {}, &around, threads);
  // The kept liver's extents only once a piece is bright enough to need them.
  std::optional<Extent> keptLeft, keptPosterior;
  organ = Mask(kept.nx, kept.ny, kept.nz, kept.spacing, 0);
  for (const auto& piece : pieces) {
    std::vector<float> v;
    for (size_t i : piece)
      if (!std::isnan(level.data[i])) v.push_back(level.data[i]);
    if (v.empty() || medianOf(std::move(v)) - liver <= p.guardOrganHU) continue;
    // The spleen lies at the left lobe's lateral, posterior end; a bright lobe
    // cut off near the hilum (real CT) or the anterior left lobe is liver.
    if (!keptLeft) keptLeft = keptExtent(kept, left);
    if (positionAlong(kept, piece, *keptLeft, left) < p.guardMinLeftPosition) continue;
    if (!keptPosterior) keptPosterior = keptExtent(kept, posterior);
    if (positionAlong(kept, piece, *keptPosterior, posterior) < p.guardMinPosteriorPosition) continue;
    for (size_t i : piece)
      organ.data[i] = p.guardVoxelHU <= 0 || level.data[i] - liver > p.guardVoxelHU;
  }
  return organ;
}

size_t keepOrganOut(Mask& mask, const Mask& organ) {
  if (!organ.sameGrid(mask)) return 0;
  size_t n = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (organ.data[i] && mask.data[i]) mask.data[i] = 0, ++n;
  return n;
}

namespace {
// Each rim voxel of a piece (in `todo`) takes the class (1 = back to the
// liver, 2 = stays out) of the nearest classified voxel: a breadth-first
// sweep over 6-neighbours inside the piece from the classified core.
void labelRim(const Mask& grid, std::vector<uint8_t>& cls, const std::vector<size_t>& seeds, const Mask& todo) {
  std::vector<size_t> queue = seeds;
  for (size_t h = 0; h < queue.size(); ++h) {
    const size_t i = queue[h];
    const int x = int(i % grid.nx), y = int((i / grid.nx) % grid.ny), z = int(i / grid.sliceSize());
    for (const auto& d : kStep) {
      const int qx = x + d[0], qy = y + d[1], qz = z + d[2];
      if (!grid.contains(qx, qy, qz)) continue;
      const size_t j = grid.index(qx, qy, qz);
      if (todo.data[j] && !cls[j]) cls[j] = cls[i], queue.push_back(j);
    }
  }
}

bool touches(const Mask& m, size_t i) {
  const int x = int(i % m.nx), y = int((i / m.nx) % m.ny), z = int(i / m.sliceSize());
  for (const auto& d : kStep)
    if (m.contains(x + d[0], y + d[1], z + d[2]) && m.at(x + d[0], y + d[1], z + d[2])) return true;
  return false;
}

// Median of the CT smoothed within the mask's core (eroded in-plane by
// erodePx): the level of the tissue, not of its partial-volume border.
float coreLevel(const Volume<float>& ct, const Mask& mask, const PostProcessingParameters& p, int erodePx) {
  Mask core;
  const Volume<float> level = smoothedInMask(ct, mask, p.splitPieceSmoothingMM, erodePx, &core);
  return levelMedian(level, core);
}

// The pieces of a box (`erased`, with `main` the kept liver and `other` the
// rest of the kept mask on the same box) split by level: returns 1 for the
// voxels that go back to the liver.
std::vector<uint8_t> liverSideOfPieces(const Volume<float>& ct, const Mask& erased, const Mask& main, const Mask& other,
                                       float liver, const PostProcessingParameters& p, size_t minVoxels) {
  const int erodePx = std::max(1, int(std::lround(p.splitPieceErodeMM / erased.spacing[0])));
  Mask core;
  const Volume<float> level = smoothedInMask(ct, erased, p.splitPieceSmoothingMM, erodePx, &core);
  // The core lies erodePx in-plane from the cut line: it starts next to the
  // liver within that distance (or on the slice above or below).
  Mask nearMain = main;
  {
    const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * erodePx + 3, 2 * erodePx + 3});
    for (int z = 0; z < main.nz; ++z)
      cv::dilate(cv::Mat(main.ny, main.nx, CV_8U, const_cast<uint8_t*>(main.slice(z))),
                 cv::Mat(main.ny, main.nx, CV_8U, nearMain.slice(z)), disc);
    for (int z = 0; z < main.nz; ++z)
      for (size_t i = 0; i < main.sliceSize(); ++i) {
        const bool below = z > 0 && main.slice(z - 1)[i], above = z + 1 < main.nz && main.slice(z + 1)[i];
        if (below || above) nearMain.slice(z)[i] = 1;
      }
  }
  std::vector<uint8_t> cls(erased.size(), 0);  // 1 liver side, 2 stays out
  Mask rim(erased.nx, erased.ny, erased.nz, erased.spacing, 0), reached = rim;
  for (const auto& piece : components3D(erased, minVoxels)) {
    size_t bright = 0, cores = 0;
    for (size_t i : piece) {
      cores += core.data[i];
      bright += core.data[i] && level.data[i] > liver + p.splitPieceHU;
      // Never next to what the cuts left of the organ: it must stay apart.
      if (touches(other, i)) cls[i] = 2;
    }
    if (bright < minVoxels) continue;  // no organ in it: the cut decided on tissue of one kind
    auto liverLike = [&](size_t i) {
      const float v = level.data[i];
      return core.data[i] && cls[i] != 2 && v <= liver + p.splitPieceHU && v >= liver - p.splitPieceLowHU;
    };
    std::vector<size_t> start;
    for (size_t i : piece)
      if (liverLike(i) && nearMain.data[i]) start.push_back(i);
    const std::vector<size_t> back = flood(erased, start, reached, liverLike);
    if (double(back.size()) < p.splitPieceMinFraction * double(cores)) {
      for (size_t i : back) reached.data[i] = 0;
      continue;
    }
    std::vector<size_t> classified;
    for (size_t i : piece) {
      if (reached.data[i]) cls[i] = 1, classified.push_back(i);
      else if (core.data[i] || cls[i] == 2) cls[i] = 2, classified.push_back(i);
      else rim.data[i] = 1;
    }
    labelRim(erased, cls, classified, rim);
    for (size_t i : piece) rim.data[i] = 0;
  }
  return cls;
}
} // namespace

void splitCutPieces(Mask& mask, const Mask& before, const Volume<float>& ct, const PostProcessingParameters& p) {
  if (p.splitPieceHU <= 0 || !ct.sameGrid(mask) || !before.sameGrid(mask)) return;
  Mask erased = before;
  for (size_t i = 0; i < erased.size(); ++i) erased.data[i] = before.data[i] && !mask.data[i];
  // Everything below works on the pieces' box (one voxel more for their
  // neighbours): the pieces are small next to the volume of interest.
  const Box box = nonzeroBox(erased, 1);
  if (box.empty()) return;
  const double voxelMM3 = mask.spacing[0] * mask.spacing[1] * mask.spacing[2];
  const size_t minVoxels = size_t(std::max(1.0, std::ceil(p.pieceMinVolumeMM3 / voxelMM3)));
  // The liver's level on the pieces' slices (the slices in between hold no piece).
  const Box slices{{0, 0, box.lo[2]}, {mask.nx, mask.ny, box.hi[2]}};
  const int erodePx = std::max(1, int(std::lround(p.splitPieceErodeMM / mask.spacing[0])));
  const float liver = coreLevel(crop(ct, slices), crop(mask, slices), p, erodePx);
  if (std::isnan(liver)) return;
  // Only the main kept component is the liver: what else the cuts left (the
  // organ on the slices without a neck) goes with the largest component later.
  const Mask mainFull = largestComponentOf(mask);
  Mask main = crop(mainFull, box), other = crop(mask, box);
  for (size_t i = 0; i < other.size(); ++i) other.data[i] = other.data[i] && !main.data[i];
  const std::vector<uint8_t> cls = liverSideOfPieces(crop(ct, box), crop(erased, box), main, other, liver, p, minVoxels);
  for (int z = 0; z < box.size(2); ++z)
    for (int y = 0; y < box.size(1); ++y)
      for (int x = 0; x < box.size(0); ++x)
        if (cls[main.index(x, y, z)] == 1) mask.at(box.lo[0] + x, box.lo[1] + y, box.lo[2] + z) = 1;
}

void fillHolesVolume(Mask& mask, const PostProcessingParameters& p, int threads, const Volume<float>* ct,
                     Progress& progress) {
  const double px = mask.spacing[0] * mask.spacing[1];
  const bool ivcRule = ct && p.openHoleMinAreaMM2 > 0;
  const double above = ivcRule ? medianInMask(*ct, mask) + p.openHoleContrastHU : 0;
  ProgressCounter slices(progress, size_t(mask.nz), "holes");
  parallelFor(0, mask.nz, threads, [&](int z) {
    fillHolesSlice(mask.slice(z), mask.nx, mask.ny, p.maxHoleAreaMM2 / px, ivcRule ? ct->slice(z) : nullptr,
                   p.openHoleMinAreaMM2 / px, above);
    slices.done();
  });
}

void eraseBrightInferiorParts(Mask& mask, const Volume<float>& ct, const PostProcessingParameters& p,
                              const PosteriorAxis& posterior, const SuperiorAxis& superior, int threads) {
  if (p.brightPartHU <= 0 || !ct.sameGrid(mask)) return;
  const Volume<float> level = smoothedInMask(ct, mask, p.pieceSmoothingMM, 1, nullptr, {}, nullptr, threads);
  const float liver = levelMedian(level, mask);
  if (std::isnan(liver)) return;
  Mask bright(mask.nx, mask.ny, mask.nz, mask.spacing, 0);
  const float above = liver + float(p.brightPartHU);
  for (size_t i = 0; i < mask.size(); ++i) bright.data[i] = mask.data[i] && level.data[i] > above;
  const double voxelMM3 = mask.spacing[0] * mask.spacing[1] * mask.spacing[2];
  const auto parts = components3D(bright, size_t(std::max(1.0, std::ceil(p.brightPartMinVolumeMM3 / voxelMM3))));
  if (parts.empty()) return;
  // The kidney lies below and behind the right lobe; the liver's own bright
  // parts (the portal and hepatic veins' trunks) lie at the hilum and above.
  const Extent keptSuperior = keptExtent(mask, superior), keptPosterior = keptExtent(mask, posterior);
  for (const auto& part : parts) {
    if (positionAlong(mask, part, keptSuperior, superior) > p.brightPartMaxSuperiorPosition) continue;
    if (positionAlong(mask, part, keptPosterior, posterior) < p.brightPartMinPosteriorPosition) continue;
    for (size_t i : part) mask.data[i] = 0;
  }
}

void anatomicalPostProcessing(Mask& mask, const PostProcessingParameters& p, int threads, const Volume<float>* ct,
                              const std::vector<std::array<int, 3>>* seeds, const Mask* liverRegion,
                              Progress& progress, const LeftAxis& left, const PosteriorAxis& posterior,
                              const SuperiorAxis& superior) {
  if (p.bottleneck) {
    const bool split = p.splitPieceHU > 0 && ct && ct->sameGrid(mask);
    const bool pieces = (p.pieceContrastHU > 0 || split) && ct && ct->sameGrid(mask);
    const Mask before = p.restoreOverlap > 0 || pieces ? mask : Mask();
    Progress sub = progress.sub(0.0, 0.6);
    removeBottlenecksVolume(mask, p, threads, seeds, liverRegion, ct, sub);
    if (p.restoreOverlap > 0) restoreConsistentPieces(mask, before, p.restoreOverlap);
    if (pieces) {
      progress.report(0.6, "cut-off pieces");
      if (split) splitCutPieces(mask, before, *ct, p);
      reassessCutPieces(mask, before, *ct, p, left, posterior, threads);
    }
  }
  if (ct) eraseBrightInferiorParts(mask, *ct, p, posterior, superior, threads);
  if (p.fillHoles) {
    Progress sub = progress.sub(0.6, 0.8);
    fillHolesVolume(mask, p, threads, ct, sub);
  }
  progress.report(0.8, "inter-slice constraint");
  if (p.interSlice) interSliceConstraint(mask, p, seeds);
  progress.report(0.9, "largest component");
  if (p.largestComponent) keepLargestComponent(mask);
  progress.report(1.0, "post-processing");
}

void reapplyAnatomicalConstraints(Mask& mask, const PostProcessingParameters& p, int threads, const Volume<float>* ct,
                                  Progress& progress) {
  PostProcessingParameters q = p;
  q.bottleneck = false;
  anatomicalPostProcessing(mask, q, threads, ct, nullptr, nullptr, progress);
}

} // namespace hepatica
