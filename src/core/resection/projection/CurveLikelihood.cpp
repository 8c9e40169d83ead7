#include "resection/projection/CurveLikelihood.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/IOCommon.h"
#include "resection/projection/CurveProjection.h"

namespace hepatica {

namespace {

using nlohmann::json;

/// Position channels: the coordinates in the liver's standardised LPS frame
/// and their squares, so that a linear model can express a band ("near the
/// middle from left to right") and not only a half-space.
void appendPositions(const TriMesh& mesh, ShapeFeatures& f) {
  const Eigen::Index n = mesh.V.rows(), c0 = f.values.cols();
  f.values.conservativeResize(n, c0 + 6);
  const char* axes[3] = {"L", "P", "S"};
  for (int a = 0; a < 3; ++a) {
    Eigen::VectorXd x = mesh.V.col(a);
    x.array() -= x.mean();
    const double sd = std::sqrt(x.squaredNorm() / double(std::max<Eigen::Index>(1, n)));
    if (sd > 0) x /= sd;
    f.values.col(c0 + a) = x;
    f.values.col(c0 + 3 + a) = x.array().square().matrix();
    f.names.push_back(std::string("position:") + axes[a]);
  }
  for (int a = 0; a < 3; ++a) f.names.push_back(std::string("position:") + axes[a] + "^2");
}

double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

double treeValue(const std::vector<CurveTreeNode>& tree, const Eigen::Ref<const Eigen::RowVectorXd>& x) {
  int k = 0;
  while (tree[size_t(k)].channel >= 0)
    k = x[tree[size_t(k)].channel] <= tree[size_t(k)].threshold ? tree[size_t(k)].left : tree[size_t(k)].right;
  return tree[size_t(k)].value;
}

double treeSum(const std::vector<std::vector<CurveTreeNode>>& trees, const Eigen::Ref<const Eigen::RowVectorXd>& x) {
  double z = 0;
  for (const auto& t : trees) z += treeValue(t, x);
  return z;
}

/// Newton on the weighted, ridge-penalised log-likelihood.
void fitLogistic(const Eigen::MatrixXd& features, const Eigen::VectorXd& Y, const Eigen::VectorXd& W,
                 const CurveTrainingOptions& o, CurveLikelihoodModel& m) {
  const Eigen::Index n = features.rows(), k = features.cols() + 1;
  Eigen::MatrixXd X(n, k);
  X << features, Eigen::VectorXd::Ones(n);
  const double lambda = o.ridge * W.sum();
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(k);
  for (int it = 0; it < o.iterations; ++it) {
    const Eigen::VectorXd p = (X * beta).unaryExpr([](double v) { return sigmoid(v); });
    Eigen::VectorXd grad = X.transpose() * (W.array() * (p - Y).array()).matrix();
    grad.head(k - 1) += lambda * beta.head(k - 1);
    const Eigen::VectorXd h = W.array() * p.array() * (1.0 - p.array());
    Eigen::MatrixXd H = X.transpose() * h.asDiagonal() * X;
    H.diagonal().head(k - 1).array() += lambda;
    H.diagonal().array() += 1e-12;
    const Eigen::VectorXd step = H.ldlt().solve(grad);
    beta -= step;
    if (step.norm() < 1e-9 * (1.0 + beta.norm())) break;
  }
  m.weights = beta.head(k - 1);
  m.bias = beta[k - 1];
}

/// The training samples binned per channel: thresholds at quantiles, so a split search is a pass over histograms.
struct Binned {
  std::vector<std::vector<double>> edges; // per channel, ascending: bin b holds values <= edges[b] (last: above all)
  Eigen::Matrix<uint8_t, Eigen::Dynamic, Eigen::Dynamic> bin; // samples x channels
};

Binned binSamples(const Eigen::MatrixXd& X, int bins) {
  Binned b;
  b.bin.resize(X.rows(), X.cols());
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    std::vector<double> v(X.col(c).data(), X.col(c).data() + X.rows());
    std::sort(v.begin(), v.end());
    std::vector<double> e;
    for (int q = 1; q < bins; ++q) {
      const double t = v[size_t(double(q) / bins * double(v.size() - 1))];
      if (e.empty() || t > e.back()) e.push_back(t);
    }
    for (Eigen::Index i = 0; i < X.rows(); ++i)
      b.bin(i, c) = uint8_t(std::lower_bound(e.begin(), e.end(), X(i, c)) - e.begin());
    b.edges.push_back(std::move(e));
  }
  return b;
}

/// One tree grown on the samples `idx` (second-order gain, leaf value -G/(H + lambda), shrunk), nodes appended.
int growNode(const Binned& b, const Eigen::VectorXd& g, const Eigen::VectorXd& h, std::vector<Eigen::Index> idx,
             int depth, double lambda, const CurveTrainingOptions& o, std::vector<CurveTreeNode>& tree,
             std::vector<double>& gain) {
  double G = 0, H = 0;
  for (Eigen::Index i : idx) G += g[i], H += h[i];
  const int self = int(tree.size());
  tree.push_back({});
  tree.back().value = -o.learningRate * G / (H + lambda);
  if (depth >= o.treeDepth) return self;
  const double parent = G * G / (H + lambda);
  double best = 1e-12 * (std::abs(parent) + 1);
  int bestChannel = -1, bestBin = -1;
  std::vector<double> hg, hh;
  for (Eigen::Index c = 0; c < b.bin.cols(); ++c) {
    const size_t nb = b.edges[size_t(c)].size() + 1;
    hg.assign(nb, 0.0), hh.assign(nb, 0.0);
    for (Eigen::Index i : idx) hg[b.bin(i, c)] += g[i], hh[b.bin(i, c)] += h[i];
    double gl = 0, hl = 0;
    for (size_t k = 0; k + 1 < nb; ++k) {
      gl += hg[k], hl += hh[k];
      const double gr = G - gl, hr = H - hl;
      if (hl < 1e-3 * H || hr < 1e-3 * H) continue; // a child of almost no weight would only fit noise
      const double d = gl * gl / (hl + lambda) + gr * gr / (hr + lambda) - parent;
      if (d > best) best = d, bestChannel = int(c), bestBin = int(k);
    }
  }
  if (bestChannel < 0) return self;
  std::vector<Eigen::Index> left, right;
  for (Eigen::Index i : idx) (b.bin(i, bestChannel) <= bestBin ? left : right).push_back(i);
  idx.clear();
  gain[size_t(bestChannel)] += best;
  const int l = growNode(b, g, h, std::move(left), depth + 1, lambda, o, tree, gain);
  const int r = growNode(b, g, h, std::move(right), depth + 1, lambda, o, tree, gain);
  tree[size_t(self)].channel = bestChannel;
  tree[size_t(self)].threshold = b.edges[size_t(bestChannel)][size_t(bestBin)];
  tree[size_t(self)].left = l, tree[size_t(self)].right = r;
  return self;
}

/// Gradient boosting with the logistic loss from a zero score (the classes are balanced per liver).
void boostTrees(const Eigen::MatrixXd& X, const Eigen::VectorXd& Y, const Eigen::VectorXd& W,
                const CurveTrainingOptions& o, CurveLikelihoodModel& m) {
  const Binned b = binSamples(X, o.bins);
  const double lambda = o.ridge * W.sum();
  std::vector<Eigen::Index> all(size_t(X.rows()));
  std::iota(all.begin(), all.end(), Eigen::Index(0));
  Eigen::VectorXd F = Eigen::VectorXd::Zero(X.rows());
  m.bias = 0;
  m.gainByChannel.assign(size_t(X.cols()), 0.0);
  for (int r = 0; r < o.boostedRounds; ++r) {
    const Eigen::VectorXd p = F.unaryExpr([](double v) { return sigmoid(v); });
    const Eigen::VectorXd g = W.array() * (p - Y).array();
    const Eigen::VectorXd h = (W.array() * p.array() * (1.0 - p.array())).max(1e-16);
    std::vector<CurveTreeNode> tree;
    growNode(b, g, h, all, 0, lambda, o, tree, m.gainByChannel);
    for (Eigen::Index i = 0; i < X.rows(); ++i) F[i] += treeValue(tree, X.row(i));
    m.trees.push_back(std::move(tree));
  }
}

} // namespace

ShapeFeatures curveFeatures(const TriMesh& mesh) {
  ShapeFeatures f = shapeFeatures(mesh, ShapeFeatureOptions{});
  appendPositions(mesh, f);
  return f;
}

ShapeFeatures withAnchorChannels(const ShapeFeatures& features, const TriMesh& mesh, const Vec3& anchor) {
  const Eigen::Index n = mesh.V.rows(), c0 = features.values.cols();
  if (features.values.rows() != n)
    throw std::invalid_argument("anchor channels: " + std::to_string(features.values.rows()) + " feature rows for " +
                                std::to_string(n) + " vertices");
  ShapeFeatures f = features;
  f.values.conservativeResize(n, c0 + 7);
  const char* axes[3] = {"L", "P", "S"};
  double meanSd = 0;
  for (int a = 0; a < 3; ++a) {
    const Eigen::VectorXd x = mesh.V.col(a);
    const double sd = std::sqrt((x.array() - x.mean()).square().sum() / double(std::max<Eigen::Index>(1, n)));
    meanSd += sd / 3;
    f.values.col(c0 + a) = (x.array() - anchor[size_t(a)]) / (sd > 0 ? sd : 1.0);
    f.values.col(c0 + 3 + a) = f.values.col(c0 + a).array().square().matrix();
  }
  for (Eigen::Index v = 0; v < n; ++v)
    f.values(v, c0 + 6) = (mesh.V.row(v) - Eigen::RowVector3d(anchor[0], anchor[1], anchor[2])).norm() /
                          (meanSd > 0 ? meanSd : 1.0);
  for (int a = 0; a < 3; ++a) f.names.push_back(std::string("anchor:") + axes[a]);
  for (int a = 0; a < 3; ++a) f.names.push_back(std::string("anchor:") + axes[a] + "^2");
  f.names.push_back("anchor:distance");
  return f;
}

std::vector<int> curveLabels(const TriMesh& mesh, const std::vector<Vec3>& curve, const CurveTrainingOptions& o) {
  if (curve.empty()) throw std::invalid_argument("curve labels: the curve has no points");
  std::vector<int> label(size_t(mesh.vertexCount()), -1);
  for (int v = 0; v < mesh.vertexCount(); ++v) {
    const double d = pointToPolyline(vertexPosition(mesh, v), curve);
    if (d <= o.positiveRadius) label[size_t(v)] = 1;
    else if (d <= o.corridorRadius) label[size_t(v)] = 0;
  }
  return label;
}

Eigen::VectorXd CurveLikelihoodModel::probability(const ShapeFeatures& features) const {
  if (features.names != channels)
    throw std::invalid_argument("curve likelihood '" + curve + "': the surface's feature channels differ from the model's");
  Eigen::VectorXd z = boosted() ? Eigen::VectorXd(features.values.rows()) : Eigen::VectorXd(features.values * weights);
  if (boosted())
    for (Eigen::Index v = 0; v < z.size(); ++v) z[v] = treeSum(trees, features.values.row(v));
  z.array() += bias;
  return z.unaryExpr([](double v) { return sigmoid(v); });
}

CurveLikelihoodModel trainCurveLikelihood(const std::string& curve, const std::vector<AnnotatedCurve>& livers,
                                          const std::vector<std::string>& exclude, const CurveTrainingOptions& o) {
  if (o.boostedRounds < 0 || o.treeDepth < 1 || o.treeDepth > 6 || !(o.learningRate > 0) || o.bins < 2 || o.bins > 256)
    throw std::invalid_argument("curve likelihood: boosted rounds >= 0, tree depth 1-6, learning rate > 0 and 2-256 "
                                "bins are needed");
  CurveLikelihoodModel m;
  m.curve = curve, m.training = o;
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> y, w;
  for (const AnnotatedCurve& l : livers) {
    if (std::find(exclude.begin(), exclude.end(), l.name) != exclude.end()) continue;
    if (!l.mesh) throw std::invalid_argument("curve likelihood: liver '" + l.name + "' has no surface");
    const auto features = l.features ? l.features : std::make_shared<const ShapeFeatures>(curveFeatures(*l.mesh));
    if (m.channels.empty()) m.channels = features->names;
    if (features->names != m.channels)
      throw std::invalid_argument("curve likelihood: liver '" + l.name + "' has other feature channels than the first");
    const std::vector<int> label = curveLabels(*l.mesh, l.curve, o);
    const auto pos = std::count(label.begin(), label.end(), 1), neg = std::count(label.begin(), label.end(), 0);
    if (pos == 0 || neg == 0)
      throw std::invalid_argument("curve likelihood: liver '" + l.name + "': no vertex within " +
                                  std::to_string(o.positiveRadius) + " mm of its " + curve + (pos ? " corridor" : ""));
    for (size_t v = 0; v < label.size(); ++v) {
      if (label[v] < 0) continue;
      rows.push_back(features->values.row(Eigen::Index(v)));
      y.push_back(label[v]);
      w.push_back(0.5 / double(label[v] ? pos : neg)); // each liver weighs 1, its classes 1/2 each
    }
    m.trainedOn.push_back(l.name);
  }
  if (m.trainedOn.empty()) throw std::invalid_argument("curve likelihood: no annotated liver left after the leave-out");
  Eigen::MatrixXd X(Eigen::Index(rows.size()), Eigen::Index(m.channels.size()));
  for (Eigen::Index i = 0; i < X.rows(); ++i) X.row(i) = rows[size_t(i)];
  const Eigen::Map<const Eigen::VectorXd> Y(y.data(), X.rows()), W(w.data(), X.rows());
  if (o.boostedRounds > 0) boostTrees(X, Y, W, o, m);
  else fitLogistic(X, Y, W, o, m);
  return m;
}

double rocAuc(const Eigen::VectorXd& score, const std::vector<int>& labels) {
  std::vector<std::pair<double, int>> s;
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] == 0 || labels[i] == 1) s.push_back({score[Eigen::Index(i)], labels[i]});
  std::sort(s.begin(), s.end());
  double pos = 0, neg = 0, rankSum = 0;
  for (size_t i = 0; i < s.size();) {
    size_t j = i;
    while (j < s.size() && s[j].first == s[i].first) ++j;
    const double rank = 0.5 * double(i + j + 1); // mean 1-based rank of the tie group
    for (size_t t = i; t < j; ++t)
      if (s[t].second) rankSum += rank, ++pos;
      else ++neg;
    i = j;
  }
  if (pos == 0 || neg == 0) return std::numeric_limits<double>::quiet_NaN();
  return (rankSum - pos * (pos + 1) / 2) / (pos * neg);
}

std::string curveModelsToJson(const std::vector<CurveLikelihoodModel>& models) {
  json out = {{"format", "hepatica-curve-likelihood"}, {"version", 1}, {"models", json::array()}};
  for (const CurveLikelihoodModel& m : models) {
    json w = json::object();
    for (size_t c = 0; c < m.channels.size() && !m.boosted(); ++c) w[m.channels[c]] = m.weights[Eigen::Index(c)];
    out["models"].push_back({{"curve", m.curve},
                             {"channels", m.channels},
                             {"weights", std::vector<double>(m.weights.data(), m.weights.data() + m.weights.size())},
                             {"bias", m.bias},
                             {"weight_by_channel", w},
                             {"positive_radius_mm", m.training.positiveRadius},
                             {"corridor_radius_mm", m.training.corridorRadius},
                             {"ridge", m.training.ridge},
                             {"trained_on", m.trainedOn}});
    if (!m.boosted()) continue;
    json& b = out["models"].back();
    b["kind"] = "boosted-trees";
    b["learning_rate"] = m.training.learningRate, b["tree_depth"] = m.training.treeDepth;
    json g = json::object();
    for (size_t c = 0; c < m.channels.size(); ++c) g[m.channels[c]] = m.gainByChannel[c];
    b["gain_by_channel"] = g;
    b["trees"] = json::array();
    for (const auto& t : m.trees) {
      json nodes = json::array();
      for (const CurveTreeNode& n : t)
        nodes.push_back(n.channel < 0 ? json{{"value", n.value}}
                                      : json{{"channel", n.channel}, {"threshold", n.threshold}, {"left", n.left},
                                             {"right", n.right}});
      b["trees"].push_back(nodes);
    }
  }
  return out.dump(2) + "\n";
}

namespace {

/// The trees of a boosted model, each node checked (a bad index would walk out of the tree).
void readTrees(const json& m, CurveLikelihoodModel& c, const std::string& what) {
  c.training.learningRate = m.value("learning_rate", c.training.learningRate);
  c.training.treeDepth = m.value("tree_depth", c.training.treeDepth);
  for (const json& t : m.at("trees")) {
    std::vector<CurveTreeNode> tree;
    for (const json& n : t) {
      CurveTreeNode x;
      if (n.contains("channel")) {
        x.channel = n.at("channel").get<int>(), x.threshold = n.at("threshold").get<double>();
        x.left = n.at("left").get<int>(), x.right = n.at("right").get<int>();
      } else {
        x.value = n.at("value").get<double>();
      }
      tree.push_back(x);
    }
    for (size_t k = 0; k < tree.size(); ++k) {
      const CurveTreeNode& x = tree[k];
      if (x.channel < 0) continue;
      if (x.channel >= int(c.channels.size()) || x.left <= int(k) || x.right <= int(k) || x.left >= int(tree.size()) ||
          x.right >= int(tree.size()))
        throw io::IOError(what, "model '" + c.curve + "': a tree node points outside its tree or channels");
    }
    if (tree.empty()) throw io::IOError(what, "model '" + c.curve + "' has an empty tree");
    c.trees.push_back(std::move(tree));
  }
  if (c.trees.empty()) throw io::IOError(what, "boosted model '" + c.curve + "' has no trees");
  c.gainByChannel.assign(c.channels.size(), 0.0);
  if (m.contains("gain_by_channel"))
    for (size_t k = 0; k < c.channels.size(); ++k) c.gainByChannel[k] = m["gain_by_channel"].value(c.channels[k], 0.0);
}

} // namespace

std::vector<CurveLikelihoodModel> curveModelsFromJson(const std::string& text, const std::string& what) {
  std::vector<CurveLikelihoodModel> out;
  try {
    const json j = json::parse(text);
    if (j.value("format", "") != "hepatica-curve-likelihood")
      throw io::IOError(what, "not a curve-likelihood model (format is not \"hepatica-curve-likelihood\")");
    for (const json& m : j.at("models")) {
      CurveLikelihoodModel c;
      c.curve = m.at("curve").get<std::string>();
      c.channels = m.at("channels").get<std::vector<std::string>>();
      const auto w = m.at("weights").get<std::vector<double>>();
      if (m.value("kind", "logistic") == "boosted-trees") readTrees(m, c, what);
      else if (m.value("kind", "logistic") != "logistic")
        throw io::IOError(what, "model '" + c.curve + "' is of an unknown kind \"" + m.value("kind", "") + "\"");
      if (!c.boosted() && w.size() != c.channels.size())
        throw io::IOError(what, "model '" + c.curve + "' has " + std::to_string(w.size()) + " weights for " +
                                    std::to_string(c.channels.size()) + " channels");
      c.weights = Eigen::Map<const Eigen::VectorXd>(w.data(), Eigen::Index(w.size()));
      c.bias = m.at("bias").get<double>();
      c.training.positiveRadius = m.value("positive_radius_mm", c.training.positiveRadius);
      c.training.corridorRadius = m.value("corridor_radius_mm", c.training.corridorRadius);
      c.training.ridge = m.value("ridge", c.training.ridge);
      c.trainedOn = m.value("trained_on", std::vector<std::string>{});
      out.push_back(c);
    }
  } catch (const json::exception& e) {
    throw io::IOError(what, std::string("malformed curve-likelihood model: ") + e.what());
  }
  if (out.empty()) throw io::IOError(what, "the file holds no model");
  return out;
}

std::vector<CurveLikelihoodModel> readCurveModels(const std::string& path) {
  io::detail::requireReadableFile(path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw io::IOError(path, "cannot read");
  return curveModelsFromJson(text.str(), path);
}

} // namespace hepatica
